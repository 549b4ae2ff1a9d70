// NonlinearMpc: settings, cost identical to the linear MPC's, RTI convergence to the full SQP
// solution, failure handling, horizon changes and a closed-loop step on the reduced plant.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/command_limits.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "nmpc_test_util.hpp"
#include "support/qp_failure_injection.hpp"

namespace mavmpc {
namespace {

using nmpc_test::hover_reference;
using nmpc_test::random_problem;
using nmpc_test::RandomProblem;
using nmpc_test::state_from_model;
using nmpc_test::test_vehicle;

void expect_in_limits(const ControllerOutput& out, const VehicleParams& v) {
  const auto& c = out.command;
  EXPECT_TRUE(within_limits(c, v.limits))
      << c.roll_rad << " " << c.pitch_rad << " " << c.yaw_rate_radps << " " << c.thrust_n;
}

TEST(NonlinearMpcSettings, DefaultsValidateAndErrorsNameTheField) {
  NonlinearMpcSettings s;
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.horizon_steps, 20);
  EXPECT_DOUBLE_EQ(s.dt_s, 0.1);
  EXPECT_EQ(s.integrator, IntegratorType::kRk4);
  EXPECT_EQ(s.integrator_substeps, 1);
  EXPECT_EQ(s.sqp_iterations, 1);
  s.horizon_steps = 0;
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("horizon_steps"), std::string::npos) << e.what();
  }
  s = NonlinearMpcSettings{};
  s.r_command[2] = 0.0;
  EXPECT_THROW(s.validate(), ConfigError);
  s = NonlinearMpcSettings{};
  s.integrator_substeps = 0;
  EXPECT_THROW(NonlinearMpc(test_vehicle(), s), ConfigError);
  s = NonlinearMpcSettings{};
  s.sqp_iterations = 0;
  EXPECT_THROW(s.validate(), ConfigError);
  s = NonlinearMpcSettings{};
  s.trust_region_angle_rad = 0.0;
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("trust_region_angle_rad"), std::string::npos) << e.what();
  }
}

