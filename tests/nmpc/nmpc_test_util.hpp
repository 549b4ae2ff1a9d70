#pragma once
// Shared helpers of the NMPC tests: the NEO vehicle, states from model vectors, random problems.

#include <random>

#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/core/types.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {
namespace nmpc_test {

inline VehicleParams test_vehicle() { return neo_hexacopter(); }

/// VehicleState from the NMPC state vector (p, v, phi, theta, psi).
inline VehicleState state_from_model(const NonlinearMpc::State& x, double t) {
  VehicleState s;
  s.time_s = t;
  s.position_m = x.segment<3>(0);
  s.velocity_mps = x.segment<3>(3);
  EulerAngles e;
  e.roll_rad = x(6);
  e.pitch_rad = x(7);
  e.yaw_rad = x(8);
  s.attitude = quaternion_from_euler(e);
  return s;
}

/// A random but flyable problem: reference at constant acceleration with a turning yaw, a random
/// initial state off the reference, a random F_ext.
struct RandomProblem {
  ReferenceHorizon reference;
  NonlinearMpc::State x0;
  Vec3 force_n = Vec3::Zero();
};

inline RandomProblem random_problem(std::mt19937& rng, int n, double dt, double spread) {
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  RandomProblem p;
  p.reference = ReferenceHorizon(n, dt);
  const Vec3 p0(spread * ud(rng), spread * ud(rng), spread * ud(rng));
  const Vec3 vel(ud(rng), ud(rng), 0.5 * ud(rng));
  // Within the vehicle's authority: the NEO's thrust margin above hover is only ~2 m/s^2.
  const Vec3 acc(2.0 * ud(rng), 2.0 * ud(rng), 0.5 * ud(rng));
  const double yaw0 = 3.0 * ud(rng);
  const double yaw_rate = 0.3 * ud(rng);
  for (int k = 0; k <= n; ++k) {
    auto& pt = p.reference.points[static_cast<std::size_t>(k)];
    pt.time_s = k * dt;
    const double t = k * dt;
    pt.position_m = p0 + vel * t + 0.5 * acc * t * t;  // a consistent reference
    pt.velocity_mps = vel + acc * t;
    pt.acceleration_mps2 = acc;
    pt.yaw_rad = wrap_angle(yaw0 + yaw_rate * k * dt);
    pt.yaw_rate_radps = yaw_rate;
  }
  p.x0 << 2 * ud(rng), 2 * ud(rng), 2 * ud(rng), 2 * ud(rng), 2 * ud(rng), ud(rng), 0.3 * ud(rng),
      0.3 * ud(rng), 3.0 * ud(rng);
  p.force_n = Vec3(4.0 * ud(rng), 4.0 * ud(rng), 2.0 * ud(rng));
  return p;
}

/// random_problem with the initial position and velocity moved to within `scale` times the
/// random offsets (up to 2 m, 2 m/s) of the reference's start.
inline RandomProblem near_problem(std::mt19937& rng, int n, double dt, double spread,
                                  double scale) {
  RandomProblem p = random_problem(rng, n, dt, spread);
  const NonlinearMpc::State x = p.x0;
  p.x0.head<3>() = p.reference.points[0].position_m + scale * x.head<3>();
  p.x0.segment<3>(3) = p.reference.points[0].velocity_mps + scale * x.segment<3>(3);
  return p;
}

/// A horizon standing still at p with the given yaw.
inline ReferenceHorizon hover_reference(int n, double dt, const Vec3& p, double yaw = 0.0) {
  ReferenceHorizon r(n, dt);
  for (int k = 0; k <= n; ++k) {
    auto& pt = r.points[static_cast<std::size_t>(k)];
    pt.time_s = k * dt;
    pt.position_m = p;
    pt.yaw_rad = yaw;
  }
  return r;
}

}  // namespace nmpc_test
}  // namespace mavmpc
