#pragma once
/// \file The disturbance observer of §6: an extended Kalman filter on the controllers' own
/// model (eq. 3a, 3b, 5, with heading psi), augmented with the external force as a random-walk
/// state and, optionally, the odometry's velocity bias (an output disturbance), driven by the
/// commands actually sent and fed by odometry.

#include <Eigen/Core>
#include <string>

#include "mavmpc/core/types.hpp"
#include "mavmpc/model/attitude_loop_model.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {

/// Noise and limits of the observer. Standard deviations; the filter scales the process noise
/// with the time step (continuous-time white-noise intensities), so it is independent of the
/// odometry rate and robust to jitter and dropped messages.
struct DisturbanceObserverSettings {
  // Measurement noise (match the odometry's noise; defaults match the simulated sensor).
  double position_noise_m = 0.002;     ///< sigma of measured position [m]
  double velocity_noise_mps = 0.01;    ///< sigma of measured velocity [m/s]
  double attitude_noise_rad = 0.0035;  ///< sigma of measured roll, pitch, yaw [rad] (0.2 deg)
  // Process noise (how much the model is trusted).
  double position_process_noise = 0.002;  ///< [m/sqrt(s)]
  double velocity_process_noise = 0.1;    ///< unmodelled acceleration [m/s^2/sqrt(Hz) = m/s^1.5]
  double attitude_process_noise = 0.05;   ///< attitude-loop model error [rad/sqrt(s)]
  double force_random_walk_n = 0.5;       ///< how fast F_ext may change [N/sqrt(s)]
  double initial_force_std_n = 5.0;       ///< prior sigma of F_ext [N]
  double max_force_n = 50.0;              ///< clamp of each component of the estimate [N]
  double max_gap_s = 0.5;                 ///< odometry gap after which the filter restarts [s]
  /// Innovation gate on the position: a message whose position innovation has a Mahalanobis
  /// distance sqrt(nu' S^-1 nu) above this (S = H P H' + R over the three position axes) is an
  /// outlier and ignored [sigma], >= 0; 0 disables the gate. The gate is armed 5 updates after
  /// the filter (re)initialises. 10 sigma never fires on the model's
  /// own errors (millimetres per 10 ms), while a 1 m spike on 2 mm noise is hundreds of sigma.
  double outlier_gate_sigma = 10.0;
  /// After this many outliers in a row the data, not the filter, is believed: the next message
  /// re-initialises the state from the measurement (force kept) [-], in [1, 1000].
  int outlier_max_consecutive = 10;
  /// Force calibration: over the first calibration_duration_s of data the raw estimate is
  /// averaged and then subtracted from every later output (removes a constant bias such as a
  /// thrust-constant error measured at take-off). 0 disables it.
  double calibration_duration_s = 0.0;
  /// A fixed, previously calibrated offset subtracted from the output [N] (world frame).
  Vec3 force_offset_n = Vec3::Zero();
  /// Estimate a bias of the odometry's velocity (measured v = v + b_v, world frame) as a random
  /// walk beside F_ext, so that an estimator whose velocity disagrees with its own position
  /// (ArduPilot's EKF: 1.5-3 cm/s) is not read as a force: offset-free hover on such odometry.
  /// The controllers then get the odometry's velocity minus b_v. Off: the paper's filter.
  bool estimate_velocity_bias = true;
  double velocity_bias_random_walk_mps = 0.002;  ///< how fast b_v may drift [m/s/sqrt(s)], >= 0
  double initial_velocity_bias_std_mps = 0.05;   ///< prior sigma of b_v [m/s], > 0
  double max_velocity_bias_mps = 0.5;            ///< clamp of each component of b_v [m/s]

  /// Throws ConfigError naming the field, the value and the allowed range.
  void validate(const std::string& where = "observer") const;
};

/// What happened to one odometry message.
enum class ObserverStatus {
  kOk,                  ///< predicted and updated
  kInitialised,         ///< first message (or after a reset): state taken from it
  kRestartedAfterGap,   ///< gap longer than max_gap_s, or outlier_max_consecutive outliers in a
                        ///< row: state re-taken from the message, force kept
  kRejectedNonFinite,   ///< NaN/inf in the message: ignored, filter untouched
  kRejectedOutOfOrder,  ///< time stamp not after the last one: ignored, filter untouched
  kRejectedOutlier,     ///< position innovation beyond the gate: ignored, filter untouched
  kCovarianceRepaired,  ///< updated, and the covariance had to be made symmetric PD again
};
const char* to_string(ObserverStatus s);

/// The EKF. State z = (p, v, phi, theta, psi, F_ext, b_v) (15); F_ext in newtons, b_v the
/// odometry's velocity bias in m/s, both world frame; measured (p, v + b_v, phi, theta, psi).
/// Without estimate_velocity_bias b_v stays 0 and uncoupled (exactly the 12-state filter).
/// update() and set_command() never allocate or throw.
class DisturbanceObserver {
 public:
  static constexpr int kStateSize = 15;
  static constexpr int kMeasurementSize = 9;
  static constexpr int kForce = 9;          ///< F_ext: z(9..11)
  static constexpr int kVelocityBias = 12;  ///< b_v: z(12..14)
  using State = Eigen::Matrix<double, kStateSize, 1>;
  using Covariance = Eigen::Matrix<double, kStateSize, kStateSize>;
  using Measurement = Eigen::Matrix<double, kMeasurementSize, 1>;
  using MeasurementJacobian = Eigen::Matrix<double, kMeasurementSize, kStateSize>;

