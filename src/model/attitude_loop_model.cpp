#include "mavmpc/model/attitude_loop_model.hpp"

#include <cmath>

namespace mavmpc {

namespace {

Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}
Mat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

}  // namespace

AttitudeLoopDynamics::AttitudeLoopDynamics(const VehicleParams& vehicle) {
  parameters_.roll_time_constant_s = vehicle.attitude_model.roll_time_constant_s;
  parameters_.pitch_time_constant_s = vehicle.attitude_model.pitch_time_constant_s;
  parameters_.roll_gain = vehicle.attitude_model.roll_gain;
  parameters_.pitch_gain = vehicle.attitude_model.pitch_gain;
  parameters_.rotor_drag_coefficient = vehicle.rotor_drag_coefficient;
}

Mat3 AttitudeLoopDynamics::rotation(double roll_rad, double pitch_rad, double yaw_rad) {
  return rot_z(yaw_rad) * rot_y(pitch_rad) * rot_x(roll_rad);
}

AttitudeLoopDynamics::State AttitudeLoopDynamics::derivative(const State& x, const Input& u) const {
  return derivative(x, u, nullptr, nullptr);
}

AttitudeLoopDynamics::State AttitudeLoopDynamics::derivative(const State& x, const Input& u,
                                                             StateJacobian* dfdx,
                                                             InputJacobian* dfdu) const {
  const Parameters& p = parameters_;
  const double phi = x(kRoll), theta = x(kPitch), psi = x(kYaw);
  const double thrust = u(kThrust);
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Mat3 r;  // R_z(psi) R_y(theta) R_x(phi), written out (this runs 80 times per NMPC tick)
  r << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,  //
      sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,   //
      -st, ct * sf, ct * cf;
  // Rotor drag R K R^T v_rel with K = diag(c, c, 0) (eq. 3b) is c (I - r2 r2^T) v_rel, r2 = R e_z,
  // because the columns of R are orthonormal: only the thrust axis and its derivatives are needed.
  const double c = p.rotor_drag_coefficient;
  const Vec3 v_rel = x.segment<3>(kVelocity) - p.wind_velocity_mps;
  const Vec3 r2 = r.col(2);
  const double r2_v = r2.dot(v_rel);
  const Vec3 e_z = Vec3::UnitZ();
  // Specific force per unit T: R e_z - R K R^T v_rel (eq. 3b).
  const Vec3 per_thrust = r2 - c * (v_rel - r2_v * r2);
  State f;
  f.segment<3>(kPosition) = x.segment<3>(kVelocity);  // eq. (3a)
  f.segment<3>(kVelocity) =
      thrust * per_thrust + p.external_acceleration_mps2 - kGravity * e_z;          // eq. (3b)
  f(kRoll) = (p.roll_gain * u(kRollCommand) - phi) / p.roll_time_constant_s;        // eq. (5a)
  f(kPitch) = (p.pitch_gain * u(kPitchCommand) - theta) / p.pitch_time_constant_s;  // eq. (5b)
  f(kYaw) = p.yaw_rate_radps;                                                       // eq. (5c)

  if (dfdx != nullptr) {
    StateJacobian& a = *dfdx;
    a.setZero();
    a.block<3, 3>(kPosition, kVelocity).setIdentity();
    // d/dv of -T c (I - r2 r2^T) v.
    a.block<3, 3>(kVelocity, kVelocity) = -thrust * c * (Mat3::Identity() - r2 * r2.transpose());
    // d/d(angle) of T (r2 - c (v_rel - (r2 . v_rel) r2)) = T (dr2 + c ((dr2 . v_rel) r2 +
    // (r2 . v_rel) dr2)), with dr2 the thrust axis' derivative for each Euler angle
    // (dR/dphi = R [e_x]x, dR/dtheta = R_z [e_y]x R_y R_x, dR/dpsi = [e_z]x R, third columns).
    const Vec3 dr2[3] = {-r.col(1), Vec3(cp * ct * cf, sp * ct * cf, -st * cf),
                         Vec3(-r(1, 2), r(0, 2), 0.0)};
    const int cols[3] = {kRoll, kPitch, kYaw};
    for (int k = 0; k < 3; ++k) {
      const Vec3 term = dr2[k] + c * (dr2[k].dot(v_rel) * r2 + r2_v * dr2[k]);
      a.block<3, 1>(kVelocity, cols[k]) = thrust * term;
    }
    a(kRoll, kRoll) = -1.0 / p.roll_time_constant_s;
    a(kPitch, kPitch) = -1.0 / p.pitch_time_constant_s;
  }
  if (dfdu != nullptr) {
    InputJacobian& b = *dfdu;
    b.setZero();
    b.block<3, 1>(kVelocity, kThrust) = per_thrust;
    b(kRoll, kRollCommand) = p.roll_gain / p.roll_time_constant_s;
    b(kPitch, kPitchCommand) = p.pitch_gain / p.pitch_time_constant_s;
  }
  return f;
}

}  // namespace mavmpc
