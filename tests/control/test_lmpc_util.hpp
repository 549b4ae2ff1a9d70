#pragma once
// Helpers shared by the linear-MPC tests: references, inputs and the heading-free conversions.

#include <cmath>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/model/command_limits.hpp"

namespace mavmpc::lmpc_test {

inline ReferenceHorizon constant_reference(int steps, double dt, const Vec3& p, double yaw = 0.0) {
  ReferenceHorizon r(steps, dt);
  for (int k = 0; k <= steps; ++k) {
    auto& pt = r.points[static_cast<std::size_t>(k)];
    pt.time_s = k * dt;
    pt.position_m = p;
    pt.yaw_rad = yaw;
  }
  return r;
}

/// Vehicle state whose heading-free state is x (eq. 6 applied at the given yaw).
inline VehicleState state_from_hover(const HoverStateVector& x, double yaw, double t) {
  VehicleState s;
  s.time_s = t;
  s.position_m = x.segment<3>(0);
  s.velocity_mps = x.segment<3>(3);
  const double c = std::cos(yaw), si = std::sin(yaw);
  EulerAngles e;
  e.roll_rad = c * x(6) + si * x(7);
  e.pitch_rad = -si * x(6) + c * x(7);
  e.yaw_rad = yaw;
  s.attitude = quaternion_from_euler(e);
  return s;
}

/// The paper's NEO hexacopter (Table 2).
inline VehicleParams test_vehicle() { return neo_hexacopter(); }

}  // namespace mavmpc::lmpc_test