  /// Throws ConfigError on invalid settings or vehicle.
  DisturbanceObserver(const VehicleParams& vehicle, const DisturbanceObserverSettings& settings);

  /// The command sent to the vehicle; it drives the prediction until the next call.
  void set_command(const AttitudeCommand& command) noexcept;
  /// Feeds one odometry message (position, velocity, attitude, time stamp).
  ObserverStatus update(const VehicleState& odometry) noexcept;
  /// Forgets everything; the next message initialises the filter.
  void reset() noexcept;

  bool initialised() const { return initialised_; }
  /// Estimated F_ext [N], world frame: the filter's force minus the calibrated offset, clamped.
  Vec3 external_force_n() const;
  /// The filter's raw force state (before the offset) [N].
  Vec3 raw_force_n() const { return z_.segment<3>(kForce); }
  /// Estimated velocity bias of the odometry [m/s], world frame (zero when not estimated or
  /// before the first message): the controllers' velocity is the odometry's minus this.
  Vec3 velocity_bias_mps() const { return z_.segment<3>(kVelocityBias); }
  /// The offset currently subtracted (fixed offset plus calibration, once finished) [N].
  Vec3 force_offset_n() const { return offset_n_; }
  bool calibrating() const { return calibrating_; }
  const State& state() const { return z_; }
  const Covariance& covariance() const { return p_; }
  double time_s() const { return time_s_; }
  /// Number of covariance repairs so far.
  int repairs() const { return repairs_; }
  /// Number of messages rejected by the outlier gate so far.
  int outliers_rejected() const { return outliers_rejected_; }

  // The filter's model, exposed so tests can check that the covariance propagation matches the
  // mean propagation (a defect of the paper's public release).
  /// Mean prediction over dt with the held command (RK4 substeps of at most 10 ms).
  State predict_mean(const State& z, double dt) const noexcept;
  /// Transition Jacobian d predict_mean / dz of the same prediction.
  Covariance transition_jacobian(const State& z, double dt) const noexcept;

  /// Overwrites the state and covariance (tests; e.g. to inject a broken covariance).
  void set_state(const State& z, const Covariance& p, double time_s) noexcept;

 private:
  using Dynamics = AttitudeLoopDynamics;
  State derivative(const State& z, Eigen::Matrix<double, kStateSize, kStateSize>* jac) const;
  void initialise_from(const Measurement& m, double time_s, bool keep_force) noexcept;
  bool repair_covariance() noexcept;
  void set_prior_covariance() noexcept;

  VehicleParams vehicle_;
  DisturbanceObserverSettings settings_;
  Dynamics dynamics_;
  Dynamics::Input input_ = Dynamics::Input::Zero();
  State z_ = State::Zero();
  Covariance p_ = Covariance::Identity();
  Eigen::Matrix<double, kMeasurementSize, kMeasurementSize> r_;
  Eigen::Matrix<double, kStateSize, 1> q_diag_;  // continuous process-noise intensities
  MeasurementJacobian h_;                        // H = [I 0 0] (+ I on b_v's velocity rows)
  Vec3 offset_n_ = Vec3::Zero();
  Vec3 calibration_sum_n_ = Vec3::Zero();
  int calibration_samples_ = 0;
  double calibration_start_s_ = 0.0;
  bool calibrating_ = false;
  bool initialised_ = false;
  double time_s_ = 0.0;
  int repairs_ = 0;
  int outliers_rejected_ = 0;
  int consecutive_outliers_ = 0;
  int updates_since_init_ = 0;
};

/// Optional integral action on the position error, as practitioners add to remove a residual
/// offset: an extra force m k_i int (p - p_ref) dt added to the F_ext the controllers get, which
/// integrates only inside a ball around the reference and is clamped (anti-windup).
struct IntegralActionSettings {
  bool enabled = false;
  double gain_per_s2 = 0.5;    ///< k_i [1/s^2]: force per (kg m s) of integrated error
  double ball_radius_m = 0.5;  ///< integrate only while |p - p_ref| < radius [m]
  double limit_n = 5.0;        ///< clamp of each component of the integral force [N]

  void validate(const std::string& where = "observer.integral") const;
};

class PositionIntegralAction {
 public:
  PositionIntegralAction(double mass_kg, const IntegralActionSettings& settings);
  /// Integrates the error over dt (if enabled, inside the ball) and returns the force [N].
  Vec3 update(const Vec3& position_error_m, double dt_s) noexcept;
  Vec3 force_n() const { return force_n_; }
  void reset() noexcept { force_n_.setZero(); }

 private:
  double mass_kg_;
  IntegralActionSettings settings_;
  Vec3 force_n_ = Vec3::Zero();
};

}  // namespace mavmpc
