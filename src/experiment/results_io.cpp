#include "mavmpc/experiment/results_io.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/text_format.hpp"

namespace mavmpc {
namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

void put_state(std::string* row, const VehicleState& s) {
  const EulerAngles e = euler_from_quaternion(s.attitude);
  detail::append_format(row, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", s.position_m.x(),
                        s.position_m.y(), s.position_m.z(), s.velocity_mps.x(), s.velocity_mps.y(),
                        s.velocity_mps.z(), e.roll_rad, e.pitch_rad, e.yaw_rad);
}

}  // namespace

void write_log_csv(std::ostream& out, const RunResult& run) {
  out << "time_s"
         ",x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad"
         ",est_x_m,est_y_m,est_z_m,est_vx_mps,est_vy_mps,est_vz_mps,est_roll_rad,est_pitch_rad,"
         "est_yaw_rad"
         ",ref_x_m,ref_y_m,ref_z_m,ref_vx_mps,ref_vy_mps,ref_vz_mps,ref_ax_mps2,ref_ay_mps2,"
         "ref_az_mps2,ref_yaw_rad"
         ",cmd_roll_rad,cmd_pitch_rad,cmd_yaw_rate_radps,cmd_thrust_n"
         ",fext_est_x_n,fext_est_y_n,fext_est_z_n,fext_true_x_n,fext_true_y_n,fext_true_z_n"
         ",wind_x_mps,wind_y_mps,wind_z_mps"
         ",status,iterations,solve_time_us,saturated,odometry_fresh\n";
  // Rows are formatted into a string that grows to fit: a value that prints long (1e299 with
  // %.6f) must never cut a row short of the header's columns.
  std::string row;
  for (const TickRecord& t : run.ticks) {
    row.clear();
    detail::append_format(&row, "%.4f", t.time_s);
    put_state(&row, t.truth);
    put_state(&row, t.estimate);
    const ReferencePoint& r = t.reference;
    detail::append_format(&row, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f",
                          r.position_m.x(), r.position_m.y(), r.position_m.z(), r.velocity_mps.x(),
                          r.velocity_mps.y(), r.velocity_mps.z(), r.acceleration_mps2.x(),
                          r.acceleration_mps2.y(), r.acceleration_mps2.z(), r.yaw_rad);
    const AttitudeCommand& c = t.command;
    detail::append_format(&row, ",%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f",
                          c.roll_rad, c.pitch_rad, c.yaw_rate_radps, c.thrust_n,
                          t.external_force_est_n.x(), t.external_force_est_n.y(),
                          t.external_force_est_n.z(), t.external_force_true_n.x(),
                          t.external_force_true_n.y(), t.external_force_true_n.z(), t.wind_mps.x(),
                          t.wind_mps.y(), t.wind_mps.z());
    detail::append_format(&row, ",%s,%d,%.3f,%d,%d\n", to_string(t.status), t.info.iterations,
                          t.info.solve_time_us, t.saturated ? 1 : 0, t.odometry_fresh ? 1 : 0);
    out << row;
  }
}

std::string results_json(const RunResult& run, int indent) {
  const RunSummary& s = run.summary;
  nlohmann::json j;
  j["controller"] = run.controller;
  j["scenario"] = run.scenario;
  j["seed"] = run.seed;
  j["rmse_m"] = {
      {"x", num(s.rmse.x)}, {"y", num(s.rmse.y)}, {"z", num(s.rmse.z)}, {"xyz", num(s.rmse.xyz)}};
  const RmseResult& w = s.rmse_time_weighted;
  j["rmse_time_weighted_m"] = {
      {"x", num(w.x)}, {"y", num(w.y)}, {"z", num(w.z)}, {"xyz", num(w.xyz)}};
  j["max_error_m"] = num(s.max_error_m);
  j["max_altitude_error_m"] = num(s.max_altitude_error_m);
  j["force_error_n"] = {{"x", num(s.force_error_n.x)},
                        {"y", num(s.force_error_n.y)},
                        {"z", num(s.force_error_n.z)},
                        {"xyz", num(s.force_error_n.xyz)}};
  if (s.step) {
    j["step"] = {{"rise_time_s", num(s.step->rise_time_s)},
                 {"overshoot_pct", num(s.step->overshoot_pct)},
                 {"settling_time_s", num(s.step->settling_time_s)}};
  } else {
    j["step"] = nullptr;
  }
  j["solve_time_us"] = {{"mean", num(s.solve_time_us.mean)},
                        {"p50", num(s.solve_time_us.p50)},
                        {"p99", num(s.solve_time_us.p99)},
                        {"max", num(s.solve_time_us.max)}};
  j["saturation_fraction"] = num(s.saturation_fraction);
  j["command_smoothness"] = {{"roll_rad", num(s.command_smoothness.roll_rad)},
                             {"pitch_rad", num(s.command_smoothness.pitch_rad)},
                             {"roll_pitch_rad", num(s.command_smoothness.roll_pitch_rad)},
                             {"thrust_n", num(s.command_smoothness.thrust_n)}};
  j["max_tilt_rad"] = num(s.max_tilt_rad);
  j["solver_failures"] = s.solver_failures;
  j["invalid_inputs"] = s.invalid_inputs;
  j["stale_state_ticks"] = s.stale_state_ticks;
  j["deadline_misses"] = s.deadline_misses;
  j["iteration_limits"] = s.iteration_limits;
  j["reference_limited_ticks"] = s.reference_limited_ticks;
  j["odometry_rejected"] = s.odometry_rejected;
  j["odometry_outliers"] = s.odometry_outliers;
  j["sink_ticks"] = s.sink_ticks;
  j["max_sink_m"] = num(s.max_sink_m);
  j["yaw_rate_infeasible_ticks"] = s.yaw_rate_infeasible_ticks;
  j["crashed"] = s.crashed;
  j["crash_reason"] = s.crash_reason;
  j["complete"] = s.complete;
  j["stop_reason"] = s.stop_reason;
  j["duration_s"] = num(s.duration_s);
  j["reference"] = {{"peak_speed_mps", num(s.reference_peak_speed_mps)},
                    {"peak_acceleration_mps2", num(s.reference_peak_acceleration_mps2)}};
  // Only for runs that met the ground (take-off/landing, a fall): the paper's runs keep their keys.
  if (s.touchdowns > 0 || s.landed) {
    j["ground"] = {{"touchdowns", s.touchdowns},
                   {"touchdown_speed_mps", num(s.touchdown_speed_mps)},
                   {"touchdown_tilt_deg", num(s.touchdown_tilt_rad * 180.0 / kPi)},
                   {"hardest_touchdown_speed_mps", num(s.hardest_touchdown_speed_mps)},
                   {"hardest_touchdown_time_s", num(s.hardest_touchdown_time_s)},
                   {"landed", s.landed},
                   {"landed_time_s", s.landed ? num(s.landed_time_s) : nlohmann::json()}};
  }
  return j.dump(indent);
}

