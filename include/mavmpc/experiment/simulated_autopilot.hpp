#pragma once
/// \file `mavmpc sim`: the project's simulator behind a minimal MAVLink autopilot, so `mavmpc fly`
/// can be tested end to end on one machine (software in the loop). It behaves as PX4 does towards
/// an offboard computer: heartbeats with its mode and armed state, COMMAND_LONG for streams
/// (SET_MESSAGE_INTERVAL), arming and the mode (offboard refused unless set-points stream),
/// TIMESYNC answers, ODOMETRY at the sensor's rate and latency (or LOCAL_POSITION_NED +
/// ATTITUDE_QUATERNION), and SET_ATTITUDE_TARGET into the simulated attitude controller. When
/// set-points stop in offboard it holds the last one for the offboard-loss timeout, then levels
/// and holds hover thrust (its failsafe: PX4's COM_OF_LOSS_T, then COM_OBL_RC_ACT).

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mavmpc/core/types.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/flight/metrics.hpp"
#include "mavmpc/mavlink/link.hpp"

namespace mavmpc::mavlink {

/// A time window in which the simulated vehicle sends nothing (a link outage), sim time [s].
struct LinkOutage {
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct SimulatedAutopilotSettings {
  bool offer_odometry = true;  ///< false: refuse ODOMETRY, as an autopilot without it would
  double offboard_loss_timeout_s = 0.5;  ///< hold the last set-point this long [s]
  /// Exit this long after the last set-point, once set-points have come [s].
  double exit_after_silence_s = 3.0;
  /// Exit at the scenario's duration plus this (the flight starts after the link is up) [s].
  double margin_s = 15.0;
  std::vector<LinkOutage> outages;
  /// Start this far from the reference's first point [m] (ENU), like a vehicle that is not
  /// where the mission starts (`--start-offset X,Y,Z`).
  Vec3 start_offset_m = Vec3::Zero();
  void validate() const;
};

/// One sample of the simulated vehicle (logged at the control rate).
struct SimulatedAutopilotSample {
  double time_s = 0.0;
  VehicleState truth;
  AttitudeCommand command;  ///< what the attitude controller was given
  bool offboard = false;
  bool armed = false;
  bool failsafe = false;  ///< levelled after lost set-points
  bool in_outage = false;
};

struct SimulatedAutopilotReport {
  std::vector<SimulatedAutopilotSample> samples;
  LinkStats link;
  bool crashed = false;
  std::string crash_reason;
  std::string end_reason;
  long setpoints_received = 0;
  long setpoints_rejected = 0;  ///< non-finite or with another type mask
  long realtime_overruns = 0;   ///< plant steps that started late by more than 5 ms
  std::vector<std::string> events;
};

/// Runs the simulated vehicle until an exit condition (see the settings) or stop. Throws
/// ConfigError on invalid settings or a vehicle without a `mavlink:` section.
SimulatedAutopilotReport run_simulated_autopilot(
    const Scenario& scenario, MavlinkLink& link, const SimulatedAutopilotSettings& settings,
    const std::atomic<bool>& stop, const std::function<void(const std::string&)>& on_event);

}  // namespace mavmpc::mavlink
