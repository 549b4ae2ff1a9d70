#pragma once
// Private helpers shared by the sweeps' files: sweeps.cpp (the points and their runs),
// sweep_findings.cpp (what the results show), sweeps_json.cpp (results.json) and
// sweeps_report.cpp (report.md through the templates).

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mavmpc/experiment/sweep_findings.hpp"
#include "mavmpc/experiment/sweeps.hpp"

namespace mavmpc::detail {

constexpr double kSweepNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSweepDeg = 180.0 / kPi;

/// The points of one section ("aggressiveness", "step", "ablation") by increasing value.
std::vector<const SweepPoint*> section_points(const SweepResults& r, const std::string& section);
/// The aggregate of (scenario, controller); nullptr if it did not run.
const ComparisonAggregate* find_aggregate(const SweepResults& r, const std::string& scenario,
                                          const std::string& controller);
/// The point named scenario; nullptr if there is none.
const SweepPoint* find_point(const SweepResults& r, const std::string& scenario);
/// Whether the point is flown by the controller.
bool flies(const SweepPoint& p, const std::string& controller);

/// The findings as JSON (results.json "sweeps" → "findings", and the templates' data): figures
/// in the report's units, NaN as null; a figure over seeds as {mean, std, count} with mean null
/// without a run and std null from one run (the templates' pm formats).
nlohmann::json sweep_findings_json(const SweepFindings& f);
/// The sweeps' sections of report.md from the findings (sweeps_report without the runs).
std::string render_sweeps_report(const SweepFindings& f, bool plots_drawn);
/// The same from the findings as results.json holds them (sweep_findings_json's).
std::string render_sweeps_report_json(const nlohmann::json& findings, bool plots_drawn);

}  // namespace mavmpc::detail
