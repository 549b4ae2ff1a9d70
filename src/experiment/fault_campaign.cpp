#include "mavmpc/experiment/fault_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "experiment/report_template.hpp"
#include "mavmpc/model/command_limits.hpp"

namespace mavmpc {
namespace {

// A list of names as [{name, first}]: the template puts a separator before all but the first.
nlohmann::json name_list(const std::vector<std::string>& names) {
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& n : names) out.push_back({{"name", n}, {"first", out.empty()}});
  return out;
}

// The note's data for config/reports/fault_note.md: the shortfalls in the order the note names
// them, each with exactly one kind true.
nlohmann::json fault_note_data(const FaultRunAssessment& a) {
  nlohmann::json shortfalls = nlohmann::json::array();
  auto add = [&shortfalls](const char* kind) {
    nlohmann::json s = {{"crash", false},
                        {"outcome", false},
                        {"events", false},
                        {"limits", false},
                        {"first", shortfalls.empty()}};
    s[kind] = true;
    shortfalls.push_back(s);
  };
  if (!a.crash_reason.empty()) add("crash");
  if (!a.outcome_expected) add("outcome");
  if (!a.missing_events.empty()) add("events");
  if (!a.commands_within_limits) add("limits");
  return {{"shortfalls", shortfalls},
          {"crash_reason", a.crash_reason},
          {"expected_outcomes", name_list(a.expected_outcomes)},
          {"missing_events", name_list(a.missing_events)},
          {"known_issue", a.known_issue},
          {"known_issue_note", a.known_issue_note}};
}

}  // namespace

FaultRunAssessment assess_fault_run(const Scenario& scenario, const RunResult& run) {
  const FaultSettings& f = scenario.faults;
  FaultRunAssessment a;
  a.scenario = run.scenario;
  a.controller = run.controller;
  a.max_error_m = run.summary.max_error_m;
  a.recovery_from_s = f.recovery_from_s();

  const RunSummary& s = run.summary;
  const std::pair<const char*, int> counts[] = {{"stale_state", s.stale_state_ticks},
                                                {"deadline", s.deadline_misses},
                                                {"invalid_input", s.invalid_inputs},
                                                {"solver_failed", s.solver_failures},
                                                {"iteration_limit", s.iteration_limits},
                                                {"odometry_outlier", s.odometry_outliers},
                                                {"reference_limited", s.reference_limited_ticks}};
  for (const auto& c : counts) {
    if (c.second > 0) a.events[c.first] = c.second;
  }
  for (const TickRecord& t : run.ticks) {
    if (!within_limits(t.command, scenario.vehicle.limits)) a.commands_within_limits = false;
  }

  // Recovery: the last tick at or after the clock start whose error is outside the band.
  const double band = f.assessment.recovery_band_m;
  const TickRecord* last_out = nullptr;
  for (const TickRecord& t : run.ticks) {
    if (t.time_s + 1e-9 < a.recovery_from_s) continue;
    if ((t.truth.position_m - t.reference.position_m).norm() > band) last_out = &t;
  }
  const double nan = std::nan("");
  if (s.crashed || run.ticks.empty() || last_out == &run.ticks.back()) {
    a.recovery_time_s = nan;
  } else if (last_out == nullptr) {
    a.recovery_time_s = 0.0;
  } else {
    a.recovery_time_s = (last_out + 1)->time_s - a.recovery_from_s;
  }

  if (s.crashed) {
    a.outcome = FaultOutcome::kCrashed;
    a.crash_reason = s.crash_reason;
  } else if (a.max_error_m <= f.assessment.max_error_m && std::isfinite(a.recovery_time_s)) {
    a.outcome = FaultOutcome::kSurvived;
  } else {
    a.outcome = FaultOutcome::kDegraded;
  }

  for (const std::string& e : f.expected_events) {
    if (a.events.count(e) == 0) a.missing_events.push_back(e);
  }
  for (FaultOutcome x : f.expected_outcomes) a.expected_outcomes.push_back(to_string(x));
  a.outcome_expected = std::find(f.expected_outcomes.begin(), f.expected_outcomes.end(),
                                 a.outcome) != f.expected_outcomes.end();
  a.as_expected = a.outcome_expected && a.missing_events.empty() && a.commands_within_limits;
  if (!a.as_expected && a.commands_within_limits && a.missing_events.empty()) {
    for (const KnownFaultIssue& k : f.known_issues) {
      if (k.controller == a.controller && k.outcome == a.outcome) {
        a.known_issue = true;
        a.known_issue_note = k.note;
        break;
      }
    }
  }
  a.note = detail::render_template("config/reports/fault_note.md", fault_note_data(a));
  if (!a.note.empty() && a.note.back() == '\n') a.note.pop_back();
  return a;
}

