#include "mavmpc/experiment/results_page.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/text_file.hpp"
#include "experiment/report_template.hpp"
#include "experiment/sweeps_internal.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"

namespace mavmpc {
namespace {

constexpr const char* kCompareBlock = "compare:results";
constexpr const char* kRealismBlock = "compare:realism";
constexpr const char* kSweepsBlock = "compare:sweeps";
constexpr const char* kBenchPrefix = "bench:";

// The opening and the closing line of block `name`.
std::pair<std::string, std::string> markers(const std::string& name) {
  return {"<!-- " + name + " -->\n", "<!-- /" + name.substr(0, name.find(':')) + " -->"};
}

// [begin of the block's text, its end) in doc.
std::pair<std::size_t, std::size_t> block_span(const std::string& doc, const std::string& name,
                                               const std::string& where) {
  const auto [open, close] = markers(name);
  const std::size_t begin = doc.find(open);
  const bool opened_once =
      begin != std::string::npos && doc.find(open, begin + 1) == std::string::npos;
  const std::size_t end = opened_once ? doc.find(close, begin) : std::string::npos;
  const std::size_t next_open = opened_once ? doc.find("<!-- ", begin + open.size()) : 0;
  if (!opened_once || end == std::string::npos || next_open < end) {
    throw ConfigError(where + ": needs one '" + open.substr(0, open.size() - 1) + "' line and a '" +
                      close + "' after it, around the generated block");
  }
  return {begin + open.size(), end};
}

nlohmann::json stamp_json(const ResultsPageStamp& s) {
  return {{"date", s.date},     {"command", s.command}, {"seeds", s.seeds},
          {"wall_s", s.wall_s}, {"cpu_s", s.cpu_s},     {"realism", s.realism}};
}

nlohmann::json timing_json(const TimingStats& t) {
  return {{"mean", t.mean}, {"p50", t.p50}, {"p99", t.p99}, {"max", t.max}};
}

}  // namespace

std::string results_page_data(const std::string& results_json, const ResultsPageStamp& stamp) {
  const nlohmann::json results = nlohmann::json::parse(results_json);
  const nlohmann::json* findings = results.contains("findings") ? &results.at("findings") : nullptr;
  if (findings == nullptr || !findings->contains("comparison")) {
    throw ConfigError(
        "--docs: the run has no findings of the paper's experiments (a --sweep-only run?)");
  }
  nlohmann::json data = findings->at("comparison");
  data["stamp"] = stamp_json(stamp);
  const bool sweep = results.contains("sweeps") && results.at("sweeps").contains("findings") &&
                     results.at("sweeps").at("findings").contains("aggressiveness");
  data["has_sweep"] = sweep;
  if (sweep) {
    data["sweep"] = results.at("sweeps").at("findings").at("aggressiveness");
    data["paper_ratio"] = results.at("sweeps").at("paper").at("aggressive_nmpc_lmpc_ratio");
  }
  const bool latency =
      findings->contains("latency") && !findings->at("latency").value("skipped", false);
  data["has_latency"] = latency;
  if (latency) {
    data["latency"] = findings->at("latency");
    // The latencies flown, for the table's header (every controller flies the same ones).
    nlohmann::json& ms = data["latency_ms"] = nlohmann::json::array();
    const nlohmann::json& controllers = data["latency"].at("controllers");
    if (!controllers.empty()) {
      for (const nlohmann::json& row : controllers.front().at("rows")) {
        ms.push_back(row.at("latency_ms"));
      }
    }
  }
  return data.dump(1) + "\n";
}

std::string sweeps_page_data(const std::string& results_json, const ResultsPageStamp& stamp) {
  const nlohmann::json results = nlohmann::json::parse(results_json);
  if (!results.contains("sweeps") || !results.at("sweeps").contains("findings")) {
    throw ConfigError("--docs: the run has no sweeps (a --no-sweeps run?)");
  }
  const nlohmann::json data = {{"stamp", stamp_json(stamp)},
                               {"findings", results.at("sweeps").at("findings")}};
  return data.dump(1) + "\n";
}

std::string bench_page_data(const BenchPageRun& run, const ResultsPageStamp& stamp) {
  nlohmann::json cases = nlohmann::json::array();
  for (const SolveTimeCase& c : run.cases) {
    cases.push_back({{"name", c.name},
                     {"update_us", timing_json(c.update_us)},
                     {"feedback_us", timing_json(c.feedback_us)},
                     {"preparation_us", timing_json(c.preparation_us)},
                     {"mean_iterations", c.mean_iterations}});
  }
  const nlohmann::json data = {{"stamp", stamp_json(stamp)},
                               {"controller", run.controller},
                               {"horizon_steps", run.horizon_steps},
                               {"dt_s", run.dt_s},
                               {"qp_method", run.qp_method},
                               {"has_qp", !run.qp_method.empty()},
                               {"repetitions", run.repetitions},
                               {"split", run.split},
                               {"cases", cases}};
  return data.dump(1) + "\n";
}

std::string generated_block_markdown(const std::string& name, const std::string& data_json) {
  const nlohmann::json data = nlohmann::json::parse(data_json);
  if (name == kCompareBlock || name == kRealismBlock) {
    return detail::render_template("config/reports/results_page.md", data);
  }
  if (name == kSweepsBlock) {
    // The report's sections one level down (under the page's own heading), without plots.
    std::string sections =
        "\n" + detail::render_sweeps_report_json(data.at("findings"), /*plots_drawn=*/false);
    for (std::size_t at = sections.find("\n## "); at != std::string::npos;
         at = sections.find("\n## ", at + 4)) {
      sections.insert(at + 1, "#");
    }
    return detail::render_template("config/reports/sweeps_page.md", data) + sections.substr(1);
  }
  if (name.rfind(kBenchPrefix, 0) == 0) {
    return detail::render_template("config/reports/bench_page.md", data);
  }
  throw ConfigError("generated block '" + name + "': allowed: " + kCompareBlock + ", " +
                    kRealismBlock + ", " + kSweepsBlock + ", " + kBenchPrefix + "<controller>");
}

std::string generated_block_data_path(const std::string& doc_path, const std::string& name) {
  namespace fs = std::filesystem;
  std::string suffix = name;
  std::replace(suffix.begin(), suffix.end(), ':', '_');
  fs::path data(doc_path);
  data.replace_filename(fs::path(doc_path).stem().string() + "_" + suffix + ".json");
  return data.string();
}

std::string with_generated_block(const std::string& doc, const std::string& name,
                                 const std::string& block, const std::string& where) {
  const auto [begin, end] = block_span(doc, name, where);
  return doc.substr(0, begin) + block + doc.substr(end);
}

std::string generated_block(const std::string& doc, const std::string& name,
                            const std::string& where) {
  const auto [begin, end] = block_span(doc, name, where);
  return doc.substr(begin, end - begin);
}

std::vector<std::string> generated_block_names(const std::string& doc) {
  std::vector<std::pair<std::size_t, std::string>> found;
  for (const char* kind : {"<!-- compare:", "<!-- bench:"}) {
    for (std::size_t at = doc.find(kind); at != std::string::npos; at = doc.find(kind, at + 1)) {
      const std::size_t end = doc.find(" -->", at);
      if (end == std::string::npos) break;
      found.emplace_back(at, doc.substr(at + 5, end - at - 5));
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (const auto& f : found) names.push_back(f.second);
  return names;
}

std::vector<std::string> generated_block_names_in(const std::string& doc_path) {
  return generated_block_names(detail::read_text_file(doc_path, "page"));
}

void check_generated_block_in(const std::string& doc_path, const std::string& name) {
  generated_block(detail::read_text_file(doc_path, "page"), name, doc_path);
}

std::string write_generated_block_in(const std::string& doc_path, const std::string& name,
                                     const std::string& data_json) {
  const std::string updated =
      with_generated_block(detail::read_text_file(doc_path, "page"), name,
                           generated_block_markdown(name, data_json), doc_path);
  const std::string data_file = generated_block_data_path(doc_path, name);
  write_file_atomically(data_file, data_json);
  write_file_atomically(doc_path, updated);
  return data_file;
}

}  // namespace mavmpc
