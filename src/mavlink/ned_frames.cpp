#include "mavmpc/mavlink/ned_frames.hpp"

namespace mavmpc::mavlink {
namespace {

// T_world: ENU -> NED (swap x and y, negate z); T_body: FLU -> FRD (negate y and z). Both are
// symmetric and their own inverse.
Mat3 world_swap() {
  Mat3 t;
  t << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return t;
}
Mat3 body_flip() { return Vec3(1, -1, -1).asDiagonal(); }

}  // namespace

Vec3 ned_from_enu(const Vec3& enu) { return Vec3(enu.y(), enu.x(), -enu.z()); }
Vec3 enu_from_ned(const Vec3& ned) { return Vec3(ned.y(), ned.x(), -ned.z()); }
Vec3 frd_from_flu(const Vec3& flu) { return Vec3(flu.x(), -flu.y(), -flu.z()); }
Vec3 flu_from_frd(const Vec3& frd) { return Vec3(frd.x(), -frd.y(), -frd.z()); }

Quat ned_frd_from_enu_flu(const Quat& q_enu_flu) {
  const Mat3 r = world_swap() * q_enu_flu.toRotationMatrix() * body_flip();
  return Quat(r).normalized();
}

Quat enu_flu_from_ned_frd(const Quat& q_ned_frd) {
  const Mat3 r = world_swap() * q_ned_frd.toRotationMatrix() * body_flip();
  return Quat(r).normalized();
}

double ned_yaw_from_enu(double yaw_enu_rad) { return wrap_angle(kPi / 2 - yaw_enu_rad); }
double enu_yaw_from_ned(double yaw_ned_rad) { return wrap_angle(kPi / 2 - yaw_ned_rad); }

}  // namespace mavmpc::mavlink
