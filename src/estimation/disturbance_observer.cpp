#include "mavmpc/estimation/disturbance_observer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

constexpr double kMaxSubstepS = 0.01;

// The RK4 substeps over dt, at most kMaxSubstepS each: predict_mean and transition_jacobian
// take the same ones, so the covariance model is the derivative of the mean model.
struct Substeps {
  int n;
  double h;
};
Substeps substeps(double dt) noexcept {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / kMaxSubstepS - 1e-9)));
  return {n, dt / n};
}

// The outlier gate is armed only after this many updates since (re)initialisation: until then
// the covariance does not describe the filter's real uncertainty, and a filter restarted from a
// bad message must be able to leave it.
constexpr int kGateWarmupUpdates = 5;

}  // namespace

const char* to_string(ObserverStatus s) { return enum_name(kObserverStatusNames, s); }

void DisturbanceObserverSettings::validate(const std::string& where) const {
  validate_fields(*this, fields(), where);
}

void IntegralActionSettings::validate(const std::string& where) const {
  validate_fields(*this, fields(), where);
}

DisturbanceObserver::DisturbanceObserver(const VehicleParams& vehicle,
                                         const DisturbanceObserverSettings& settings)
    : vehicle_(vehicle), settings_(settings), dynamics_(vehicle) {
  vehicle_.validate();
  settings_.validate();
  r_.setZero();
  r_.diagonal().segment<3>(0).setConstant(settings_.position_noise_m * settings_.position_noise_m);
  r_.diagonal().segment<3>(3).setConstant(settings_.velocity_noise_mps *
                                          settings_.velocity_noise_mps);
  r_.diagonal().segment<3>(6).setConstant(settings_.attitude_noise_rad *
                                          settings_.attitude_noise_rad);
  q_diag_.segment<3>(0).setConstant(std::pow(settings_.position_process_noise, 2));
  q_diag_.segment<3>(3).setConstant(std::pow(settings_.velocity_process_noise, 2));
  q_diag_.segment<3>(6).setConstant(std::pow(settings_.attitude_process_noise, 2));
  q_diag_.segment<3>(kForce).setConstant(std::pow(settings_.force_random_walk_n, 2));
  // Without the bias estimate b_v has no process noise and no place in H: it stays at zero with
  // zero cross-covariance, so the other states see exactly the 12-state filter.
  const bool bias = settings_.estimate_velocity_bias;
  q_diag_.segment<3>(kVelocityBias)
      .setConstant(bias ? std::pow(settings_.velocity_bias_random_walk_mps, 2) : 0.0);
  h_.setZero();
  h_.leftCols<kMeasurementSize>().setIdentity();
  if (bias) h_.block<3, 3>(Dynamics::kVelocity, kVelocityBias).setIdentity();
  input_(Dynamics::kThrust) = kGravity;
  reset();
}

void DisturbanceObserver::reset() noexcept {
  initialised_ = false;
  z_.setZero();
  p_.setIdentity();
  offset_n_ = settings_.force_offset_n;
  calibration_sum_n_.setZero();
  calibration_samples_ = 0;
  calibrating_ = false;
  repairs_ = 0;
  outliers_rejected_ = 0;
  consecutive_outliers_ = 0;
}

void DisturbanceObserver::set_command(const AttitudeCommand& command) noexcept {
  if (!is_finite(command)) return;  // keep the last valid command
  input_(Dynamics::kRollCommand) = command.roll_rad;
  input_(Dynamics::kPitchCommand) = command.pitch_rad;
  input_(Dynamics::kThrust) = command.thrust_n / vehicle_.mass_kg;  // mass-normalised
  dynamics_.set_yaw_rate(command.yaw_rate_radps);
}

DisturbanceObserver::State DisturbanceObserver::derivative(
    const State& z, Eigen::Matrix<double, kStateSize, kStateSize>* jac) const {
  // The force enters eq. (3b) as F_ext / m; it is a random walk (zero drift).
  Dynamics d = dynamics_;
  d.set_external_acceleration(z.segment<3>(kForce) / vehicle_.mass_kg);
  const Dynamics::State x = z.head<Dynamics::kStateSize>();
  State dz = State::Zero();
  if (jac != nullptr) {
    Dynamics::StateJacobian a;
    dz.head<Dynamics::kStateSize>() = d.derivative(x, input_, &a, nullptr);
    jac->setZero();
    jac->topLeftCorner<Dynamics::kStateSize, Dynamics::kStateSize>() = a;
    jac->block<3, 3>(Dynamics::kVelocity, kForce) = Mat3::Identity() / vehicle_.mass_kg;
  } else {
    dz.head<Dynamics::kStateSize>() = d.derivative(x, input_);
  }
  return dz;
}

