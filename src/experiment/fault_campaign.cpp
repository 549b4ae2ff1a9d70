#include "mavmpc/experiment/fault_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mavmpc/model/command_limits.hpp"

namespace mavmpc {
namespace {

std::string num(double v, int digits) {
  if (!std::isfinite(v)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string join_outcomes(const std::vector<FaultOutcome>& o) {
  std::string s;
  for (FaultOutcome x : o) s += (s.empty() ? "" : " or ") + std::string(to_string(x));
  return s;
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
    a.note = s.crash_reason;
  } else if (a.max_error_m <= f.assessment.max_error_m && std::isfinite(a.recovery_time_s)) {
    a.outcome = FaultOutcome::kSurvived;
  } else {
    a.outcome = FaultOutcome::kDegraded;
  }

  std::string missing;
  for (const std::string& e : f.expected_events) {
    if (a.events.count(e) == 0) missing += (missing.empty() ? "" : ", ") + e;
  }
  const bool outcome_ok = std::find(f.expected_outcomes.begin(), f.expected_outcomes.end(),
                                    a.outcome) != f.expected_outcomes.end();
  a.as_expected = outcome_ok && missing.empty() && a.commands_within_limits;
  auto add_note = [&a](const std::string& n) { a.note += (a.note.empty() ? "" : "; ") + n; };
  if (!outcome_ok) add_note("expected " + join_outcomes(f.expected_outcomes));
  if (!missing.empty()) add_note("expected event(s) not seen: " + missing);
  if (!a.commands_within_limits) add_note("a command was non-finite or outside the limits");
  if (!a.as_expected && a.commands_within_limits && missing.empty()) {
    for (const KnownFaultIssue& k : f.known_issues) {
      if (k.controller == a.controller && k.outcome == a.outcome) {
        a.known_issue = true;
        a.note = "known issue: " + k.note + " (" + a.note + ")";
      }
    }
  }
  return a;
}

std::string fault_campaign_markdown(const std::vector<Scenario>& scenarios,
                                    const std::vector<FaultRunAssessment>& assessments) {
  std::ostringstream o;
  o << "# mavmpc fault campaign\n\n"
    << "Every scenario under config/faults/ for every controller (seed 1). Outcome: crashed = "
       "the run was stopped (left the safety box, flipped, non-finite state, or a command "
       "outside the limits); survived = max position error within the scenario's threshold and "
       "back inside its recovery band at the end; degraded = neither. Recovery time: from the "
       "end of the fault until the error stays inside the band (— = not back inside at the "
       "end). Events: ticks per controller status other than ok, and odometry messages the "
       "observer rejected as outliers. Expected: the outcome is one the scenario expects, every "
       "expected event occurred and every command was finite and inside the limits; \"NO, "
       "known issue\" marks a deviation the scenario file documents. docs/faults.md defines "
       "every fault.\n\n";
  o << "| scenario | controller | outcome | max error [m] | recovery [s] | events | expected |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const FaultRunAssessment& a : assessments) {
    std::string ev;
    for (const auto& e : a.events) {
      ev += (ev.empty() ? "" : ", ") + e.first + " " + std::to_string(e.second);
    }
    o << "| " << a.scenario << " | " << a.controller << " | " << to_string(a.outcome) << " | "
      << num(a.max_error_m, 3) << " | " << num(a.recovery_time_s, 2) << " | "
      << (ev.empty() ? "—" : ev) << " | "
      << (a.as_expected ? "yes" : (a.known_issue ? "NO, " : "NO: ") + a.note) << " |\n";
  }
  o << "\n## Scenarios\n\n| scenario | fault and expected behaviour | survived if max error ≤ "
       "[m] | recovery band [m] | recovery clock from [s] | expected outcome | expected "
       "events |\n|---|---|---|---|---|---|---|\n";
  for (const Scenario& s : scenarios) {
    std::string ev;
    for (const std::string& e : s.faults.expected_events) ev += (ev.empty() ? "" : ", ") + e;
    o << "| " << s.name << " | " << s.description << " | "
      << num(s.faults.assessment.max_error_m, 2) << " | "
      << num(s.faults.assessment.recovery_band_m, 2) << " | " << num(s.faults.recovery_from_s(), 2)
      << " | " << join_outcomes(s.faults.expected_outcomes) << " | " << (ev.empty() ? "—" : ev)
      << " |\n";
  }
  return o.str();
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
