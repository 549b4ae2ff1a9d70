// Attitude-loop model of eq. (3a), (3b), (5): values and analytic Jacobians vs finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/model/attitude_loop_model.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {
namespace {

using D = AttitudeLoopDynamics;

D::State sample_state(double scale) {
  D::State x;
  x << 0.3, -1.2, 2.0, 1.5 * scale, -0.7 * scale, 0.4 * scale, 0.25, -0.15, 1.1;
  return x;
}

D make_model() {
  D::Parameters p;
  p.rotor_drag_coefficient = 0.05;
  p.yaw_rate_radps = 0.3;
  p.external_acceleration_mps2 = Vec3(0.2, -0.1, 0.05);
  p.wind_velocity_mps = Vec3(3.0, 1.0, -0.5);
  return D(p);
}

TEST(AttitudeLoopModel, HoverIsAnEquilibrium) {
  const D model(neo_hexacopter());
  D::State x = D::State::Zero();
  D::Input u(0.0, 0.0, kGravity);
  EXPECT_LT(model.derivative(x, u).norm(), 1e-15);
}

TEST(AttitudeLoopModel, MatchesTheEquations) {
  const D model = make_model();
  const D::Parameters& p = model.parameters();
  const D::State x = sample_state(1.0);
  const D::Input u(0.1, -0.2, 11.0);
  const D::State f = model.derivative(x, u);
  const Mat3 r = (Eigen::AngleAxisd(x(D::kYaw), Vec3::UnitZ()) *
                  Eigen::AngleAxisd(x(D::kPitch), Vec3::UnitY()) *
                  Eigen::AngleAxisd(x(D::kRoll), Vec3::UnitX()))
                     .toRotationMatrix();
  EXPECT_LT((D::rotation(x(D::kRoll), x(D::kPitch), x(D::kYaw)) - r).norm(), 1e-15);
  const Vec3 v_rel = x.segment<3>(D::kVelocity) - p.wind_velocity_mps;
  const Mat3 k = Vec3(p.rotor_drag_coefficient, p.rotor_drag_coefficient, 0.0).asDiagonal();
  const Vec3 v_dot = r.col(2) * u(2) - u(2) * r * k * r.transpose() * v_rel +
                     p.external_acceleration_mps2 - Vec3(0, 0, kGravity);
  EXPECT_LT((f.segment<3>(D::kPosition) - x.segment<3>(D::kVelocity)).norm(), 1e-15);
  EXPECT_LT((f.segment<3>(D::kVelocity) - v_dot).norm(), 1e-12);
  EXPECT_NEAR(f(D::kRoll), (p.roll_gain * u(0) - x(D::kRoll)) / p.roll_time_constant_s, 1e-14);
  EXPECT_NEAR(f(D::kPitch), (p.pitch_gain * u(1) - x(D::kPitch)) / p.pitch_time_constant_s, 1e-14);
  EXPECT_DOUBLE_EQ(f(D::kYaw), 0.3);
  // Drag opposes the air-relative motion in the rotor plane.
  D::Parameters calm = p;
  calm.rotor_drag_coefficient = 0.0;
  const D::State f0 = D(calm).derivative(x, u);
  const Vec3 drag = f.segment<3>(D::kVelocity) - f0.segment<3>(D::kVelocity);
  EXPECT_LT(drag.dot(v_rel), 0.0);
}

TEST(AttitudeLoopModel, JacobiansMatchCentralDifferences) {
  const D model = make_model();
  for (double scale : {0.0, 1.0, 5.0}) {
    const D::State x = sample_state(scale);
    const D::Input u(0.2, -0.1, 9.0 + scale);
    D::StateJacobian a;
    D::InputJacobian b;
    const D::State f = model.derivative(x, u, &a, &b);
    EXPECT_LT((f - model.derivative(x, u)).norm(), 1e-15);
    D::StateJacobian a_fd;
    D::InputJacobian b_fd;
    const double h = 1e-6;
    for (int j = 0; j < D::kStateSize; ++j) {
      D::State xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      a_fd.col(j) = (model.derivative(xp, u) - model.derivative(xm, u)) / (2 * h);
    }
    for (int j = 0; j < D::kInputSize; ++j) {
      D::Input up = u, um = u;
      up(j) += h;
      um(j) -= h;
      b_fd.col(j) = (model.derivative(x, up) - model.derivative(x, um)) / (2 * h);
    }
    EXPECT_LT((a - a_fd).norm(), 1e-6 * std::max(1.0, a.norm())) << "scale " << scale;
    EXPECT_LT((b - b_fd).norm(), 1e-6 * std::max(1.0, b.norm())) << "scale " << scale;
    // The angle columns are not trivially zero (the test exercises dR/dangle).
    EXPECT_GT((a.block<3, 3>(D::kVelocity, D::kRoll).norm()), 1.0);
  }
}

TEST(AttitudeLoopModel, ParametersComeFromTheVehicle) {
  VehicleParams v = neo_hexacopter();
  v.attitude_model.roll_time_constant_s = 0.3;
  v.attitude_model.pitch_gain = 0.8;
  v.rotor_drag_coefficient = 0.07;
  const D model(v);
  EXPECT_DOUBLE_EQ(model.parameters().roll_time_constant_s, 0.3);
  EXPECT_DOUBLE_EQ(model.parameters().pitch_gain, 0.8);
  EXPECT_DOUBLE_EQ(model.parameters().rotor_drag_coefficient, 0.07);
  EXPECT_DOUBLE_EQ(model.parameters().pitch_time_constant_s, 0.1721);
}

}  // namespace
}  // namespace mavmpc