DisturbanceObserver::State DisturbanceObserver::predict_mean(const State& z0,
                                                             double dt) const noexcept {
  const auto [n, h] = substeps(dt);
  State z = z0;
  for (int i = 0; i < n; ++i) {
    const State k1 = derivative(z, nullptr);
    const State k2 = derivative(z + 0.5 * h * k1, nullptr);
    const State k3 = derivative(z + 0.5 * h * k2, nullptr);
    const State k4 = derivative(z + h * k3, nullptr);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return z;
}

DisturbanceObserver::Covariance DisturbanceObserver::transition_jacobian(const State& z0,
                                                                         double dt) const noexcept {
  // The RK4 map's Jacobian, propagated through the same stages as predict_mean: the covariance
  // model is the derivative of the mean model (same drag, same everything), by construction.
  const auto [n, h] = substeps(dt);
  State z = z0;
  Covariance phi = Covariance::Identity();
  Covariance j1, j2, j3, j4;
  for (int i = 0; i < n; ++i) {
    const State k1 = derivative(z, &j1);
    const State z2 = z + 0.5 * h * k1;
    const State k2 = derivative(z2, &j2);
    const State z3 = z + 0.5 * h * k2;
    const State k3 = derivative(z3, &j3);
    const State z4 = z + h * k3;
    const State k4 = derivative(z4, &j4);
    const Covariance d1 = j1;
    const Covariance d2 = j2 * (Covariance::Identity() + 0.5 * h * d1);
    const Covariance d3 = j3 * (Covariance::Identity() + 0.5 * h * d2);
    const Covariance d4 = j4 * (Covariance::Identity() + h * d3);
    const Covariance step = Covariance::Identity() + h / 6.0 * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
    phi = step * phi;
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return phi;
}

void DisturbanceObserver::set_prior_covariance() noexcept {
  p_.setZero();
  p_.topLeftCorner<kMeasurementSize, kMeasurementSize>() = r_;
  p_.block<3, 3>(kForce, kForce) =
      Mat3::Identity() * settings_.initial_force_std_n * settings_.initial_force_std_n;
  p_.block<3, 3>(kVelocityBias, kVelocityBias) = Mat3::Identity() *
                                                 settings_.initial_velocity_bias_std_mps *
                                                 settings_.initial_velocity_bias_std_mps;
}

void DisturbanceObserver::initialise_from(const Measurement& m, double time_s,
                                          bool keep_force) noexcept {
  // A restart keeps the disturbances (force and velocity bias) and their covariance: a gap or a
  // jump in the data says nothing about them.
  const Vec3 force = keep_force ? Vec3(z_.segment<3>(kForce)) : Vec3::Zero();
  const Vec3 bias = keep_force ? Vec3(z_.segment<3>(kVelocityBias)) : Vec3::Zero();
  const Covariance p_old = p_;
  z_.head<kMeasurementSize>() = m;
  z_.segment<3>(Dynamics::kVelocity) -= bias;
  z_.segment<3>(kForce) = force;
  z_.segment<3>(kVelocityBias) = bias;
  set_prior_covariance();
  if (keep_force) {
    p_.block<3, 3>(kForce, kForce) = p_old.block<3, 3>(kForce, kForce);
    p_.block<3, 3>(kVelocityBias, kVelocityBias) = p_old.block<3, 3>(kVelocityBias, kVelocityBias);
  }
  time_s_ = time_s;
  initialised_ = true;
  updates_since_init_ = 0;
}

bool DisturbanceObserver::repair_covariance() noexcept {
  // Symmetrise, then make positive definite by lifting the eigenvalues to a floor.
  const double asym = (p_ - p_.transpose()).cwiseAbs().maxCoeff();
  p_ = 0.5 * (p_ + p_.transpose());
  Eigen::LLT<Covariance> llt(p_);
  const bool finite = p_.allFinite();
  if (finite && llt.info() == Eigen::Success && asym <= 1e-9 * (1.0 + p_.cwiseAbs().maxCoeff())) {
    return false;
  }
  if (!finite) {
    set_prior_covariance();
    return true;
  }
  Eigen::SelfAdjointEigenSolver<Covariance> eig(p_);
  Eigen::Matrix<double, kStateSize, 1> lambda = eig.eigenvalues();
  const double floor = 1e-12;
  lambda = lambda.cwiseMax(floor);
  p_ = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  return true;
}

ObserverStatus DisturbanceObserver::update(const VehicleState& odometry) noexcept {
  if (!odometry.position_m.allFinite() || !odometry.velocity_mps.allFinite() ||
      !odometry.attitude.coeffs().allFinite() || !std::isfinite(odometry.time_s) ||
      odometry.attitude.norm() < 0.5) {
    return ObserverStatus::kRejectedNonFinite;
  }
  const EulerAngles e = euler_from_quaternion(odometry.attitude);
  Measurement m;
  m << odometry.position_m, odometry.velocity_mps, e.roll_rad, e.pitch_rad, e.yaw_rad;

  if (!initialised_) {
    initialise_from(m, odometry.time_s, false);
    if (settings_.calibration_duration_s > 0.0) {
      calibrating_ = true;
      calibration_start_s_ = odometry.time_s;
    }
    return ObserverStatus::kInitialised;
  }
  const double dt = odometry.time_s - time_s_;
  if (!(dt > 0.0)) return ObserverStatus::kRejectedOutOfOrder;
  if (dt > settings_.max_gap_s) {
    initialise_from(m, odometry.time_s, true);
    return ObserverStatus::kRestartedAfterGap;
  }

  // Predict with the command actually sent over the interval; Q scales with dt.
  const Covariance phi = transition_jacobian(z_, dt);
  State z_pred = predict_mean(z_, dt);
  Covariance p_pred = phi * p_ * phi.transpose();
  p_pred.diagonal() += q_diag_ * dt;

  // Update. The innovation uses the PREDICTED state (one of the release's defects used the old
  // one); the yaw innovation is wrapped. h(z) = H z is linear.
  Measurement innovation = m - h_ * z_pred;
  innovation(Dynamics::kYaw) = wrap_angle(innovation(Dynamics::kYaw));
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> p_hz = p_pred * h_.transpose();
  Eigen::Matrix<double, kMeasurementSize, kMeasurementSize> s = h_ * p_hz + r_;
  const Eigen::LLT<Eigen::Matrix<double, kMeasurementSize, kMeasurementSize>> llt(s);
  if (llt.info() != Eigen::Success) return ObserverStatus::kRejectedNonFinite;

  // Innovation gate on the position (a spike from a motion-capture mix-up, a multipath jump):
  // an outlier leaves the filter untouched, unless too many arrive in a row (then the filter,
  // not the data, is wrong and restarts from the data).
  if (settings_.outlier_gate_sigma > 0.0 && updates_since_init_ >= kGateWarmupUpdates) {
    const Eigen::LLT<Mat3> llt_p(s.topLeftCorner<3, 3>());
    const Vec3 nu = innovation.head<3>();
    const double d2 = nu.dot(llt_p.solve(nu));
    const double gate = settings_.outlier_gate_sigma;
    if (llt_p.info() == Eigen::Success && d2 > gate * gate) {
      if (++consecutive_outliers_ <= settings_.outlier_max_consecutive) {
        ++outliers_rejected_;
        return ObserverStatus::kRejectedOutlier;
      }
      consecutive_outliers_ = 0;
      initialise_from(m, odometry.time_s, true);
      return ObserverStatus::kRestartedAfterGap;
    }
  }
  consecutive_outliers_ = 0;
  const Eigen::Matrix<double, kStateSize, kMeasurementSize> k =
      llt.solve(p_hz.transpose()).transpose();
  z_pred += k * innovation;
  z_pred(Dynamics::kYaw) = wrap_angle(z_pred(Dynamics::kYaw));
  // Joseph form keeps P symmetric positive semi-definite in floating point.
  const Covariance ikh = Covariance::Identity() - k * h_;
  p_ = ikh * p_pred * ikh.transpose() + k * r_ * k.transpose();
  ++updates_since_init_;
  z_ = z_pred;
  z_.segment<3>(kForce) = z_.segment<3>(kForce)
                              .cwiseMax(-settings_.max_force_n * 2.0)
                              .cwiseMin(settings_.max_force_n * 2.0);
  z_.segment<3>(kVelocityBias) = z_.segment<3>(kVelocityBias)
                                     .cwiseMax(-settings_.max_velocity_bias_mps)
                                     .cwiseMin(settings_.max_velocity_bias_mps);
  time_s_ = odometry.time_s;

  if (calibrating_) {
    calibration_sum_n_ += raw_force_n();
    ++calibration_samples_;
    if (odometry.time_s - calibration_start_s_ >= settings_.calibration_duration_s) {
      offset_n_ = settings_.force_offset_n + calibration_sum_n_ / calibration_samples_;
      calibrating_ = false;
    }
  }
  if (repair_covariance()) {
    ++repairs_;
    return ObserverStatus::kCovarianceRepaired;
  }
  return ObserverStatus::kOk;
}

Vec3 DisturbanceObserver::external_force_n() const {
  if (!initialised_ || calibrating_) return Vec3::Zero();
  const Vec3 f = raw_force_n() - offset_n_;
  return f.cwiseMax(-settings_.max_force_n).cwiseMin(settings_.max_force_n);
}

void DisturbanceObserver::set_state(const State& z, const Covariance& p, double time_s) noexcept {
  z_ = z;
  p_ = p;
  time_s_ = time_s;
  initialised_ = true;
}

PositionIntegralAction::PositionIntegralAction(double mass_kg,
                                               const IntegralActionSettings& settings)
    : mass_kg_(mass_kg), settings_(settings) {
  require_in_range("observer.integral", "mass_kg", mass_kg, Range::positive());
  settings_.validate();
}

Vec3 PositionIntegralAction::update(const Vec3& position_error_m, double dt_s) noexcept {
  if (!settings_.enabled || !position_error_m.allFinite() || !(dt_s > 0.0) ||
      position_error_m.norm() >= settings_.ball_radius_m) {
    return force_n_;
  }
  force_n_ += mass_kg_ * settings_.gain_per_s2 * position_error_m * std::min(dt_s, 0.1);
  force_n_ = force_n_.cwiseMax(-settings_.limit_n).cwiseMin(settings_.limit_n);
  return force_n_;
}

}  // namespace mavmpc
