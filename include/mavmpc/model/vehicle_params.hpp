#pragma once
/// \file Vehicle (airframe) parameters: what a vehicle file under config/vehicles/ holds.

#include <optional>
#include <string>
#include <vector>

#include "mavmpc/core/enum_names.hpp"
#include "mavmpc/core/setting_fields.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc {

/// Rotor layout. "X" puts the body x axis between two arms, "plus" along an arm.
enum class FrameLayout { kQuadX, kQuadPlus, kHexaX, kHexaPlus };
const char* to_string(FrameLayout layout);
/// The words of `layout:` in the vehicle files, and of to_string.
inline constexpr EnumName<FrameLayout> kFrameLayoutNames[] = {
    {FrameLayout::kQuadX, "quad_x"},
    {FrameLayout::kQuadPlus, "quad_plus"},
    {FrameLayout::kHexaX, "hexa_x"},
    {FrameLayout::kHexaPlus, "hexa_plus"}};

/// One rotor: where it sits and which way its reaction moment turns the body.
struct RotorSpec {
  Vec3 position_m = Vec3::Zero();  ///< rotor hub in the body frame [m]
  /// +1 or -1: the reaction moment about body z is yaw_moment_sign * k_m * F_i (eq. 2b, where the
  /// sign is (-1)^(i-1) for rotor i counted from 1 around the frame).
  double yaw_moment_sign = 1.0;
};

/// First-order closed-loop attitude response identified on the vehicle (eq. 5, Table 2).
struct AttitudeLoopModel {
  double roll_time_constant_s = 0.1901;   ///< tau_phi [s]
  double pitch_time_constant_s = 0.1721;  ///< tau_theta [s]
  double roll_gain = 0.91;                ///< k_phi [-]
  double pitch_gain = 0.96;               ///< k_theta [-]
  /// Pure delay between sending a command and the attitude loop responding [s], in [0, 0.5]
  /// (`attitude_model.delay_s`, optional, default 0; `mavmpc sysid --delay` fits it). Part of the
  /// identified model, like tau and k: the state predictor (estimation/state_predictor.hpp)
  /// compensates it for every controller. The simulator's own extra delay is
  /// SimSettings::command_delay_s.
  double delay_s = 0.0;

  static auto fields();
};

inline auto AttitudeLoopModel::fields() {
  using S = AttitudeLoopModel;
  return std::make_tuple(
      setting("roll_time_constant_s", &S::roll_time_constant_s, "s", Range::open_closed(0.0, 10.0),
              "tau_phi of eq. (5)"),
      setting("pitch_time_constant_s", &S::pitch_time_constant_s, "s",
              Range::open_closed(0.0, 10.0), "tau_theta of eq. (5)"),
      setting("roll_gain", &S::roll_gain, "", Range::open_closed(0.0, 2.0), "k_phi of eq. (5)"),
      setting("pitch_gain", &S::pitch_gain, "", Range::open_closed(0.0, 2.0), "k_theta of eq. (5)"),
      setting("delay_s", &S::delay_s, "s", Range::closed(0.0, 0.5),
              "optional: pure delay before the response (`mavmpc sysid --delay` fits it)")
          .with(kSettingOptionalKey));
}

/// Command limits (the set U of eq. 7 plus the yaw-rate limit).
struct CommandLimits {
  double roll_max_rad = kPi / 4;        ///< |phi_cmd| limit [rad] (Table 2: 45 deg)
  double pitch_max_rad = kPi / 4;       ///< |theta_cmd| limit [rad] (Table 2: 45 deg)
  double yaw_rate_max_radps = kPi / 2;  ///< |psi_dot_cmd| limit [rad/s]
  double thrust_min_n = 13.5;           ///< T_cmd,min [N] (Table 2)
  double thrust_max_n = 40.3;           ///< T_cmd,max [N] (Table 2)

  static auto fields();
};

inline auto CommandLimits::fields() {
  using S = CommandLimits;
  const Range tilt_deg{0.0, 90.0, false, false};
  return std::make_tuple(
      angle_setting_deg<S>("roll_max_deg", "roll_max_rad", &S::roll_max_rad, tilt_deg,
                           "|phi_cmd| limit (the set U of eq. 7)"),
      angle_setting_deg<S>("pitch_max_deg", "pitch_max_rad", &S::pitch_max_rad, tilt_deg,
                           "|theta_cmd| limit"),
      // Held in rad/s, given in deg/s.
      SettingField<S, double>{"yaw_rate_max_deg_s", "yaw_rate_max_radps", &S::yaw_rate_max_radps,
                              "deg/s", Range::open_closed(0.0, 3600.0), "|yaw-rate command| limit",
                              kSettingDegrees},
      setting("thrust_min_n", &S::thrust_min_n, "N", Range::closed(0.0, 1e5), "T_cmd,min"),
      setting("thrust_max_n", &S::thrust_max_n, "N", Range::open_closed(0.0, 1e5),
              "T_cmd,max, above thrust_min_n"));
}

