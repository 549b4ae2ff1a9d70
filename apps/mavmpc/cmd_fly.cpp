// `mavmpc fly`: fly a PX4 or ArduPilot vehicle (or `mavmpc sim`) over MAVLink v2.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "cli_values.hpp"
#include "commands.hpp"
#include "mavlink_io.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/output_files.hpp"
#include "mavmpc/experiment/controller_factory.hpp"
#include "mavmpc/experiment/results_io.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/mavlink/offboard_session.hpp"
#include "realtime_options.hpp"

namespace mavmpc::cli {
namespace {

struct FlyOptions {
  std::string scenario;
  std::string controller;
  std::string url;
  std::string out;
  std::optional<std::string> duration_s;  // unset: the scenario's
  bool quiet = false;
  std::string setpoints = "attitude";
  std::string reference = "start";
  mavlink::OffboardSettings settings;
  RealtimeSettings realtime_setup;
};

int exit_code_of(mavlink::OffboardEnd e) {
  switch (e) {
    case mavlink::OffboardEnd::kDuration:
    case mavlink::OffboardEnd::kLanded:
      return 0;
    case mavlink::OffboardEnd::kNotFollowing:
      return 5;
    case mavlink::OffboardEnd::kVehicleTookOver:
      return 6;
    case mavlink::OffboardEnd::kSafetyLimit:
      return 1;
    case mavlink::OffboardEnd::kLinkLost:
    case mavlink::OffboardEnd::kNoHeartbeat:
    case mavlink::OffboardEnd::kNoOdometry:
      return 3;
    case mavlink::OffboardEnd::kCommandRefused:
      return 4;
    case mavlink::OffboardEnd::kInterrupted:
      return 130;
  }
  return 1;
}

void fly_command(FlyOptions o) {
  Scenario scenario = load_scenario_file(o.scenario);
  if (o.duration_s) apply_duration_override(*o.duration_s, &scenario);
  o.settings.duration_s = scenario.duration_s;
  const GroundSettings& ground = scenario.sim.ground;
  o.settings.ground_height_m =
      ground.enabled ? std::optional<double>(ground.height_m) : std::nullopt;
  scenario.validate();
  o.settings.validate();
  apply_realtime_options(o.realtime_setup, o.quiet);  // refused: exit 2 before anything is flown
  if (o.controller.empty()) {
    if (o.settings.setpoints != mavlink::OffboardSettings::Setpoints::kPosition) {
      throw ConfigError("mavmpc fly: '--controller' is required (allowed: " +
                        cli::controller_option_help() + "), except with --setpoints position");
    }
    o.controller = "pid";  // not used: the autopilot's own position controller flies
  }
  std::unique_ptr<Controller> controller = make_controller(o.controller, scenario);
  // Locked before the flight: another run cannot write here while we fly.
  const OutputDirectoryLock lock(o.out, "mavmpc fly --mavlink " + o.url);
  const std::filesystem::path& out = lock.dir();
  mavlink::MavlinkLink link(mavlink::open_transport(mavlink::parse_connection_url(o.url)), 1,
                            mavlink::kCompIdOnboardComputer);
  install_stop_signals();
  const bool quiet = o.quiet;
  const auto print = [quiet](const std::string& line) {
    if (!quiet) std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  mavlink::OffboardReport r =
      mavlink::fly_offboard(scenario, model_vehicle(scenario.vehicle, scenario.faults), *controller,
                            link, o.settings, stop_requested(), print);
  r.run.seed = scenario.seed;  // the scenario's, as `mavmpc run` writes it

  {
    AtomicFile log(out / "log.csv");
    write_log_csv(log.stream(), r.run);
    log.commit();
  }
  nlohmann::json results = nlohmann::json::parse(results_json(r.run));
  results["source"] = "mavlink";
  results["truth_is_vehicle_estimate"] = true;
  results["end"] = mavlink::to_string(r.end);
  results["end_detail"] = r.end_detail;
  nlohmann::json link_json = link_stats_json(r.link);
  link_json["url"] = o.url;
  link_json["vehicle_system_id"] = r.vehicle_system_id;
  link_json["vehicle_component_id"] = r.vehicle_component_id;
  link_json["vehicle_autopilot"] = r.vehicle_autopilot;
  link_json["clock_synchronised"] = r.clock_synchronised;
  link_json["odometry_age_ms"] = timing_json(r.odometry_age_ms);
  link_json["odometry_to_setpoint_us"] = timing_json(r.loop_latency_us);
  link_json["odometry_gaps"] = r.odometry_gaps;
  link_json["unusable_state_messages"] = r.unusable_state_messages;
  link_json["setpoints"] = r.setpoint_style;
  link_json["attitude_targets"] = r.attitude_targets;
  link_json["attitude_targets_matched"] = r.attitude_targets_matched;
  results["link"] = link_json;
  const auto number_or_null = [](double v) {
    return std::isnan(v) ? nlohmann::json() : nlohmann::json(v);
  };
  results["reference_offset_m"] = {r.reference_offset_m.x(), r.reference_offset_m.y(),
                                   r.reference_offset_m.z()};
  nlohmann::json params = nlohmann::json::array();
  for (const mavlink::ParameterFinding& f : r.parameters) {
    params.push_back(
        {{"name", f.name}, {"value", f.value}, {"refused", f.refuse}, {"note", f.text}});
  }
  results["autopilot_parameters"] = params;
  results["takeoff_landing"] = {
      {"liftoff_s", number_or_null(r.liftoff_s)},
      {"touchdown_s", number_or_null(r.touchdown_s)},
      {"vehicle_landed_after_s", number_or_null(r.vehicle_landed_after_s)},
      {"vehicle_disarmed_after_s", number_or_null(r.vehicle_disarmed_after_s)}};
  results["events"] = r.events;
  write_text_file(out / "results.json", results.dump(2) + "\n");  // last: the flight is complete
  if (!quiet) {
    if (!r.run.ticks.empty()) std::printf("%s", summary_table({&r.run}).c_str());
    std::printf(
        "link: odometry age p50 %.2f ms p99 %.2f ms; odometry -> set-point p50 %.0f us p99 "
        "%.0f us; %llu CRC errors, %llu lost frames\n",
        r.odometry_age_ms.p50, r.odometry_age_ms.p99, r.loop_latency_us.p50, r.loop_latency_us.p99,
        static_cast<unsigned long long>(r.link.parser.crc_errors),
        static_cast<unsigned long long>(r.link.sequence_gaps));
    std::printf("wrote %s and %s\n", (out / "log.csv").c_str(), (out / "results.json").c_str());
  }
  set_exit_code(exit_code_of(r.end));
}

}  // namespace

void add_fly_command(CLI::App& app) {
  auto o = std::make_shared<FlyOptions>();
  CLI::App* fly = app.add_subcommand(
      "fly",
      "Fly a MAVLink v2 vehicle (PX4, ArduPilot, or `mavmpc sim`) with SET_ATTITUDE_TARGET: the "
      "scenario gives the vehicle file (with its `mavlink:` throttle map), the controller "
      "settings and the reference; its simulation, wind and sensor sections are ignored. The "
      "reference clock starts at the first odometry. Writes log.csv (the 'true' columns are the "
      "vehicle's own estimate) and results.json with link statistics. Exit: 0 done, 1 safety "
      "limit or too far from an absolute reference, 2 bad input, 3 link (no heartbeat, no "
      "odometry, lost), 4 arming, mode or take-off refused or unanswered, 5 the vehicle does not "
      "take the set-points (or a parameter says it would misread them), 6 the vehicle left the "
      "offboard mode or disarmed on its own, 130 interrupted");
  fly->add_option("--scenario", o->scenario, "Scenario file (YAML)")->required();
  fly->add_option("--controller", o->controller,
                  cli::controller_option_help() + " (not with --setpoints position)");
  fly->add_option("--mavlink", o->url,
                  "Connection: udpin://HOST:PORT (listen), udpout://HOST:PORT (send to), "
                  "serial://DEVICE:BAUD (UART, 8N1)")
      ->required();
  fly->add_option("--out", o->out, "Output directory")->required();
  fly->add_option("--duration", o->duration_s, "Flight time [s] (default: the scenario's)");
  fly->add_flag("--arm", o->settings.arm, "Arm the vehicle once set-points stream");
  fly->add_flag("--offboard", o->settings.offboard,
                "Switch to OFFBOARD (PX4) / GUIDED_NOGPS (ArduPilot) once set-points stream");
  fly->add_option("--link-timeout", o->settings.link_timeout_s,
                  "Stop commanding after this long without a message from the vehicle [s]")
      ->default_val(1.0);
  fly->add_option("--heartbeat-timeout", o->settings.heartbeat_timeout_s,
                  "Wait this long for the vehicle's heartbeat [s]")
      ->default_val(10.0);
  fly->add_option("--shutdown-hover", o->settings.shutdown_hover_s,
                  "Level hover set-points sent before stopping (end or SIGINT/SIGTERM) [s]")
      ->default_val(1.0);
  fly->add_option("--setpoints", o->setpoints,
                  "attitude: the controller's SET_ATTITUDE_TARGET (default); position: the "
                  "reference as SET_POSITION_TARGET_LOCAL_NED for the autopilot's own position "
                  "controller (ArduPilot GUIDED, PX4 OFFBOARD), the baseline to compare against")
      ->check(CLI::IsMember({"attitude", "position"}))
      ->default_val("attitude");
  fly->add_option("--reference", o->reference,
                  "start: the reference moved to start where the vehicle is (default); "
                  "absolute: as the scenario gives it, in the vehicle's local frame")
      ->check(CLI::IsMember({"start", "absolute"}))
      ->default_val("start");
  fly->add_option("--max-start-distance", o->settings.max_start_distance_m,
                  "With --reference absolute: refuse a vehicle farther than this from the "
                  "reference's start [m]")
      ->default_val(0.5);
  fly->add_flag("!--no-parameter-check", o->settings.check_parameters,
                "Do not read the autopilot parameters that change the set-points");
  fly->add_flag("!--no-follow-check", o->settings.check_following,
                "Do not end the flight when the vehicle does not take the set-points");
  fly->add_option("--spool-up", o->settings.spool_up_s,
                  "A take-off waits this long after arming (motor spool-up) [s]")
      ->default_val(1.0);
  fly->add_option("--arm-timeout", o->settings.arm_timeout_s,
                  "A take-off ends the flight if not armed and in the offboard mode by then [s]")
      ->default_val(15.0);
  fly->add_flag("--quiet", o->quiet, "Print nothing but errors");
  add_realtime_options(fly, &o->realtime_setup);
  fly->callback([o]() {
    o->settings.setpoints = o->setpoints == "position"
                                ? mavlink::OffboardSettings::Setpoints::kPosition
                                : mavlink::OffboardSettings::Setpoints::kAttitude;
    o->settings.reference_origin = o->reference == "absolute"
                                       ? mavlink::OffboardSettings::ReferenceOrigin::kAbsolute
                                       : mavlink::OffboardSettings::ReferenceOrigin::kStart;
    fly_command(*o);
  });
}

}  // namespace mavmpc::cli
