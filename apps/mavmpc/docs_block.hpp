#pragma once
// --docs of `compare` and `bench`: a generated block of a Markdown page (results_page.hpp).

#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "mavmpc/experiment/results_page.hpp"

namespace mavmpc::cli {

/// Throws ConfigError unless `doc_path` can be read and holds block `name` once: checked before
/// a long run, so that it cannot end on a file it cannot update.
void check_docs_block(const std::string& doc_path, const std::string& name);

/// Renders block `name` from `data_json` into `doc_path` and writes the data beside it
/// (generated_block_data_path), each file whole; prints both paths.
void write_docs_block(const std::string& doc_path, const std::string& name,
                      const std::string& data_json);

/// The names of the generated blocks in the file `doc_path` (generated_block_names); throws
/// ConfigError when it cannot be read.
std::vector<std::string> docs_block_names(const std::string& doc_path);

/// The clocks a block's stamp reads, started at construction (the start of the command).
class DocsStampClock {
 public:
  DocsStampClock();
  /// Today's date (UTC, YYYY-MM-DD), the command, and the wall and CPU time since construction.
  ResultsPageStamp stamp(const std::string& command) const;

 private:
  std::chrono::steady_clock::time_point wall_start_;
  std::clock_t cpu_start_;
};

}  // namespace mavmpc::cli