/// Gains of the vehicle's own low-level attitude controller (the autopilot the outer loop talks
/// to). Attitude error -> desired body rate (P, with a command scale), body-rate error -> angular
/// acceleration (P + D), times the inertia.
struct AttitudeControllerGains {
  double rate_hz = 1000.0;            ///< loop rate [Hz]; a divisor of the simulation rate
  double roll_p = 5.45;               ///< desired roll rate per rad of roll error [1/s]
  double pitch_p = 6.0;               ///< desired pitch rate per rad of pitch error [1/s]
  double roll_command_scale = 0.91;   ///< steady-state roll per commanded roll [-]
  double pitch_command_scale = 0.96;  ///< steady-state pitch per commanded pitch [-]
  double rate_p_roll = 30.0;          ///< roll-rate loop gain [1/s]
  double rate_p_pitch = 30.0;         ///< pitch-rate loop gain [1/s]
  double rate_p_yaw = 10.0;           ///< yaw-rate loop gain [1/s]
  double rate_d = 0.0;                ///< rate-loop derivative gain [-] (on measured rate)

  static auto fields();
};

inline auto AttitudeControllerGains::fields() {
  using S = AttitudeControllerGains;
  const Range gain = Range::open_closed(0.0, 1e4);
  return std::make_tuple(
      setting("rate_hz", &S::rate_hz, "Hz", Range::closed(10.0, 10000.0),
              "loop rate, a divisor of the simulation rate"),
      setting("roll_p", &S::roll_p, "1/s", gain, "desired roll rate per rad of roll error"),
      setting("pitch_p", &S::pitch_p, "1/s", gain, "desired pitch rate per rad of pitch error"),
      setting("roll_command_scale", &S::roll_command_scale, "", Range::open_closed(0.0, 2.0),
              "steady-state roll per commanded roll"),
      setting("pitch_command_scale", &S::pitch_command_scale, "", Range::open_closed(0.0, 2.0),
              "steady-state pitch per commanded pitch"),
      setting("rate_p_roll", &S::rate_p_roll, "1/s", gain, "roll-rate loop gain"),
      setting("rate_p_pitch", &S::rate_p_pitch, "1/s", gain, "pitch-rate loop gain"),
      setting("rate_p_yaw", &S::rate_p_yaw, "1/s", gain, "yaw-rate loop gain"),
      setting("rate_d", &S::rate_d, "", Range::closed(0.0, 1e3),
              "optional: rate-loop derivative gain (on the measured rate)")
          .with(kSettingOptionalKey));
}

/// How the vehicle's autopilot maps SET_ATTITUDE_TARGET's normalised throttle to thrust
/// (mavlink/throttle_map.hpp). Vehicle file section `mavlink:` (optional; `mavmpc fly` and
/// `mavmpc sim` need it).
struct ThrottleMapSettings {
  double hover_throttle = 0.5;       ///< throttle that holds hover [-], in (0.05, 0.95)
  double thrust_model_factor = 0.0;  ///< PX4's THR_MDL_FAC [-], in [0, 1]

  static auto fields();
  void validate(const std::string& where) const;
};

inline auto ThrottleMapSettings::fields() {
  using S = ThrottleMapSettings;
  return std::make_tuple(
      // A hover throttle near 0 or 1 leaves no control authority (and is a measurement error).
      setting("hover_throttle", &S::hover_throttle, "", Range{0.05, 0.95, false, false},
              "throttle that holds hover"),
      setting("thrust_model_factor", &S::thrust_model_factor, "", Range::closed(0.0, 1.0),
              "optional: PX4's THR_MDL_FAC, T/T_full = f u^2 + (1 - f) u")
          .with(kSettingOptionalKey));
}