FaultCampaignFindings fault_campaign_findings(const std::vector<Scenario>& scenarios,
                                              const std::vector<FaultRunAssessment>& assessments) {
  FaultCampaignFindings f;
  f.runs = assessments;
  for (const Scenario& s : scenarios) {
    FaultCampaignFindings::ScenarioRow row{s.name,
                                           s.description,
                                           s.faults.assessment.max_error_m,
                                           s.faults.assessment.recovery_band_m,
                                           s.faults.recovery_from_s(),
                                           {},
                                           s.faults.expected_events};
    for (FaultOutcome x : s.faults.expected_outcomes) row.expected_outcomes.push_back(to_string(x));
    f.scenarios.push_back(row);
  }
  return f;
}

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json to_json(const FaultCampaignFindings& f) {
  nlohmann::json j;
  j["runs"] = nlohmann::json::array();
  for (const FaultRunAssessment& a : f.runs) {
    nlohmann::json events = nlohmann::json::array();
    for (const auto& [name, count] : a.events) {
      events.push_back({{"name", name}, {"count", count}, {"first", events.empty()}});
    }
    j["runs"].push_back({{"scenario", a.scenario},
                         {"controller", a.controller},
                         {"outcome", to_string(a.outcome)},
                         {"max_error_m", number(a.max_error_m)},
                         {"max_error_measured", std::isfinite(a.max_error_m)},
                         {"recovery_time_s", number(a.recovery_time_s)},
                         {"recovered", std::isfinite(a.recovery_time_s)},
                         {"events", events},
                         {"as_expected", a.as_expected},
                         {"known_issue", a.known_issue},
                         {"note", a.note}});
  }
  j["scenarios"] = nlohmann::json::array();
  for (const FaultCampaignFindings::ScenarioRow& s : f.scenarios) {
    j["scenarios"].push_back({{"name", s.name},
                              {"description", s.description},
                              {"max_error_m", number(s.max_error_m)},
                              {"recovery_band_m", number(s.recovery_band_m)},
                              {"recovery_from_s", number(s.recovery_from_s)},
                              {"expected_outcomes", name_list(s.expected_outcomes)},
                              {"expected_events", name_list(s.expected_events)}});
  }
  return j;
}

}  // namespace

std::string fault_campaign_findings_json(const FaultCampaignFindings& findings) {
  return to_json(findings).dump(2);
}

std::string fault_campaign_markdown(const FaultCampaignFindings& findings) {
  return detail::render_template("config/reports/faults.md", to_json(findings));
}

std::string fault_campaign_markdown(const std::vector<Scenario>& scenarios,
                                    const std::vector<FaultRunAssessment>& assessments) {
  return fault_campaign_markdown(fault_campaign_findings(scenarios, assessments));
}

std::string fault_campaign_json(const std::vector<FaultRunAssessment>& assessments) {
  nlohmann::json j;
  j["runs"] = nlohmann::json::array();
  auto numj = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  for (const FaultRunAssessment& a : assessments) {
    j["runs"].push_back({{"scenario", a.scenario},
                         {"controller", a.controller},
                         {"outcome", to_string(a.outcome)},
                         {"max_error_m", numj(a.max_error_m)},
                         {"recovery_time_s", numj(a.recovery_time_s)},
                         {"recovery_from_s", numj(a.recovery_from_s)},
                         {"commands_within_limits", a.commands_within_limits},
                         {"events", a.events},
                         {"as_expected", a.as_expected},
                         {"known_issue", a.known_issue},
                         {"note", a.note}});
  }
  return j.dump(2);
}

}  // namespace mavmpc