TEST(NonlinearMpc, WeightsAreTheLinearMpcs) {
  LinearMpcSettings ls;
  ls.q_position = Vec3(11, 12, 13);
  ls.q_velocity = Vec3(4, 5, 6);
  ls.q_attitude = Eigen::Vector2d(7, 8);
  ls.r_command = Vec3(3, 2, 0.5);
  ls.r_delta_command = Vec3(0.1, 0.2, 0.3);
  ls.horizon_steps = 15;
  ls.dt_s = 0.08;
  ls.yaw_gain_per_s = 1.5;
  const NonlinearMpcSettings ns = nonlinear_mpc_settings_from(ls);
  EXPECT_EQ(ns.q_position, ls.q_position);
  EXPECT_EQ(ns.q_velocity, ls.q_velocity);
  EXPECT_EQ(ns.q_attitude, ls.q_attitude);
  EXPECT_EQ(ns.r_command, ls.r_command);
  EXPECT_EQ(ns.r_delta_command, ls.r_delta_command);
  EXPECT_EQ(ns.horizon_steps, ls.horizon_steps);
  EXPECT_EQ(ns.dt_s, ls.dt_s);
  EXPECT_EQ(ns.yaw_gain_per_s, ls.yaw_gain_per_s);
  // Defaults agree too.
  const NonlinearMpcSettings nd = nonlinear_mpc_settings_from(LinearMpcSettings{});
  const NonlinearMpcSettings d;
  EXPECT_EQ(nd.q_position, d.q_position);
  EXPECT_EQ(nd.q_velocity, d.q_velocity);
  EXPECT_EQ(nd.q_attitude, d.q_attitude);
  EXPECT_EQ(nd.r_command, d.r_command);
  EXPECT_EQ(nd.r_delta_command, d.r_delta_command);

  const VehicleParams v = test_vehicle();
  const LinearMpc lmpc(v, ls);
  const NonlinearMpc nmpc(v, ns);
  EXPECT_LT((nmpc.hover_terminal_weight() - lmpc.terminal_weight()).cwiseAbs().maxCoeff(),
            1e-9 * lmpc.terminal_weight().cwiseAbs().maxCoeff());
  EXPECT_LT((nmpc.input_weight() - lmpc.input_weight()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((nmpc.input_rate_weight() - lmpc.input_rate_weight()).cwiseAbs().maxCoeff(), 1e-15);
  // At yaw 0 the body and heading-free angles coincide: Q_k and P are the linear MPC's with a
  // zero row and column for the (unpenalised) yaw.
  for (int k = 1; k < ns.horizon_steps; ++k) {
    const auto& q9 = nmpc.stage_state_weight(k);
    EXPECT_LT((q9.topLeftCorner<8, 8>() - lmpc.state_weight()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(q9.row(8).cwiseAbs().maxCoeff(), 0.0);
  }
  const auto& p9 = nmpc.terminal_weight();
  EXPECT_LT((p9.topLeftCorner<8, 8>() - lmpc.terminal_weight()).cwiseAbs().maxCoeff(),
            1e-9 * lmpc.terminal_weight().cwiseAbs().maxCoeff());
  EXPECT_EQ(p9.col(8).cwiseAbs().maxCoeff(), 0.0);
}

TEST(NonlinearMpc, AttitudeWeightIsRotatedToThePredictedYaw) {
  NonlinearMpcSettings s;
  s.q_attitude = Eigen::Vector2d(5.0, 30.0);  // anisotropic, so the rotation matters
  const VehicleParams v = test_vehicle();
  NonlinearMpc c(v, s);
  const double yaw = 0.9;
  const ReferenceHorizon ref = hover_reference(20, 0.1, Vec3::Zero(), yaw);
  ControllerInput in;
  in.reference = &ref;
  in.state.attitude = quaternion_from_euler({0.0, 0.0, yaw});
  c.update(in);
  // A body-roll error e maps to the heading-free error (cos, sin) e (inverse of eq. 6).
  const auto& q = c.stage_state_weight(5);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  EXPECT_NEAR(q(6, 6), 5.0 * cy * cy + 30.0 * sy * sy, 1e-12);
  EXPECT_NEAR(q(7, 7), 5.0 * sy * sy + 30.0 * cy * cy, 1e-12);
  EXPECT_NEAR(q(6, 7), (30.0 - 5.0) * cy * sy, 1e-12);
}

// The condensed Hessian against an independent dense construction Gamma' Qbar Gamma + Rbar +
// D' Rdelta D from the shooting Jacobians at the prepared iterate (the condensing is recursive).
// The tilt curvature of stages k = 1..N-1 computed independently of the NMPC's
// code: lambda_k+1' d2F/dx_k^2 on the (phi, theta) block, with F's velocity and position rows
// ~ T R e_z (dt, dt^2/2), projected onto the PSD cone. The Hessian of R e_z comes from central
// differences of the rotation, the costates from the dense recursion lambda_N = P e_N,
// lambda_k = Q_k e_k + A_k' lambda_k+1 at the controller's iterate. Entry 0 is unused.
std::vector<Eigen::Matrix2d> tilt_curvatures_by_differences(const NonlinearMpc& c) {
  const int n = c.horizon_steps();
  const double dt = c.horizon_dt_s();
  const auto& xs = c.planned_states();
  const auto& us = c.planned_inputs();
  std::vector<Eigen::Matrix2d> out(static_cast<std::size_t>(n), Eigen::Matrix2d::Zero());
  NonlinearMpc::State lam = c.terminal_weight() * (xs.col(n) - c.state_reference().col(n));
  for (int k = n - 1; k >= 1; --k) {
    const double hstep = 1e-4;
    auto z = [&](double dphi, double dtheta) {
      return Vec3(AttitudeLoopDynamics::rotation(xs(AttitudeLoopDynamics::kRoll, k) + dphi,
                                                 xs(AttitudeLoopDynamics::kPitch, k) + dtheta,
                                                 xs(AttitudeLoopDynamics::kYaw, k)) *
                  Vec3::UnitZ());
    };
    const Vec3 d_ff = (z(hstep, 0) - 2.0 * z(0, 0) + z(-hstep, 0)) / (hstep * hstep);
    const Vec3 d_tt = (z(0, hstep) - 2.0 * z(0, 0) + z(0, -hstep)) / (hstep * hstep);
    const Vec3 d_ft = (z(hstep, hstep) - z(hstep, -hstep) - z(-hstep, hstep) + z(-hstep, -hstep)) /
                      (4.0 * hstep * hstep);
    const Vec3 w = dt * lam.segment<3>(AttitudeLoopDynamics::kVelocity) +
                   0.5 * dt * dt * lam.segment<3>(AttitudeLoopDynamics::kPosition);
    Eigen::Matrix2d curv;
    curv << w.dot(d_ff), w.dot(d_ft), w.dot(d_ft), w.dot(d_tt);
    curv *= us(AttitudeLoopDynamics::kThrust, k);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(curv);
    out[static_cast<std::size_t>(k)] = eig.eigenvectors() *
                                       eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
                                       eig.eigenvectors().transpose();
    NonlinearMpc::State xn;
    NonlinearMpc::StateMatrix a;
    NonlinearMpc::InputMatrix b;
    c.integrator().integrate(c.model(), xs.col(k), us.col(k), &xn, &a, &b);
    lam = c.stage_state_weight(k) * (xs.col(k) - c.state_reference().col(k)) + a.transpose() * lam;
  }
  return out;
}

TEST(NonlinearMpc, CondensedHessianIsTheDenseGaussNewtonHessianWithTheTiltCurvature) {
  NonlinearMpcSettings s;
  s.qp_method = QpMethod::kCondensed;  // (auto is the Riccati path, which never condenses)
  s.horizon_steps = 12;
  s.q_attitude = Eigen::Vector2d(5.0, 30.0);
  s.r_delta_command = Vec3(3.0, 1.0, 0.5);
  const VehicleParams v = test_vehicle();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    NonlinearMpc c(v, s);
    const RandomProblem p = random_problem(rng, s.horizon_steps, s.dt_s, 3.0);
    ControllerInput in;
    in.reference = &p.reference;
    in.state = state_from_model(p.x0, 0.0);
    in.external_force_n = p.force_n;
    c.update(in);  // feedback, then prepare(): h_ belongs to the shifted iterate
    c.update(in);
    const int n = s.horizon_steps, nx = NonlinearMpc::kNx, nu = NonlinearMpc::kNu;
    const auto& xs = c.planned_states();
    const auto& us = c.planned_inputs();
    Eigen::MatrixXd gamma = Eigen::MatrixXd::Zero(nx * n, nu * n);  // row block k-1: dx_k/dU
    Eigen::MatrixXd ak_prev = Eigen::MatrixXd::Zero(nx, nu * n);
    for (int k = 0; k < n; ++k) {
      NonlinearMpc::State xn;
      NonlinearMpc::StateMatrix a;
      NonlinearMpc::InputMatrix b;
      ASSERT_TRUE(c.integrator().integrate(c.model(), xs.col(k), us.col(k), &xn, &a, &b));
      Eigen::MatrixXd row = a * ak_prev;
      row.block(0, nu * k, nx, nu) += b;
      gamma.block(nx * k, 0, nx, nu * n) = row;
      ak_prev = row;
    }
    Eigen::MatrixXd qbar = Eigen::MatrixXd::Zero(nx * n, nx * n);
    for (int k = 1; k < n; ++k)
      qbar.block(nx * (k - 1), nx * (k - 1), nx, nx) = c.stage_state_weight(k);
    qbar.block(nx * (n - 1), nx * (n - 1), nx, nx) = c.terminal_weight();
    Eigen::MatrixXd d = Eigen::MatrixXd::Identity(nu * n, nu * n);  // u_k - u_k-1 (u_-1 fixed)
    for (int k = 1; k < n; ++k)
      d.block(nu * k, nu * (k - 1), nu, nu) = -Eigen::Matrix3d::Identity();
    Eigen::MatrixXd rbar = Eigen::MatrixXd::Zero(nu * n, nu * n);
    Eigen::MatrixXd rdbar = Eigen::MatrixXd::Zero(nu * n, nu * n);
    for (int k = 0; k < n; ++k) {
      rbar.block(nu * k, nu * k, nu, nu) = c.input_weight();
      rdbar.block(nu * k, nu * k, nu, nu) = c.input_rate_weight();
    }
    // Plus the tilt curvature on each stage's (phi, theta) block.
    const std::vector<Eigen::Matrix2d> curv = tilt_curvatures_by_differences(c);
    for (int k = 1; k < n; ++k) {
      qbar.block<2, 2>(nx * (k - 1) + AttitudeLoopDynamics::kRoll,
                       nx * (k - 1) + AttitudeLoopDynamics::kRoll) += curv[k];
    }
    const Eigen::MatrixXd h_ref =
        gamma.transpose() * qbar * gamma + rbar + d.transpose() * rdbar * d;
    const double scale = h_ref.cwiseAbs().maxCoeff();
    // 1e-8: the central differences of the rotation carry ~1e-8 of rounding (a wrong sign or a
    // missing term of the curvature is ~1e-3 of the scale).
    EXPECT_LT((c.condensed_hessian() - h_ref).cwiseAbs().maxCoeff(), 1e-8 * scale)
        << "trial " << trial;
  }
}

// The Riccati path carries the same term inside its stage structure: its state Hessian block of
// stage k is Q_k plus the tilt curvature (the gradient keeps Q_k alone). Both paths then solve
// the same QP (QpPaths.NonlinearMpcRtiPathsAgree checks the iterates tick by tick).
TEST(NonlinearMpc, RiccatiStateHessianIsTheWeightPlusTheTiltCurvature) {
  NonlinearMpcSettings s;
  s.horizon_steps = 12;
  s.q_attitude = Eigen::Vector2d(5.0, 30.0);
  s.qp_method = QpMethod::kRiccati;
  const VehicleParams v = test_vehicle();
  std::mt19937 rng(7);
  int curved = 0;
  for (int trial = 0; trial < 3; ++trial) {
    if (trial == 2) s.r_delta_command = Vec3(3.0, 1.0, 0.5);  // the augmented recursion
    NonlinearMpc c(v, s);
    ASSERT_EQ(c.qp_method(), QpMethod::kRiccati);
    const RandomProblem p = random_problem(rng, s.horizon_steps, s.dt_s, 3.0);
    ControllerInput in;
    in.reference = &p.reference;
    in.state = state_from_model(p.x0, 0.0);
    in.external_force_n = p.force_n;
    c.update(in);  // feedback, then prepare(): the blocks belong to the shifted iterate
    c.update(in);
    const int n = s.horizon_steps;
    const std::vector<Eigen::Matrix2d> curv = tilt_curvatures_by_differences(c);
    for (int k = 1; k < n; ++k) {
      NonlinearMpc::StateMatrix expected = c.stage_state_weight(k);
      expected.block<2, 2>(AttitudeLoopDynamics::kRoll, AttitudeLoopDynamics::kRoll) +=
          curv[static_cast<std::size_t>(k)];
      const double scale = expected.cwiseAbs().maxCoeff();
      // 1e-7: the second differences of the rotation carry ~3e-8 of rounding relative to the
      // curvature, which is as large as Q_k here (a wrong sign or a missing term is O(1)).
      EXPECT_LT((c.riccati_state_hessian(k) - expected).cwiseAbs().maxCoeff(), 1e-7 * scale)
          << "trial " << trial << " stage " << k;
      if (curv[static_cast<std::size_t>(k)].norm() > 1e-3 * scale) ++curved;
    }
    EXPECT_EQ(c.riccati_state_hessian(n), c.terminal_weight()) << "trial " << trial;
  }
  EXPECT_GE(curved, 3);  // the term is exercised, not zero everywhere
}

TEST(NonlinearMpc, HoversAtTheReferenceWithTheHoverCommand) {
  const VehicleParams v = test_vehicle();
  NonlinearMpc c(v, NonlinearMpcSettings{});
  const Vec3 p(1.0, -2.0, 3.0);
  const ReferenceHorizon ref = hover_reference(20, 0.1, p);
  ControllerInput in;
  in.reference = &ref;
  in.state.position_m = p;
  for (int i = 0; i < 5; ++i) {
    in.state.time_s = 0.01 * i;
    const ControllerOutput out = c.update(in);
    EXPECT_EQ(out.status, ControllerStatus::kOk);
    EXPECT_NEAR(out.command.roll_rad, 0.0, 1e-9);
    EXPECT_NEAR(out.command.pitch_rad, 0.0, 1e-9);
    EXPECT_NEAR(out.command.thrust_n, v.mass_kg * kGravity, 1e-7);
    EXPECT_NEAR(out.command.yaw_rate_radps, 0.0, 1e-12);
    EXPECT_FALSE(out.saturated);
  }
}

TEST(NonlinearMpc, ReferenceFeedForwardIsAnEquilibriumOfTheModel) {
  // With drag, a tilted reference, a velocity and F_ext, (x_ref, u_ref) must make v_dot equal
  // the reference acceleration and the attitude rates vanish.
  const VehicleParams v = test_vehicle();
  NonlinearMpc c(v, NonlinearMpcSettings{});
  ReferenceHorizon ref = hover_reference(20, 0.1, Vec3::Zero(), 0.7);
  for (auto& pt : ref.points) {
    pt.velocity_mps = Vec3(6.0, -3.0, 1.5);  // fast: a large drag term
    pt.acceleration_mps2 = Vec3(1.5, 2.0, -0.5);
  }
  ControllerInput in;
  in.reference = &ref;
  in.external_force_n = Vec3(3.0, -2.0, 1.0);
  in.state.attitude = quaternion_from_euler({0.0, 0.0, 0.7});
  c.feedback(in);
  AttitudeLoopDynamics m = c.model();
  m.set_yaw_rate(0.0);
  const NonlinearMpc::State f =
      m.derivative(c.state_reference().col(3), c.input_reference().col(3));
  EXPECT_LT((f.segment<3>(3) - ref.points[3].acceleration_mps2).norm(), 1e-11);
  EXPECT_NEAR(f(6), 0.0, 1e-12);
  EXPECT_NEAR(f(7), 0.0, 1e-12);
}

// input_reference kTrajectory for the NMPC: integrated with the NMPC's own RK4 over one shooting
// interval from x_ref,k, u_ref,k lands on the reference tilt of node k + 1 to RK4's local error;
// the paper's steady-state u_ref falls short by about tau * phi_dot. Thrust and x_ref unchanged.
TEST(NonlinearMpc, TrajectoryInputReferenceCarriesTheAttitudeModelFromNodeToNode) {
  CircleSettings cs;
  cs.radius_m = 2.0;
  cs.speed_mps = 2.0;
  const CircleTrajectory circle(cs);
  ReferenceHorizon ref(20, 0.1);
  circle.sample_horizon(0.0, ref);
  ControllerInput in;
  in.reference = &ref;
  in.state.position_m = ref.points[0].position_m;
  in.state.velocity_mps = ref.points[0].velocity_mps;
  const auto run = [&](InputReference kind) {
    NonlinearMpcSettings s;
    s.input_reference = kind;
    auto c = std::make_unique<NonlinearMpc>(test_vehicle(), s);
    c->feedback(in);
    return c;
  };
  const auto paper = run(InputReference::kSteadyState);
  const auto consistent = run(InputReference::kTrajectory);
  double paper_miss = 0.0;
  for (int k = 0; k < 20; ++k) {
    const auto miss = [&](const NonlinearMpc& c) {
      NonlinearMpc::State next;
      EXPECT_TRUE(c.integrator().integrate(c.model(), c.state_reference().col(k),
                                           c.input_reference().col(k), &next));
      return Eigen::Vector2d(next(6) - c.state_reference()(6, k + 1),
                             next(7) - c.state_reference()(7, k + 1))
          .cwiseAbs()
          .maxCoeff();
    };
    EXPECT_LT(miss(*consistent), 1e-4) << k;  // measured at most 2.4e-5
    paper_miss = std::max(paper_miss, miss(*paper));
    EXPECT_EQ(consistent->input_reference()(2, k), paper->input_reference()(2, k));
  }
  EXPECT_EQ(consistent->state_reference(), paper->state_reference());
  EXPECT_GT(paper_miss, 5e-3) << paper_miss;
}

NonlinearMpcSettings converged_settings() {
  NonlinearMpcSettings s;
  s.sqp_converge = true;
  s.sqp_iterations = 500;
  s.sqp_step_tolerance = 1e-11;
  return s;
}

TEST(NonlinearMpc, RepeatedRtiTicksConvergeToTheSqpSolution) {
  const VehicleParams v = test_vehicle();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    // Moderate offsets from the reference (up to 0.6 m, 0.6 m/s): the full-step RTI (no
    // globalisation) then converges; far from it, full steps may cycle between active sets.
    const auto prob = nmpc_test::near_problem(rng, 20, 0.1, 2.0, 0.3);
    ControllerInput in;
    in.reference = &prob.reference;
    in.external_force_n = prob.force_n;
    in.state = state_from_model(prob.x0, 0.0);
    NonlinearMpc sqp(v, converged_settings());
    const ControllerOutput o_sqp = sqp.feedback(in);
    ASSERT_EQ(o_sqp.status, ControllerStatus::kOk);
    ASSERT_LT(sqp.last_step_norm(), 1e-11);
    ASSERT_GT(sqp.last_sqp_iterations(), 2);  // really nonlinear: RTI's first tick is not it
    NonlinearMpc rti(v, NonlinearMpcSettings{});
    double first_diff = 0.0, diff = 0.0;
    for (int tick = 0; tick < 100; ++tick) {
      const ControllerOutput o = rti.update(in);  // same x0, same time, same reference
      ASSERT_NE(o.status, ControllerStatus::kSolverFailed);
      diff = (rti.planned_inputs() - sqp.planned_inputs()).cwiseAbs().maxCoeff();
      if (tick == 0) first_diff = diff;
    }
    EXPECT_GT(first_diff, 1e-6) << "trial " << trial;
    EXPECT_LT(diff, 1e-8) << "trial " << trial;
    EXPECT_LT((rti.planned_states() - sqp.planned_states()).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(NonlinearMpc, TrustRegionBoundsTheAngleStepOfEachIteration) {
  // From the hover plan, a reference 8 m ahead: with full steps the first iteration jumps to
  // the pitch bound; the trust region lets each iteration move an angle by its radius only.
  const VehicleParams v = test_vehicle();
  const ReferenceHorizon ref = hover_reference(20, 0.1, Vec3(8.0, 0.0, 0.0));
  ControllerInput in;
  in.reference = &ref;
  NonlinearMpcSettings full_steps;
  full_steps.trust_region_angle_rad = 3.0;
  NonlinearMpc untrusted(v, full_steps);
  EXPECT_NEAR(untrusted.update(in).command.pitch_rad, v.limits.pitch_max_rad, 1e-9);
  NonlinearMpc c(v, NonlinearMpcSettings{});
  const double radius = NonlinearMpcSettings{}.trust_region_angle_rad;
  ASSERT_LT(radius, v.limits.pitch_max_rad);
  for (int tick = 1; tick <= 2; ++tick) {
    const ControllerOutput out = c.update(in);  // same state: one more iteration
    ASSERT_EQ(out.status, ControllerStatus::kOk);
    EXPECT_NEAR(out.command.pitch_rad, std::min(tick * radius, v.limits.pitch_max_rad), 1e-9);
    EXPECT_LE(c.planned_inputs().topRows<2>().cwiseAbs().maxCoeff(), tick * radius + 1e-9);
    expect_in_limits(out, v);
  }
}

TEST(NonlinearMpc, NanInputGivesInvalidInputAndASafeCommand) {
  const VehicleParams v = test_vehicle();
  NonlinearMpc c(v, NonlinearMpcSettings{});
  ReferenceHorizon ref = hover_reference(20, 0.1, Vec3(3.0, 0.0, 0.0));
  ControllerInput in;
  in.reference = &ref;
  // Cold controller: NaN state -> hover.
  in.state.position_m.x() = std::nan("");
  ControllerOutput out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  expect_in_limits(out, v);
  EXPECT_NEAR(out.command.thrust_n, v.mass_kg * kGravity, 1e-9);
  // With a plan: the shifted plan's first input, still in limits.
  in.state.position_m.x() = 0.0;
  for (int i = 0; i < 3; ++i) {
    in.state.time_s = 0.01 * i;
    ASSERT_EQ(c.update(in).status, ControllerStatus::kOk);
  }
  const NonlinearMpc::Input planned = c.planned_inputs().col(0);
  in.external_force_n.y() = std::numeric_limits<double>::infinity();
  out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  expect_in_limits(out, v);
  EXPECT_NEAR(out.command.pitch_rad, planned(1), 0.05);
  EXPECT_GT(out.command.pitch_rad, 0.05);  // still flying towards +x, not hover
  in.external_force_n.setZero();
  ref.points[7].acceleration_mps2.z() = std::nan("");
  out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  expect_in_limits(out, v);
  in.reference = nullptr;
  out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  expect_in_limits(out, v);
  // And it recovers.
  in.reference = &ref;
  ref.points[7].acceleration_mps2.z() = 0.0;
  out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
}

TEST(NonlinearMpc, QpFailureFallsBackToThePlanThenHover) {
  const VehicleParams v = test_vehicle();
  NonlinearMpc c(v, NonlinearMpcSettings{});
  const ReferenceHorizon ref = hover_reference(20, 0.1, Vec3(0.0, 3.0, 0.0));
  ControllerInput in;
  in.reference = &ref;
  for (int i = 0; i < 3; ++i) {
    in.state.time_s = 0.01 * i;
    ASSERT_EQ(c.update(in).status, ControllerStatus::kOk);
  }
  const NonlinearMpc::Input planned = c.planned_inputs().col(0);
  mavmpc::QpFailureInjection::set(c, true);
  in.state.time_s = 0.03;
  ControllerOutput out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kSolverFailed);
  expect_in_limits(out, v);
  EXPECT_NEAR(out.command.roll_rad, planned(0), 0.05);  // the shifted plan's input
  EXPECT_LT(out.command.roll_rad, -0.05);
  // The plan was dropped (reinitialised): the next failure has no plan left and hovers.
  in.state.time_s = 0.04;
  out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kSolverFailed);
  expect_in_limits(out, v);
  EXPECT_EQ(out.command.roll_rad, 0.0);
  EXPECT_EQ(out.command.pitch_rad, 0.0);
  EXPECT_NEAR(out.command.thrust_n, v.mass_kg * kGravity, 1e-9);
  mavmpc::QpFailureInjection::set(c, false);
  in.state.time_s = 0.05;
  out = c.update(in);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_LT(out.command.roll_rad, -0.05);
}

TEST(NonlinearMpc, QpIterationCapZeroStillGivesAFeasibleCommand) {
  const VehicleParams v = test_vehicle();
  NonlinearMpcSettings s;
  s.qp_max_iterations = 0;
  NonlinearMpc c(v, s);
  const ReferenceHorizon ref = hover_reference(20, 0.1, Vec3(10.0, -10.0, 5.0));
  ControllerInput in;
  in.reference = &ref;
  const ControllerOutput out = c.update(in);
  EXPECT_TRUE(out.status == ControllerStatus::kIterationLimit ||
              out.status == ControllerStatus::kOk);
  expect_in_limits(out, v);
}

TEST(NonlinearMpc, HorizonAndStepAreSetAtConstruction) {
  const VehicleParams v = test_vehicle();
  for (auto [n, dt] : {std::pair<int, double>{5, 0.2}, {10, 0.05}, {40, 0.1}, {1, 0.1}}) {
    NonlinearMpcSettings s;
    s.horizon_steps = n;
    s.dt_s = dt;
    NonlinearMpc c(v, s);
    EXPECT_EQ(c.horizon_steps(), n);
    EXPECT_DOUBLE_EQ(c.horizon_dt_s(), dt);
    if (c.qp_method() == QpMethod::kCondensed) {
      EXPECT_EQ(c.condensed_hessian().rows(), 3 * n);
    } else {
      EXPECT_GE(n, kNmpcRiccatiFrom);  // auto: the Riccati path from kNmpcRiccatiFrom
      ASSERT_NE(c.riccati_qp(), nullptr);
      EXPECT_EQ(c.riccati_qp()->size(), 3 * n);
    }
    const ReferenceHorizon ref = hover_reference(n, dt, Vec3(1.0, 0.0, 0.0));
    ControllerInput in;
    in.reference = &ref;
    const ControllerOutput out = c.update(in);
    EXPECT_EQ(out.status, ControllerStatus::kOk) << n << " " << dt;
    EXPECT_GT(out.command.pitch_rad, 0.0);  // accelerate towards +x
    expect_in_limits(out, v);
    // A horizon that is too short is invalid input.
    const ReferenceHorizon short_ref = hover_reference(n - 1, dt, Vec3::Zero());
    if (n > 1) {
      in.reference = &short_ref;
      EXPECT_EQ(c.update(in).status, ControllerStatus::kInvalidInput);
    }
  }
}

struct StepRun {
  double final_error = 1e9;
  double overshoot = 1e9;
  double rise_time = 1e9;
  double thrust_min = 1e9, thrust_max = -1e9;
  double max_tilt = 0.0;
  int not_ok = 0;
  bool in_limits = true;
};

StepRun run_step(const NonlinearMpcSettings& s, double duration_s) {
  const VehicleParams v = test_vehicle();
  AttitudeLoopPlant plant(v);
  NonlinearMpc c(v, s);
  ReferenceHorizon ref = hover_reference(s.horizon_steps, s.dt_s, Vec3(2.0, 0.0, 0.0));
  ControllerInput in;
  in.reference = &ref;
  StepRun r;
  r.overshoot = 0.0;
  const int ticks = static_cast<int>(duration_s * 100.0 + 0.5);
  for (int i = 0; i < ticks; ++i) {
    in.state = plant.state();
    const ControllerOutput out = c.update(in);
    if (out.status != ControllerStatus::kOk) ++r.not_ok;
    const auto& cmd = out.command;
    r.in_limits = r.in_limits && within_limits(cmd, v.limits);
    r.thrust_min = std::min(r.thrust_min, cmd.thrust_n);
    r.thrust_max = std::max(r.thrust_max, cmd.thrust_n);
    r.max_tilt = std::max(r.max_tilt, std::abs(cmd.pitch_rad));
    plant.set_command(cmd);
    plant.advance(0.01);
    const double x = plant.state().position_m.x();
    r.overshoot = std::max(r.overshoot, (x - 2.0) / 2.0);
    if (x >= 0.9 * 2.0 && r.rise_time > 1e8) r.rise_time = plant.time_s();
  }
  r.final_error = (plant.state().position_m - Vec3(2.0, 0.0, 0.0)).norm();
  return r;
}

TEST(NonlinearMpc, ClosedLoopStepOnTheAttitudeLoopPlant) {
  const VehicleParams v = test_vehicle();
  const StepRun r = run_step(NonlinearMpcSettings{}, 8.0);
  EXPECT_EQ(r.not_ok, 0);
  EXPECT_TRUE(r.in_limits);
  EXPECT_LT(r.final_error, 0.02);
  EXPECT_LT(r.overshoot, 0.10);
  EXPECT_LT(r.rise_time, 2.5);
  EXPECT_GT(r.max_tilt, 0.3);  // an aggressive manoeuvre, not a creep
  // Fig. 6: the NMPC uses the thrust range (it knows tilting costs lift and compensates).
  const double range = v.limits.thrust_max_n - v.limits.thrust_min_n;
  EXPECT_GT(r.thrust_max - r.thrust_min, 0.15 * range) << r.thrust_min << " .. " << r.thrust_max;
  std::printf("step: rise %.2f s, overshoot %.1f %%, thrust %.1f..%.1f N, max pitch %.2f rad\n",
              r.rise_time, 100 * r.overshoot, r.thrust_min, r.thrust_max, r.max_tilt);
}

TEST(NonlinearMpc, ClosedLoopStepWithGaussLegendre) {
  NonlinearMpcSettings s;
  s.integrator = IntegratorType::kGaussLegendre4;
  const StepRun r = run_step(s, 8.0);
  EXPECT_EQ(r.not_ok, 0);
  EXPECT_TRUE(r.in_limits);
  EXPECT_LT(r.final_error, 0.02);
  EXPECT_LT(r.overshoot, 0.10);
}

TEST(NonlinearMpc, GaussLegendreAndRk4ConvergeToNearlyTheSameSolution) {
  const VehicleParams v = test_vehicle();
  std::mt19937 rng(3);
  const auto prob = nmpc_test::random_problem(rng, 20, 0.1, 2.0);
  ControllerInput in;
  in.reference = &prob.reference;
  in.external_force_n = prob.force_n;
  in.state = state_from_model(prob.x0, 0.0);
  NonlinearMpcSettings s = converged_settings();
  NonlinearMpc rk4(v, s);
  s.integrator = IntegratorType::kGaussLegendre4;
  NonlinearMpc gl4(v, s);
  ASSERT_EQ(rk4.feedback(in).status, ControllerStatus::kOk);
  ASSERT_EQ(gl4.feedback(in).status, ControllerStatus::kOk);
  const double d = (rk4.planned_inputs() - gl4.planned_inputs()).cwiseAbs().maxCoeff();
  EXPECT_LT(d, 1e-2);
  EXPECT_GT(d, 0.0);  // different discretisations really ran
}

}  // namespace
}  // namespace mavmpc
