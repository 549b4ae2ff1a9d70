#include "mavmpc/core/types.hpp"

#include <algorithm>
#include <cmath>

namespace mavmpc {

Quat quaternion_from_euler(const EulerAngles& e) {
  const Quat q = Eigen::AngleAxisd(e.yaw_rad, Vec3::UnitZ()) *
                 Eigen::AngleAxisd(e.pitch_rad, Vec3::UnitY()) *
                 Eigen::AngleAxisd(e.roll_rad, Vec3::UnitX());
  return q.normalized();
}

EulerAngles euler_from_quaternion(const Quat& q) {
  const Mat3 r = q.normalized().toRotationMatrix();
  EulerAngles e;
  // R = Rz Ry Rx: r20 = -sin(pitch), r21 = cos(pitch) sin(roll), r22 = cos(pitch) cos(roll).
  e.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  e.roll_rad = std::atan2(r(2, 1), r(2, 2));
  e.yaw_rad = std::atan2(r(1, 0), r(0, 0));
  return e;
}

double wrap_angle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

bool is_finite(const VehicleState& s) {
  return std::isfinite(s.time_s) && s.position_m.allFinite() && s.velocity_mps.allFinite() &&
         s.attitude.coeffs().allFinite() && s.body_rate_radps.allFinite() &&
         std::abs(s.attitude.norm() - 1.0) < 1e-6;
}

double tilt_rad(const VehicleState& s) {
  return std::acos(std::clamp((s.attitude * Vec3::UnitZ()).z(), -1.0, 1.0));
}

bool is_finite(const AttitudeCommand& c) {
  return std::isfinite(c.roll_rad) && std::isfinite(c.pitch_rad) &&
         std::isfinite(c.yaw_rate_radps) && std::isfinite(c.thrust_n);
}

}  // namespace mavmpc
