#pragma once
/// \file The measured block of docs/results.md: `mavmpc compare --docs docs/results.md` renders
/// config/reports/results_page.md from the run's findings and puts it between the file's
/// "<!-- compare:results -->" and "<!-- /compare -->" markers, and writes the data it rendered
/// beside the file (docs/results_data.json), so that a test can check that the committed block is
/// the render of the committed data. The block is dated and names the command that made it.

#include <string>

namespace mavmpc {

/// What the block says of the run that made it.
struct ResultsPageStamp {
  std::string date;     ///< UTC, YYYY-MM-DD
  std::string command;  ///< the command line, to run again
  int seeds = 0;
  double wall_s = 0.0;  ///< the whole compare run
  double cpu_s = 0.0;
};

/// The data of the block (JSON text) from compare's results.json (its text, with the findings):
/// the paper's experiments, and the aggressiveness sweep and the latency experiment when they
/// ran. Throws ConfigError when results.json has no comparison findings (a --sweep-only run).
std::string results_page_data(const std::string& results_json, const ResultsPageStamp& stamp);

/// The block (Markdown, without the markers) rendered from results_page_data's JSON text.
std::string results_page_markdown(const std::string& data_json);

/// `doc` with the text between its markers replaced by `block`. Throws ConfigError naming
/// `where` when the markers are missing, repeated or out of order.
std::string with_results_page(const std::string& doc, const std::string& block,
                              const std::string& where);

/// The committed block of `doc` (between the markers); throws as with_results_page.
std::string results_page_block(const std::string& doc, const std::string& where);

}  // namespace mavmpc