std::string run_events_text(const RunSummary& s) {
  std::string text;
  if (s.reference_limited_ticks > 0 || s.invalid_inputs > 0 || s.deadline_misses > 0 ||
      s.solver_failures > 0) {
    text = detail::format_text(
        "reference limited on %d ticks, %d invalid inputs, %d deadline misses, %d solver "
        "failures",
        s.reference_limited_ticks, s.invalid_inputs, s.deadline_misses, s.solver_failures);
  }
  if (s.sink_ticks > 0) {
    detail::append_format(&text,
                          "%s%d ticks below the reference height by more than safety.max_sink_m "
                          "(by up to %.2f m): the vehicle cannot hold its height",
                          text.empty() ? "" : "; ", s.sink_ticks, s.max_sink_m);
  }
  if (s.yaw_rate_infeasible_ticks > 0) {
    detail::append_format(&text,
                          "%s%d ticks of a yaw reference turning faster than the yaw-rate limit "
                          "(limits.yaw_rate_max_deg_s): the heading falls behind",
                          text.empty() ? "" : "; ", s.yaw_rate_infeasible_ticks);
  }
  return text;
}

bool could_not_follow(const RunSummary& s) {
  return s.reference_limited_ticks > 0 || s.solver_failures > 0 || s.sink_ticks > 0 ||
         s.yaw_rate_infeasible_ticks > 0;
}

std::string summary_table(const std::vector<const RunResult*>& runs) {
  std::string o;
  detail::append_format(&o, "%-22s %-6s %8s %8s %8s %8s %8s %9s %9s %6s %7s\n", "scenario", "ctrl",
                        "rmse_x", "rmse_y", "rmse_z", "rmse", "max_err", "solve_p50", "solve_p99",
                        "sat%", "crashed");
  detail::append_format(&o, "%-22s %-6s %8s %8s %8s %8s %8s %9s %9s %6s %7s\n", "", "", "[cm]",
                        "[cm]", "[cm]", "[cm]", "[cm]", "[us]", "[us]", "", "");
  for (const RunResult* r : runs) {
    const RunSummary& s = r->summary;
    detail::append_format(&o, "%-22s %-6s %8.2f %8.2f %8.2f %8.2f %8.2f %9.1f %9.1f %6.1f %7s\n",
                          r->scenario.c_str(), r->controller.c_str(), 100 * s.rmse.x,
                          100 * s.rmse.y, 100 * s.rmse.z, 100 * s.rmse.xyz, 100 * s.max_error_m,
                          s.solve_time_us.p50, s.solve_time_us.p99, 100 * s.saturation_fraction,
                          s.crashed ? "YES" : "no");
    if (s.step) {
      detail::append_format(
          &o, "%-22s %-6s step: rise %.2f s, overshoot %.2f %%, settling %.2f s\n", "", "",
          s.step->rise_time_s, s.step->overshoot_pct, s.step->settling_time_s);
    }
    const std::string events = run_events_text(s);
    if (!events.empty()) o += "    events: " + events + "\n";
    if (s.crashed) o += "    crash: " + s.crash_reason + "\n";
    if (s.touchdowns > 0 || s.landed) {
      detail::append_format(&o,
                            "%-22s %-6s ground: %d touchdown(s), hardest %.2f m/s at t = %.2f s, "
                            "last at %.2f m/s, tilt %.1f deg; %s\n",
                            "", "", s.touchdowns, s.hardest_touchdown_speed_mps,
                            s.hardest_touchdown_time_s, s.touchdown_speed_mps,
                            s.touchdown_tilt_rad * 180.0 / kPi,
                            s.landed ? "landed, rotors idle" : "not landed");
    }
    if (!s.complete) o += "    incomplete: " + s.stop_reason + "\n";
  }
  return o;
}

}  // namespace mavmpc