/// Everything the simulator and the controllers need to know about one airframe.
struct VehicleParams {
  std::string name = "unnamed";
  double mass_kg = 3.42;                                         ///< m [kg]
  Mat3 inertia_kgm2 = Vec3(0.0609, 0.0688, 0.129).asDiagonal();  ///< J about the CoG [kg m^2]
  FrameLayout layout = FrameLayout::kHexaX;
  double arm_length_m = 0.2895;           ///< hub distance from the CoG [m]
  std::vector<RotorSpec> rotors;          ///< filled from layout and arm_length_m
  double thrust_constant = 1.269e-5;      ///< k_n: F_i = k_n n_i^2 [N s^2/rad^2] (eq. 2a)
  double moment_constant_m = 0.016754;    ///< k_m: M_i = k_m F_i [m] (eq. 2b)
  double motor_time_constant_s = 0.0182;  ///< first-order rotor-speed lag [s]
  double rotor_speed_min_radps = 100.0;   ///< idle rotor speed [rad/s]
  double rotor_speed_max_radps = 1047.2;  ///< [rad/s]
  /// k_D of K_drag = diag(k_D, k_D, 0): F_aero = f_T K_drag R^T v_rel, per newton of thrust
  /// [N/(N m/s) = s/m] (eq. 3b, lumped blade flapping and induced drag).
  double rotor_drag_coefficient = 0.01;
  /// Optional quadratic body drag F = -c |v_rel| v_rel [N s^2/m^2]; 0 disables it.
  double body_drag_coefficient = 0.0;
  AttitudeLoopModel attitude_model;
  CommandLimits limits;
  AttitudeControllerGains attitude_controller;
  /// The throttle map for MAVLink autopilots (`mavlink:`); unset when the file has none.
  std::optional<ThrottleMapSettings> mavlink;

  /// m g [N].
  double hover_thrust_n() const { return mass_kg * kGravity; }
  /// Largest collective thrust the rotors can give [N].
  double max_rotor_thrust_n() const;
  /// The file's numbers at its top level (name, inertia_kgm2 and layout are read by hand; the
  /// sections have their own tables). Every key is required but those flagged optional.
  static auto fields();
  /// Throws ConfigError naming the field, its value and the allowed range (where = file name).
  void validate(const std::string& where = "vehicle") const;
};

inline auto VehicleParams::fields() {
  using S = VehicleParams;
  return std::make_tuple(
      setting("mass_kg", &S::mass_kg, "kg", Range::open_closed(0.0, 1000.0),
              "m; the hover thrust m g must lie inside the thrust limits and below what the "
              "rotors give"),
      setting("arm_length_m", &S::arm_length_m, "m", Range::open_closed(0.0, 10.0),
              "hub distance from the centre of gravity")
          .with(kSettingFixedAfterLoad),
      setting("thrust_constant", &S::thrust_constant, "N s^2/rad^2", Range::open_closed(0.0, 1.0),
              "k_n in F_i = k_n n_i^2 (eq. 2a)"),
      setting("moment_constant_m", &S::moment_constant_m, "m", Range::open_closed(0.0, 1.0),
              "k_m in M_i = k_m F_i (eq. 2b)"),
      setting("motor_time_constant_s", &S::motor_time_constant_s, "s",
              Range::open_closed(0.0, 10.0), "first-order rotor-speed lag"),
      setting("rotor_speed_min_radps", &S::rotor_speed_min_radps, "rad/s",
              Range{0.0, 1e5, true, false}, "idle rotor speed, below rotor_speed_max_radps"),
      setting("rotor_speed_max_radps", &S::rotor_speed_max_radps, "rad/s",
              Range::open_closed(0.0, 1e5), "maximum rotor speed"),
      setting("rotor_drag_coefficient", &S::rotor_drag_coefficient, "s/m", Range::closed(0.0, 10.0),
              "k_D of K_drag = diag(k_D, k_D, 0): F_aero = f_T K_drag R^T v_rel (eq. 3b)"),
      setting("body_drag_coefficient", &S::body_drag_coefficient, "N s^2/m^2",
              Range::closed(0.0, 100.0), "optional: quadratic body drag, 0 disables it")
          .with(kSettingOptionalKey));
}

/// Rotor positions and moment signs for a standard layout, numbered counter-clockwise seen from
/// above starting at the front (first arm at +x for plus, at half the arm spacing for X).
std::vector<RotorSpec> rotors_for_layout(FrameLayout layout, double arm_length_m);

/// The NEO hexacopter of the paper (Table 2) with NEO-class geometry; equals
/// config/vehicles/neo.yaml.
VehicleParams neo_hexacopter();

/// Loads and validates a vehicle file. Throws ConfigError naming file, line, key, value, rule.
VehicleParams load_vehicle_file(const std::string& path);
/// Same, from YAML text; source names it in errors.
VehicleParams parse_vehicle_yaml(const std::string& text, const std::string& source);

}  // namespace mavmpc
