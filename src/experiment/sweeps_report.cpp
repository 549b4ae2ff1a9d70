// The sweeps' sections of report.md: the findings (sweep_findings.cpp) rendered through the
// templates config/reports/sweeps_*.md. No wording here.
#include "experiment/report_template.hpp"
#include "experiment/sweeps_internal.hpp"
#include "mavmpc/experiment/sweep_findings.hpp"

namespace mavmpc {
namespace {

// One section's template with its findings, the paper's figures and whether plots are linked;
// nothing when the section did not run (null findings).
std::string section(const char* path, const nlohmann::json& findings, const char* key, bool plots) {
  const nlohmann::json& f = findings.at(key);
  if (f.is_null() || (f.is_array() && f.empty())) return "";
  nlohmann::json data = f.is_object() ? f : nlohmann::json{{"rows", f}};
  data["paper"] = findings.at("paper");
  data["plots"] = plots;
  if (data.contains("seeds")) data["one_seed"] = data["seeds"] == 1;
  return detail::render_template(path, data);
}

}  // namespace

namespace detail {

std::string render_sweeps_report(const SweepFindings& findings, bool plots_drawn) {
  return render_sweeps_report_json(sweep_findings_json(findings), plots_drawn);
}

std::string render_sweeps_report_json(const nlohmann::json& f, bool plots_drawn) {
  return section("config/reports/sweeps_aggressiveness.md", f, "aggressiveness", plots_drawn) +
         section("config/reports/sweeps_step.md", f, "step", plots_drawn) +
         section("config/reports/sweeps_ablation.md", f, "ablation", plots_drawn) +
         section("config/reports/sweeps_smoothness.md", f, "smoothness", plots_drawn) +
         section("config/reports/sweeps_against_paper.md", f, "against_paper", plots_drawn);
}

}  // namespace detail

std::string sweeps_report(const SweepResults& r,
                          const std::vector<ComparisonAggregate>& main_aggregates,
                          bool plots_drawn) {
  return detail::render_sweeps_report(sweep_findings(r, main_aggregates), plots_drawn);
}

}  // namespace mavmpc
