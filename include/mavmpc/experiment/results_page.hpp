#pragma once
/// \file The generated blocks of docs/results.md. A block stands between "<!-- NAME -->" and
/// "<!-- /KIND -->" lines (KIND is NAME up to its colon): `mavmpc compare --docs FILE` renders
/// config/reports/results_page.md from the run's findings into the block `compare:results`
/// (`compare:realism` with --realism) and the sweeps' report sections into `compare:sweeps`, and
/// `mavmpc bench --controller C --docs FILE` config/reports/bench_page.md from its timings into
/// `bench:C`. Each writes the data it rendered beside the file (FILE's stem, then _compare.json or
/// _bench_C.json; _realism.json), so that a test checks that every committed block is the render of
/// the committed data. A block is dated and names the command that made it.

#include <string>
#include <vector>

#include "mavmpc/experiment/solve_time_bench.hpp"

namespace mavmpc {

/// What a block says of the run that made it.
struct ResultsPageStamp {
  std::string date;      ///< UTC, YYYY-MM-DD
  std::string command;   ///< the command line, to run again
  int seeds = 0;         ///< compare only
  bool realism = false;  ///< compare only: every experiment with the realism profile
  double wall_s = 0.0;   ///< the whole run
  double cpu_s = 0.0;
};

/// The data of the compare block (JSON text) from compare's results.json (its text, with the
/// findings): the paper's experiments, and the aggressiveness sweep and the latency experiment
/// when they ran. Throws ConfigError when results.json has no comparison findings (a
/// --sweep-only run).
std::string results_page_data(const std::string& results_json, const ResultsPageStamp& stamp);

/// The data of the sweeps' block (`compare:sweeps`, JSON text): the sweeps' findings of
/// compare's results.json. Throws ConfigError when the run had no sweeps.
std::string sweeps_page_data(const std::string& results_json, const ResultsPageStamp& stamp);

/// The data of a bench block (JSON text): the controller, its grid and QP path, and each case's
/// update(), feedback and preparation times.
struct BenchPageRun {
  std::string controller;
  bool split = false;  ///< the controller times its feedback and its preparation apart (NMPC)
  int horizon_steps = 0;
  double dt_s = 0.0;
  std::string qp_method;  ///< "" for the PID
  int repetitions = 0;
  std::vector<SolveTimeCase> cases;
};
std::string bench_page_data(const BenchPageRun& run, const ResultsPageStamp& stamp);

/// The block `name` ("compare:results", "compare:realism" or "bench:<controller>") rendered from
/// its data's JSON text. Throws ConfigError for another name.
std::string generated_block_markdown(const std::string& name, const std::string& data_json);

/// Where `doc` (FILE) keeps the data of block `name`: beside it, FILE's stem + "_" + the name
/// with '_' for ':' + ".json" (docs/results_compare_results.json).
std::string generated_block_data_path(const std::string& doc_path, const std::string& name);

/// `doc` with the text of block `name` replaced by `block`. Throws ConfigError naming `where`
/// when the block's markers are missing, repeated or out of order.
std::string with_generated_block(const std::string& doc, const std::string& name,
                                 const std::string& block, const std::string& where);

/// The text of block `name` in `doc`; throws as with_generated_block.
std::string generated_block(const std::string& doc, const std::string& name,
                            const std::string& where);

/// The names of the generated blocks in `doc`, in order.
std::vector<std::string> generated_block_names(const std::string& doc);

// The same on files (the page read with the loaders' checks, written whole): what --docs does.
/// The names of the generated blocks in the page at `doc_path`.
std::vector<std::string> generated_block_names_in(const std::string& doc_path);
/// Throws ConfigError unless the page at `doc_path` holds block `name` once: checked before a
/// long run, so that it cannot end on a page it cannot update.
void check_generated_block_in(const std::string& doc_path, const std::string& name);
/// Renders block `name` from `data_json` into the page at `doc_path` and writes the data beside
/// it (generated_block_data_path), each file whole. Returns the data file's path.
std::string write_generated_block_in(const std::string& doc_path, const std::string& name,
                                     const std::string& data_json);

}  // namespace mavmpc
