// `mavmpc sim`: the simulator as a MAVLink vehicle (software in the loop for `mavmpc fly`).
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "mavlink_io.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/experiment/simulated_autopilot.hpp"
#include "realtime_options.hpp"

namespace mavmpc::cli {
namespace {

struct SimOptions {
  std::string scenario;
  std::string url;
  std::string out;
  bool realtime = true;
  bool no_odometry = false;
  bool quiet = false;
  std::vector<std::string> outages;
  std::vector<double> start_offset;
  mavlink::SimulatedAutopilotSettings settings;
  RealtimeSettings realtime_setup;
};

mavlink::LinkOutage parse_outage(const std::string& text) {
  const std::size_t colon = text.find(':');
  std::size_t used_a = 0;
  std::size_t used_b = 0;
  mavlink::LinkOutage o;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    o.start_s = std::stod(text.substr(0, colon), &used_a);
    o.duration_s = std::stod(text.substr(colon + 1), &used_b);
  } catch (const std::exception&) {
    used_a = 0;
  }
  if (colon == std::string::npos || used_a != colon || used_b != text.size() - colon - 1) {
    throw ConfigError("--outage '" + text +
                      "': expected START:DURATION in seconds of simulated time, e.g. 6:0.5");
  }
  return o;
}

void write_sim_log(const std::filesystem::path& path, const mavlink::SimulatedAutopilotReport& r) {
  AtomicFile file(path);
  std::ostream& f = file.stream();
  f << "t,x,y,z,vx,vy,vz,roll,pitch,yaw,cmd_roll,cmd_pitch,cmd_yaw_rate,cmd_thrust,offboard,"
       "armed,failsafe,outage\n";
  f << std::setprecision(7);
  for (const auto& s : r.samples) {
    const EulerAngles e = euler_from_quaternion(s.truth.attitude);
    const VehicleState& x = s.truth;
    f << s.time_s << ',' << x.position_m.x() << ',' << x.position_m.y() << ',' << x.position_m.z()
      << ',' << x.velocity_mps.x() << ',' << x.velocity_mps.y() << ',' << x.velocity_mps.z() << ','
      << e.roll_rad << ',' << e.pitch_rad << ',' << e.yaw_rad << ',' << s.command.roll_rad << ','
      << s.command.pitch_rad << ',' << s.command.yaw_rate_radps << ',' << s.command.thrust_n << ','
      << s.offboard << ',' << s.armed << ',' << s.failsafe << ',' << s.in_outage << '\n';
  }
  file.commit();
}

void sim_command(SimOptions o) {
  Scenario scenario = load_scenario_file(o.scenario);
  scenario.validate();
  for (const std::string& text : o.outages) o.settings.outages.push_back(parse_outage(text));
  o.settings.offer_odometry = !o.no_odometry;
  if (!o.start_offset.empty()) {
    o.settings.start_offset_m = Vec3(o.start_offset[0], o.start_offset[1], o.start_offset[2]);
  }
  o.settings.validate();
  apply_realtime_options(o.realtime_setup, o.quiet);
  std::optional<OutputDirectoryLock> lock;
  if (!o.out.empty()) lock.emplace(o.out, "mavmpc sim --mavlink " + o.url);
  mavlink::MavlinkLink link(mavlink::open_transport(mavlink::parse_connection_url(o.url)), 1,
                            mavlink::kCompIdAutopilot1);
  install_stop_signals();
  const bool quiet = o.quiet;
  const auto print = [quiet](const std::string& line) {
    if (!quiet) std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  const mavlink::SimulatedAutopilotReport r =
      mavlink::run_simulated_autopilot(scenario, link, o.settings, stop_requested(), print);
  double max_tilt_deg = 0.0;
  for (const auto& s : r.samples) {
    const double c = std::clamp((s.truth.attitude * Vec3::UnitZ()).z(), -1.0, 1.0);
    max_tilt_deg = std::max(max_tilt_deg, std::acos(c) * 180.0 / kPi);
  }
  if (!o.out.empty()) {
    const std::filesystem::path out(o.out);
    write_sim_log(out / "sim_log.csv", r);
    nlohmann::json j;
    j["scenario"] = scenario.name;
    j["crashed"] = r.crashed;
    j["crash_reason"] = r.crash_reason;
    j["end_reason"] = r.end_reason;
    j["setpoints_received"] = r.setpoints_received;
    j["setpoints_rejected"] = r.setpoints_rejected;
    j["realtime_overruns"] = r.realtime_overruns;
    j["max_tilt_deg"] = max_tilt_deg;
    j["link"] = link_stats_json(r.link);
    j["events"] = r.events;
    write_text_file(out / "sim_results.json", j.dump(2) + "\n");  // last: the run is complete
  }
  if (!quiet) {
    std::printf("sim: %ld set-points received (%ld rejected), max tilt %.1f deg, %s\n",
                r.setpoints_received, r.setpoints_rejected, max_tilt_deg,
                r.crashed ? ("CRASHED: " + r.crash_reason).c_str() : "no crash");
  }
  set_exit_code(r.crashed ? 1 : (stop_requested() ? 130 : 0));
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sim = app.add_subcommand(
      "sim",
      "Run the scenario's simulator (plant, wind, sensor) as a MAVLink v2 vehicle with a minimal "
      "PX4-like autopilot, for `mavmpc fly` (software in the loop). Starts airborne, armed, in "
      "position-hold (level, hover thrust); follows SET_ATTITUDE_TARGET in offboard mode; exits "
      "a few seconds after set-points stop, or after the scenario's duration plus a margin");
  sim->add_option("--scenario", o->scenario, "Scenario file (YAML)")->required();
  sim->add_option("--mavlink", o->url,
                  "Connection: udpout://HOST:PORT (send to `fly` listening there), "
                  "udpin://HOST:PORT, serial://DEVICE:BAUD")
      ->required();
  sim->add_flag("--realtime", o->realtime,
                "Pace by the wall clock (the default and only mode: no lock-step)");
  sim->add_option("--out", o->out, "Write sim_log.csv and sim_results.json (true state) here");
  sim->add_option("--outage", o->outages,
                  "START:DURATION [s, simulated time]: send and accept nothing in that window "
                  "(link-loss tests); may repeat");
  sim->add_flag("--no-odometry", o->no_odometry,
                "Refuse ODOMETRY streams (fly then uses LOCAL_POSITION_NED + ATTITUDE_QUATERNION)");
  sim->add_option("--offboard-loss-timeout", o->settings.offboard_loss_timeout_s,
                  "Hold the last set-point this long, then level (failsafe) [s]")
      ->default_val(0.5);
  sim->add_option("--exit-after-silence", o->settings.exit_after_silence_s,
                  "Exit this long after the last set-point [s]")
      ->default_val(3.0);
  sim->add_option("--start-offset", o->start_offset,
                  "Start this far from the reference's first point: X,Y,Z [m] (ENU)")
      ->delimiter(',')
      ->expected(3);
  sim->add_flag("--quiet", o->quiet, "Print nothing but errors");
  add_realtime_options(sim, &o->realtime_setup);
  sim->callback([o]() { sim_command(*o); });
}

}  // namespace mavmpc::cli
