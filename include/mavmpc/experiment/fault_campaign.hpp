#pragma once
/// \file The fault campaign: every fault scenario (config/faults/) for every controller, each
/// run judged survived / degraded / crashed with its max error and recovery time, and the table
/// of `mavmpc compare --faults` (faults.md, faults.json). docs/faults.md has the definitions.

#include <map>
#include <string>
#include <vector>

#include "mavmpc/experiment/closed_loop.hpp"
#include "mavmpc/experiment/faults.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {

/// The verdict on one run under faults.
struct FaultRunAssessment {
  std::string scenario;
  std::string controller;
  FaultOutcome outcome = FaultOutcome::kCrashed;
  /// Max position error over the metrics window [m] (up to the crash, if it crashed).
  double max_error_m = 0.0;
  /// Time from recovery_from_s until the error stays within the recovery band to the end [s];
  /// 0 if it never left the band after recovery_from_s; NaN if it was outside at the end or the
  /// run crashed.
  double recovery_time_s = 0.0;
  double recovery_from_s = 0.0;  ///< start of the recovery clock [s]
  /// Every command of every tick finite and inside the vehicle limits.
  bool commands_within_limits = true;
  /// Counts of the run events (controller statuses other than ok, odometry_outlier).
  std::map<std::string, int> events;
  bool as_expected = false;  ///< outcome among the expected ones and every expected event seen
  /// Not as expected, but exactly as a known issue of the scenario says (its note is in note).
  bool known_issue = false;
  // What was not as expected, as data (the note's wording is config/reports/fault_note.md's).
  std::string crash_reason;                    ///< the runner's, when it crashed
  bool outcome_expected = false;               ///< outcome among expected_outcomes
  std::vector<std::string> expected_outcomes;  ///< the scenario's
  std::vector<std::string> missing_events;     ///< expected events that did not occur
  std::string known_issue_note;                ///< the matching known issue's, if known_issue
  std::string note;  ///< crash reason, or what was not as expected (rendered from the above)
};

/// Judges a run of `scenario` (see docs/faults.md): crashed if the runner stopped it (safety
/// box, flip, non-finite state, bad command); survived if the max error is within
/// assessment.max_error_m and the error is back within the recovery band at the end; else
/// degraded.
FaultRunAssessment assess_fault_run(const Scenario& scenario, const RunResult& run);

/// What faults.md says (config/reports/faults.md; faults.json's "findings.faults"): every run's
/// assessment and every scenario's fault settings.
struct FaultCampaignFindings {
  struct ScenarioRow {
    std::string name, description;
    double max_error_m = 0, recovery_band_m = 0, recovery_from_s = 0;
    std::vector<std::string> expected_outcomes, expected_events;
  };
  std::vector<FaultRunAssessment> runs;
  std::vector<ScenarioRow> scenarios;
};
FaultCampaignFindings fault_campaign_findings(const std::vector<Scenario>& scenarios,
                                              const std::vector<FaultRunAssessment>& assessments);
/// The findings as JSON text (faults.json's "findings.faults").
std::string fault_campaign_findings_json(const FaultCampaignFindings& findings);

/// faults.md: one table (scenario x controller: outcome, max error, recovery time, events,
/// expected?) plus each scenario's description and expected behaviour.
std::string fault_campaign_markdown(const FaultCampaignFindings& findings);
/// The same: fault_campaign_markdown(fault_campaign_findings(scenarios, assessments)).
std::string fault_campaign_markdown(const std::vector<Scenario>& scenarios,
                                    const std::vector<FaultRunAssessment>& assessments);
/// faults.json: {"runs": [one object per assessment]}.
std::string fault_campaign_json(const std::vector<FaultRunAssessment>& assessments);

}  // namespace mavmpc
