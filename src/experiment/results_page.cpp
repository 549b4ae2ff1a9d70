#include "mavmpc/experiment/results_page.hpp"

#include <nlohmann/json.hpp>

#include "experiment/report_template.hpp"
#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

constexpr const char* kBegin = "<!-- compare:results -->";  // on a line of its own
constexpr const char* kEnd = "<!-- /compare -->";

// [begin of the block, end of the block) in doc.
std::pair<std::size_t, std::size_t> block_span(const std::string& doc, const std::string& where) {
  const std::string begin_line = std::string(kBegin) + "\n";
  const std::size_t begin = doc.find(begin_line);
  const std::size_t end = doc.find(kEnd);
  const bool once = begin != std::string::npos &&
                    doc.find(begin_line, begin + 1) == std::string::npos &&
                    end != std::string::npos && doc.find(kEnd, end + 1) == std::string::npos;
  if (!once || end < begin) {
    throw ConfigError(where + ": needs one '" + kBegin + "' line and one '" + kEnd +
                      "' after it, around the measured block");
  }
  return {begin + begin_line.size(), end};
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
  data["stamp"] = {{"date", stamp.date},
                   {"command", stamp.command},
                   {"seeds", stamp.seeds},
                   {"wall_s", stamp.wall_s},
                   {"cpu_s", stamp.cpu_s}};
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

std::string results_page_markdown(const std::string& data_json) {
  return detail::render_template("config/reports/results_page.md",
                                 nlohmann::json::parse(data_json));
}

std::string with_results_page(const std::string& doc, const std::string& block,
                              const std::string& where) {
  const auto [begin, end] = block_span(doc, where);
  return doc.substr(0, begin) + block + doc.substr(end);
}

std::string results_page_block(const std::string& doc, const std::string& where) {
  const auto [begin, end] = block_span(doc, where);
  return doc.substr(begin, end - begin);
}

}  // namespace mavmpc
