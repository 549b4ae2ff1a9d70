#pragma once
/// \file Basic types shared by every part of mavmpc.
///
/// Frames: world frame I is ENU-style with z up (gravity is -g e_z, as in the paper); body
/// frame B has x forward, y left, z up. Attitude is the rotation R_IB (body to world). Euler
/// angles are ZYX (yaw psi, then pitch theta, then roll phi). Units are SI throughout.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mavmpc {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// Standard gravity [m/s^2], the g of eq. (3b).
constexpr double kGravity = 9.81;
constexpr double kPi = 3.14159265358979323846;

/// What the outer loop sends to the vehicle's own attitude controller.
struct AttitudeCommand {
  double roll_rad = 0.0;        ///< commanded roll phi_cmd [rad], body frame
  double pitch_rad = 0.0;       ///< commanded pitch theta_cmd [rad], body frame
  double yaw_rate_radps = 0.0;  ///< commanded heading rate psi_dot_cmd [rad/s]
  double thrust_n = 0.0;        ///< commanded collective thrust [N] (not mass-normalised)
};

/// Rigid-body state of the vehicle as the plant knows it, or as odometry reports it.
struct VehicleState {
  double time_s = 0.0;                  ///< time stamp [s]
  Vec3 position_m = Vec3::Zero();       ///< p, world frame [m]
  Vec3 velocity_mps = Vec3::Zero();     ///< v, world frame [m/s]
  Quat attitude = Quat::Identity();     ///< R_IB as a unit quaternion
  Vec3 body_rate_radps = Vec3::Zero();  ///< omega, body frame [rad/s]
};

/// Euler angles (ZYX convention) of a rotation.
struct EulerAngles {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

/// R = Rz(yaw) Ry(pitch) Rx(roll).
Quat quaternion_from_euler(const EulerAngles& e);
/// Inverse of quaternion_from_euler; pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
EulerAngles euler_from_quaternion(const Quat& q);
/// Wraps an angle into (-pi, pi].
double wrap_angle(double angle_rad);
/// Skew-symmetric matrix so that skew(a) b = a x b (the |_ w x _| of eq. 3c).
Mat3 skew(const Vec3& a);

/// True when every coefficient of the state is finite and the quaternion has unit norm.
bool is_finite(const VehicleState& s);
bool is_finite(const AttitudeCommand& c);
/// The tilt: the angle of the body z axis from the world z axis [rad], in [0, pi].
double tilt_rad(const VehicleState& s);

}  // namespace mavmpc
