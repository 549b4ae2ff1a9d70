#include "docs_block.hpp"

#include <cstdio>
#include <ctime>

#include "mavmpc/experiment/results_page.hpp"

namespace mavmpc::cli {

void check_docs_block(const std::string& doc_path, const std::string& name) {
  check_generated_block_in(doc_path, name);
}

void write_docs_block(const std::string& doc_path, const std::string& name,
                      const std::string& data_json) {
  const std::string data_file = write_generated_block_in(doc_path, name, data_json);
  std::printf("docs: %s (data: %s)\n", doc_path.c_str(), data_file.c_str());
}

std::vector<std::string> docs_block_names(const std::string& doc_path) {
  return generated_block_names_in(doc_path);
}

DocsStampClock::DocsStampClock()
    : wall_start_(std::chrono::steady_clock::now()), cpu_start_(std::clock()) {}

ResultsPageStamp DocsStampClock::stamp(const std::string& command) const {
  ResultsPageStamp s;
  const std::time_t now = std::time(nullptr);
  std::tm t{};
  gmtime_r(&now, &t);
  char date[16];
  std::strftime(date, sizeof date, "%Y-%m-%d", &t);
  s.date = date;
  s.command = command;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  s.cpu_s = static_cast<double>(std::clock() - cpu_start_) / CLOCKS_PER_SEC;
  return s;
}

}  // namespace mavmpc::cli
