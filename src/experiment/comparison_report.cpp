// report.md of `mavmpc compare` (comparison_report, declared in experiment/comparison.hpp): the
// findings (the paper's figures, ours per controller, and the decisions the prose depends on)
// gathered here, their JSON, and the wording in config/reports/comparison.md. The paper's
// numbers are data (paper_figures(), config/paper/kamel2017.yaml).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>

#include "experiment/report_template.hpp"
#include "mavmpc/experiment/comparison.hpp"
#include "mavmpc/experiment/paper_figures.hpp"

namespace mavmpc {
namespace {

using Aggregates = std::vector<ComparisonAggregate>;
using nlohmann::json;

const ComparisonAggregate* find(const Aggregates& a, const std::string& s, const std::string& c) {
  for (const ComparisonAggregate& x : a) {
    if (x.scenario == s && x.controller == c) return &x;
  }
  return nullptr;
}

std::vector<std::string> controllers_of(const Aggregates& a) {
  std::vector<std::string> c;
  for (const ComparisonAggregate& x : a) {
    if (std::find(c.begin(), c.end(), x.controller) == c.end()) c.push_back(x.controller);
  }
  return c;
}

std::string upper(const std::string& s) {
  std::string u = s;
  for (char& ch : u) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return u;
}

ReportFigure single(double v) { return ReportFigure{v, 0.0, false}; }

json number(double v) { return std::isfinite(v) ? json(v) : json(); }

using Findings = ComparisonFindings;

void hover_findings(const Aggregates& a, const std::vector<std::string>& ctrls, Findings* f) {
  for (const char* condition : {"hover_no_wind", "hover_wind"}) {
    auto& rows = std::string(condition) == "hover_no_wind" ? f->hover_no_wind : f->hover_wind;
    for (const std::string& c : ctrls) {
      const ComparisonAggregate* x = find(a, condition, c);
      if (x == nullptr) continue;
      rows.push_back({c, upper(c), report_figure(x->rmse_x_m, 100), report_figure(x->rmse_y_m, 100),
                      report_figure(x->rmse_z_m, 100), report_figure(x->rmse_xyz_m, 100)});
    }
  }
}

void step_findings(const Aggregates& a, const std::vector<std::string>& ctrls, Findings* f) {
  f->step_large_run = std::any_of(a.begin(), a.end(), [](const ComparisonAggregate& x) {
    return x.scenario == "step_x_large";
  });
  for (const std::string& c : ctrls) {
    for (const char* scenario : {"step_x", "step_x_large"}) {
      const ComparisonAggregate* x = find(a, scenario, c);
      if (x == nullptr) continue;
      (std::string(scenario) == "step_x" ? f->step : f->step_large)
          .push_back({c, upper(c), report_figure(x->rise_time_s), report_figure(x->overshoot_pct),
                      report_figure(x->settling_time_s),
                      report_figure(x->max_altitude_error_m, 100)});
    }
  }
}

void aggressive_findings(const Aggregates& a, const std::vector<std::string>& ctrls,
                         const std::vector<RunResult>& timing_runs, Findings* f) {
  for (const std::string& c : ctrls) {
    const ComparisonAggregate* x = find(a, "aggressive_wind", c);
    if (x == nullptr) continue;
    f->aggressive.push_back({c, upper(c), report_figure(x->rmse_x_m, 100),
                             report_figure(x->rmse_y_m, 100), report_figure(x->rmse_z_m, 100),
                             report_figure(x->rmse_xyz_m, 100),
                             report_figure(x->max_error_m, 100)});
  }
  f->timing_alone = !timing_runs.empty();
  if (timing_runs.empty()) {
    for (const std::string& c : ctrls) {
      const ComparisonAggregate* x = find(a, "aggressive_wind", c);
      if (x == nullptr) continue;
      f->computation.push_back({c, upper(c), report_figure(x->solve_mean_us), single(std::nan("")),
                                report_figure(x->solve_p99_us), report_figure(x->solve_max_us)});
    }
  } else {
    for (const RunResult& r : timing_runs) {
      const TimingStats& t = r.summary.solve_time_us;
      f->computation.push_back({r.controller, upper(r.controller), single(t.mean), single(t.p50),
                                single(t.p99), single(t.max)});
    }
  }
}

void difference_findings(const Aggregates& a, Findings* f) {
  const PaperFigures& paper = paper_figures();
  // Hover without wind (the paper's index 0) and in wind (1), per MPC of the paper we ran.
  auto hover = [&](const char* scenario, int wind,
                   std::vector<ComparisonFindings::HoverDifference>* out) {
    for (const PaperMpcFigures& p : paper.mpcs) {
      const ComparisonAggregate* h = find(a, scenario, p.controller);
      if (h == nullptr || h->rmse_xyz_m.count == 0) continue;
      const double ours_cm = 100 * h->rmse_xyz_m.mean;
      out->push_back({p.controller, upper(p.controller), ours_cm, p.hover_total_cm[wind],
                      p.hover_total_cm[wind] / ours_cm});
    }
  };
  hover("hover_no_wind", 0, &f->hover_differences);
  hover("hover_wind", 1, &f->hover_wind_differences);

  const ComparisonAggregate* l = find(a, "step_x", "lmpc");
  const ComparisonAggregate* n = find(a, "step_x", "nmpc");
  ComparisonFindings::StepDifference& s = f->step_difference;
  s.shown = l != nullptr && l->rise_time_s.count > 0;
  if (s.shown) {
    s.lmpc_rise_s = l->rise_time_s.mean;
    s.paper_lmpc_rise_s = paper.of("lmpc").rise_s;
    s.nmpc_shown = n != nullptr && n->rise_time_s.count > 0;
    if (s.nmpc_shown) {
      s.nmpc_rise_s = n->rise_time_s.mean;
      s.paper_nmpc_rise_s = paper.of("nmpc").rise_s;
      s.nmpc_faster = n->rise_time_s.mean < l->rise_time_s.mean;
    }
  }

  const ComparisonAggregate* ll = find(a, "step_x_large", "lmpc");
  const ComparisonAggregate* nl = find(a, "step_x_large", "nmpc");
  ComparisonFindings::LargeStepDifference& d = f->large_step_difference;
  d.shown =
      ll != nullptr && nl != nullptr && ll->rise_time_s.count > 0 && nl->rise_time_s.count > 0;
  if (d.shown) {
    const double faster_pct = 100 * (1 - nl->rise_time_s.mean / ll->rise_time_s.mean);
    const bool nmpc_level = nl->max_altitude_error_m.mean < ll->max_altitude_error_m.mean;
    d.nmpc_rise_s = nl->rise_time_s.mean;
    d.lmpc_rise_s = ll->rise_time_s.mean;
    d.rise_difference_pct = std::abs(faster_pct);
    d.nmpc_faster = faster_pct > 0;
    d.nmpc_max_altitude_error_cm = 100 * nl->max_altitude_error_m.mean;
    d.lmpc_max_altitude_error_cm = 100 * ll->max_altitude_error_m.mean;
    d.some_crashed = ll->crashed + nl->crashed > 0;
    d.paper_mechanism = !d.some_crashed && d.nmpc_faster && nmpc_level;
    d.no_edge = !d.some_crashed && !d.paper_mechanism;
    d.gain_large = faster_pct >= 10;
    d.paper_gain_pct = 100 * paper.step_rise_gain();
  }

  for (const PaperMpcFigures& p : paper.mpcs) {
    const ComparisonAggregate* x = find(a, "aggressive_wind", p.controller);
    if (x == nullptr || x->rmse_xyz_m.count == 0) continue;
    f->aggressive_differences.push_back(
        {p.controller, upper(p.controller), 100 * x->rmse_xyz_m.mean, p.aggressive_rmse_cm,
         x->reference_peak_speed_mps, x->reference_peak_acceleration_mps2});
  }

  const ComparisonFindings::ComputationRow* lc = nullptr;
  const ComparisonFindings::ComputationRow* nc = nullptr;
  for (const auto& row : f->computation) {
    if (row.controller == "lmpc") lc = &row;
    if (row.controller == "nmpc") nc = &row;
  }
  ComparisonFindings::SolveTimeOrdering& o = f->solve_time_ordering;
  o.shown = lc != nullptr && nc != nullptr && lc->mean_us.mean > 0 && nc->mean_us.mean > 0;
  if (o.shown) {
    o.ours_nmpc_over_lmpc = nc->mean_us.mean / lc->mean_us.mean;
    o.paper_lmpc_ms = paper.of("lmpc").solve_mean_ms;
    o.paper_nmpc_ms = paper.of("nmpc").solve_mean_ms;
    o.paper_lmpc_over_nmpc = o.paper_lmpc_ms / o.paper_nmpc_ms;
  }
}

// JSON: the fields' names; a figure {mean, std, show_std}, a value not measured null.
json to_json(const ReportFigure& x) {
  return {{"mean", number(x.mean)}, {"std", number(x.std)}, {"show_std", x.show_std}};
}

json ctrl(const std::string& controller, const std::string& label) {
  return {{"controller", controller}, {"label", label}};
}

// A table's rows as a JSON array: each row's controller and label, then what fill(x, row) adds.
template <class Row, class Fill>
json rows_json(const std::vector<Row>& rows, const Fill& fill) {
  json out = json::array();
  for (const Row& r : rows) {
    json x = ctrl(r.controller, r.label);
    fill(x, r);
    out.push_back(x);
  }
  return out;
}

// The position error per axis and in total, as the hover and the aggressive rows both give it.
template <class Row>
void axes_json(json& x, const Row& r) {
  x["x_cm"] = to_json(r.x_cm);
  x["y_cm"] = to_json(r.y_cm);
  x["z_cm"] = to_json(r.z_cm);
  x["total_cm"] = to_json(r.total_cm);
}

json to_json(const ComparisonFindings& f) {
  json j;
  j["seeds"] = f.seeds;
  j["one_seed"] = f.one_seed;
  j["paper_computer"] = f.paper_computer;
  j["paper"] = rows_json(f.paper, [](json& x, const ComparisonFindings::PaperMpc& p) {
    const char* conditions[2] = {"hover_no_wind_cm", "hover_wind_cm"};
    for (int w = 0; w < 2; ++w) {
      x[conditions[w]] = {{"x", p.hover_axes_cm[w][0]},
                          {"y", p.hover_axes_cm[w][1]},
                          {"z", p.hover_axes_cm[w][2]},
                          {"total", p.hover_total_cm[w]}};
    }
    x["rise_s"] = p.rise_s;
    x["overshoot_pct"] = p.overshoot_pct;
    x["aggressive_rmse_cm"] = p.aggressive_rmse_cm;
    x["solve_mean_us"] = p.solve_mean_us;
  });
  const auto hover = [](json& x, const ComparisonFindings::HoverRow& r) { axes_json(x, r); };
  j["hover_no_wind"] = rows_json(f.hover_no_wind, hover);
  j["hover_wind"] = rows_json(f.hover_wind, hover);
  const auto step = [](json& x, const ComparisonFindings::StepRow& r) {
    x["rise_s"] = to_json(r.rise_s);
    x["overshoot_pct"] = to_json(r.overshoot_pct);
    x["settling_s"] = to_json(r.settling_s);
    x["max_altitude_error_cm"] = to_json(r.max_altitude_error_cm);
  };
  j["step"] = rows_json(f.step, step);
  j["step_large_run"] = f.step_large_run;
  j["step_large"] = rows_json(f.step_large, step);
  j["aggressive"] =
      rows_json(f.aggressive, [](json& x, const ComparisonFindings::AggressiveRow& r) {
        axes_json(x, r);
        x["max_error_cm"] = to_json(r.max_error_cm);
      });
  j["timing_alone"] = f.timing_alone;
  j["computation"] =
      rows_json(f.computation, [](json& x, const ComparisonFindings::ComputationRow& r) {
        x["mean_us"] = to_json(r.mean_us);
        x["median_us"] = to_json(r.median_us);
        x["p99_us"] = to_json(r.p99_us);
        x["max_us"] = to_json(r.max_us);
      });
  j["runs"] = rows_json(f.runs, [](json& x, const ComparisonFindings::RunsRow& r) {
    x["scenario"] = r.scenario;
    x["runs"] = r.runs;
    x["crashed"] = r.crashed;
    x["solver_failures"] = r.solver_failures;
    x["saturated_pct"] = to_json(r.saturated_pct);
    x["force_error_n"] = to_json(r.force_error_n);
  });
  const auto difference = [](json& x, const ComparisonFindings::HoverDifference& d) {
    x["ours_cm"] = number(d.ours_cm);
    x["paper_cm"] = number(d.paper_cm);
    x["paper_over_ours"] = number(d.paper_over_ours);
  };
  j["hover_differences"] = rows_json(f.hover_differences, difference);
  j["hover_wind_differences"] = rows_json(f.hover_wind_differences, difference);
  const auto& s = f.step_difference;
  j["step_difference"] = {{"shown", s.shown},
                          {"lmpc_rise_s", number(s.lmpc_rise_s)},
                          {"paper_lmpc_rise_s", number(s.paper_lmpc_rise_s)},
                          {"nmpc_shown", s.nmpc_shown},
                          {"nmpc_rise_s", number(s.nmpc_rise_s)},
                          {"paper_nmpc_rise_s", number(s.paper_nmpc_rise_s)},
                          {"nmpc_faster", s.nmpc_faster}};
  const auto& d = f.large_step_difference;
  j["large_step_difference"] = {
      {"shown", d.shown},
      {"nmpc_rise_s", number(d.nmpc_rise_s)},
      {"lmpc_rise_s", number(d.lmpc_rise_s)},
      {"rise_difference_pct", number(d.rise_difference_pct)},
      {"nmpc_faster", d.nmpc_faster},
      {"nmpc_max_altitude_error_cm", number(d.nmpc_max_altitude_error_cm)},
      {"lmpc_max_altitude_error_cm", number(d.lmpc_max_altitude_error_cm)},
      {"some_crashed", d.some_crashed},
      {"paper_mechanism", d.paper_mechanism},
      {"no_edge", d.no_edge},
      {"gain_large", d.gain_large},
      {"paper_gain_pct", number(d.paper_gain_pct)}};
  j["aggressive_differences"] = json::array();
  for (const auto& a : f.aggressive_differences) {
    json x = ctrl(a.controller, a.label);
    x["ours_cm"] = number(a.ours_cm);
    x["paper_cm"] = number(a.paper_cm);
    x["reference_peak_speed_mps"] = number(a.reference_peak_speed_mps);
    x["reference_peak_acceleration_mps2"] = number(a.reference_peak_acceleration_mps2);
    j["aggressive_differences"].push_back(x);
  }
  const auto& o = f.solve_time_ordering;
  j["solve_time_ordering"] = {{"shown", o.shown},
                              {"ours_nmpc_over_lmpc", number(o.ours_nmpc_over_lmpc)},
                              {"paper_lmpc_over_nmpc", number(o.paper_lmpc_over_nmpc)},
                              {"paper_lmpc_ms", number(o.paper_lmpc_ms)},
                              {"paper_nmpc_ms", number(o.paper_nmpc_ms)}};
  return j;
}

}  // namespace

ReportFigure report_figure(const MeanStd& m, double scale) {
  if (m.count == 0) return ReportFigure{std::nan(""), std::nan(""), false};
  return ReportFigure{m.mean * scale, m.std * scale, m.count > 1};
}

ComparisonFindings comparison_findings(const std::vector<ComparisonAggregate>& a, int seeds,
                                       const std::vector<RunResult>& timing_runs) {
  const std::vector<std::string> ctrls = controllers_of(a);
  const PaperFigures& paper = paper_figures();
  ComparisonFindings f;
  f.seeds = seeds;
  f.one_seed = seeds == 1;
  f.paper_computer = paper.computer;
  for (const PaperMpcFigures& p : paper.mpcs) {
    ComparisonFindings::PaperMpc x;
    x.controller = p.controller;
    x.label = upper(p.controller);
    for (int w = 0; w < 2; ++w) {
      for (int i = 0; i < 3; ++i) x.hover_axes_cm[w][i] = p.hover_axes_cm[w][i];
      x.hover_total_cm[w] = p.hover_total_cm[w];
    }
    x.rise_s = p.rise_s;
    x.overshoot_pct = p.overshoot_pct;
    x.aggressive_rmse_cm = p.aggressive_rmse_cm;
    x.solve_mean_us = p.solve_mean_ms * 1000;
    f.paper.push_back(x);
  }
  hover_findings(a, ctrls, &f);
  step_findings(a, ctrls, &f);
  aggressive_findings(a, ctrls, timing_runs, &f);
  for (const ComparisonAggregate& x : a) {
    f.runs.push_back({x.scenario, x.controller, upper(x.controller), x.runs, x.crashed,
                      x.solver_failures, report_figure(x.saturation_fraction, 100),
                      report_figure(x.force_error_n)});
  }
  difference_findings(a, &f);
  return f;
}

std::string comparison_findings_json(const ComparisonFindings& findings) {
  return to_json(findings).dump(2);
}

std::string comparison_report(const ComparisonFindings& findings, const std::string& plots_note,
                              const std::string& sweep_sections) {
  json data = to_json(findings);
  data["plots_note"] = plots_note;
  data["sweep_sections"] = sweep_sections;
  return detail::render_template("config/reports/comparison.md", data);
}

std::string plots_note(const PlotsFindings& p) {
  using Status = PlotsFindings::Status;
  json data = {{"script", p.script}, {"exit_status", p.exit_status}, {"pngs", p.pngs}};
  const std::pair<Status, const char*> statuses[] = {
      {Status::kNotRequested, "not_requested"},
      {Status::kScriptMissing, "script_missing"},
      {Status::kNoPython, "no_python"},
      {Status::kSweepPlotsDrawn, "sweep_plots_drawn"},
      {Status::kSweepPlotsFailed, "sweep_plots_failed"},
      {Status::kScriptFailed, "script_failed"},
      {Status::kDrawn, "drawn"}};
  for (const auto& [status, name] : statuses) data[name] = p.status == status;
  // Each of the template's notes ends with a line break; the report adds its own.
  std::string note = detail::render_template("config/reports/plots.md", data);
  if (!note.empty() && note.back() == '\n') note.pop_back();
  return note;
}

std::string sweep_only_report(const std::string& sweep_sections, const std::string& plots_note) {
  return detail::render_template("config/reports/sweep_only.md",
                                 {{"sweep_sections", sweep_sections}, {"plots_note", plots_note}});
}

std::string comparison_report(const std::vector<ComparisonAggregate>& a, int seeds,
                              const std::string& plots_note,
                              const std::vector<RunResult>& timing_runs) {
  return comparison_report(comparison_findings(a, seeds, timing_runs), plots_note);
}

}  // namespace mavmpc
