#include "mavmpc/model/allocation.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <string>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

Allocation::Allocation(const VehicleParams& vehicle) {
  const int n = static_cast<int>(vehicle.rotors.size());
  if (n < 4 || n > kMaxRotors) {
    throw ConfigError("allocation: vehicle '" + vehicle.name + "' has " + std::to_string(n) +
                      " rotors: must be in [4, " + std::to_string(kMaxRotors) + "]");
  }
  const double kn = vehicle.thrust_constant;
  matrix_.resize(4, n);
  for (int i = 0; i < n; ++i) {
    const RotorSpec& r = vehicle.rotors[static_cast<std::size_t>(i)];
    const Vec3 torque = r.position_m.cross(Vec3(0.0, 0.0, kn));  // r_i x F_i per unit n_i^2
    matrix_(0, i) = kn;                                          // eq. (2a)
    matrix_(1, i) = torque.x();
    matrix_(2, i) = torque.y();
    matrix_(3, i) = torque.z() + r.yaw_moment_sign * vehicle.moment_constant_m * kn;  // eq. (2b)
  }
  // Full row rank check relative to the largest singular value.
  const Eigen::MatrixXd dense = matrix_;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(dense);
  const Eigen::VectorXd& sv = svd.singularValues();
  if (!(sv(3) > 1e-9 * sv(0))) {
    throw ConfigError("allocation: rotor geometry of vehicle '" + vehicle.name +
                      "' cannot produce every thrust/torque combination (allocation matrix rank "
                      "< 4; smallest singular value " +
                      format_number(sv(3)) + ")");
  }
  const Eigen::Matrix4d aat = matrix_ * matrix_.transpose();
  inverse_ = matrix_.transpose() * aat.inverse();
}

}  // namespace mavmpc
