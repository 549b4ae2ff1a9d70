#include "docs_block.hpp"

#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"
#include "mavmpc/experiment/results_page.hpp"

namespace mavmpc::cli {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void check_docs_block(const std::string& doc_path, const std::string& name) {
  generated_block(read_text(doc_path), name, doc_path);
}

void write_docs_block(const std::string& doc_path, const std::string& name,
                      const std::string& data_json) {
  const std::string updated = with_generated_block(
      read_text(doc_path), name, generated_block_markdown(name, data_json), doc_path);
  const std::string data_file = generated_block_data_path(doc_path, name);
  write_file_atomically(data_file, data_json);
  write_file_atomically(doc_path, updated);
  std::printf("docs: %s (data: %s)\n", doc_path.c_str(), data_file.c_str());
}

std::vector<std::string> docs_block_names(const std::string& doc_path) {
  return generated_block_names(read_text(doc_path));
}

std::string utc_date() {
  const std::time_t now = std::time(nullptr);
  std::tm t{};
  gmtime_r(&now, &t);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &t);
  return buf;
}

}  // namespace mavmpc::cli
