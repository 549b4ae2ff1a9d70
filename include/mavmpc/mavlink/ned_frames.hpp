#pragma once
/// \file The one place that knows about NED. MAVLink vehicles (PX4, ArduPilot) use a local
/// North-East-Down world frame and a Front-Right-Down body frame; mavmpc uses East-North-Up and
/// Front-Left-Up (docs/design.md). Both changes are fixed axis permutations:
///   world: x_NED = y_ENU, y_NED = x_ENU, z_NED = -z_ENU;
///   body:  x_FRD = x_FLU, y_FRD = -y_FLU, z_FRD = -z_FLU;
/// so R_NED_FRD = T_world R_ENU_FLU T_body with T_world, T_body those permutations, and a yaw
/// (heading from east, counter-clockwise) becomes a heading from north, clockwise:
/// psi_NED = pi/2 - psi_ENU.

#include "mavmpc/core/types.hpp"

namespace mavmpc::mavlink {

/// A world-frame vector (position, velocity, force) between ENU and NED (its own inverse).
Vec3 ned_from_enu(const Vec3& enu);
Vec3 enu_from_ned(const Vec3& ned);
/// A body-frame vector (body rate, body velocity) between FLU and FRD (its own inverse).
Vec3 frd_from_flu(const Vec3& flu);
Vec3 flu_from_frd(const Vec3& frd);
/// Attitude R_IB between R_ENU_FLU and R_NED_FRD.
Quat ned_frd_from_enu_flu(const Quat& q_enu_flu);
Quat enu_flu_from_ned_frd(const Quat& q_ned_frd);
/// Heading between ENU (from east, counter-clockwise) and NED (from north, clockwise),
/// wrapped into (-pi, pi].
double ned_yaw_from_enu(double yaw_enu_rad);
double enu_yaw_from_ned(double yaw_ned_rad);

}  // namespace mavmpc::mavlink
