// Linear MPC: condensed problem against the explicit cost, steady states, closed loop on the
// hover model itself, heading rotation and thrust compensation, failure paths and settings.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "support/qp_failure_injection.hpp"
#include "test_lmpc_util.hpp"

namespace mavmpc {
namespace {

using namespace hover_index;
using lmpc_test::constant_reference;
using lmpc_test::state_from_hover;
using lmpc_test::test_vehicle;

// Explicit cost of eq. (7) (plus the optional rate term) by simulating the model.
double explicit_cost(const LinearMpc& c, const Eigen::VectorXd& u_all, const Vec3& f) {
  const int n = c.horizon_steps();
  const HoverModel& m = c.model();
  HoverStateVector x = c.initial_state();
  HoverInputVector u_prev = c.previous_input();
  double j = 0.0;
  for (int k = 0; k < n; ++k) {
    const HoverInputVector u = u_all.segment<3>(3 * k);
    const HoverStateVector ex = x - c.state_reference().col(k);
    const HoverInputVector eu = u - c.input_reference().col(k);
    j += ex.dot(c.state_weight() * ex) + eu.dot(c.input_weight() * eu) +
         (u - u_prev).dot(c.input_rate_weight() * (u - u_prev));
    x = m.a * x + m.b * u + m.b_d * f;
    u_prev = u;
  }
  const HoverStateVector ex = x - c.state_reference().col(n);
  return j + ex.dot(c.terminal_weight() * ex);
}

ControllerInput make_input(const VehicleState& s, const ReferenceHorizon& r, const Vec3& f) {
  ControllerInput in;
  in.state = s;
  in.reference = &r;
  in.external_force_n = f;
  return in;
}

// input_reference: on a 2 m/s circle of radius 2 m the reference tilt turns at 1 rad/s. The
// paper's steady-state u_ref (eq. 5 per node) is not a trajectory of the model's attitude rows:
// one ZOH step from phi_ref,k under it falls short of phi_ref,k+1 by about tau * phi_dot. With
// kTrajectory it is exact for the model's own ZOH matrices (linear_model.hpp, an independent
// matrix exponential), while the thrust row and x_ref are unchanged.
TEST(LinearMpc, TrajectoryInputReferenceCarriesTheAttitudeModelFromNodeToNode) {
  CircleSettings cs;
  cs.center_m = Vec3(0.0, 0.0, 1.0);
  cs.radius_m = 2.0;
  cs.speed_mps = 2.0;
  const CircleTrajectory circle(cs);
  ReferenceHorizon ref(20, 0.1);
  circle.sample_horizon(0.0, ref);
  const VehicleState start = state_from_hover(HoverStateVector::Zero(), 0.0, 0.0);
  const auto run = [&](InputReference kind) {
    LinearMpcSettings s;
    s.input_reference = kind;
    auto c = std::make_unique<LinearMpc>(test_vehicle(), s);
    c->update(make_input(start, ref, Vec3::Zero()));
    return c;
  };
  const auto paper = run(InputReference::kSteadyState);
  const auto consistent = run(InputReference::kTrajectory);
  const HoverModel& m = consistent->model();
  double paper_miss = 0.0;
  for (int k = 0; k < 20; ++k) {
    for (const int row : {kRoll, kPitch}) {
      const auto step = [&](const LinearMpc& c) {
        const HoverStateVector next =
            m.a * c.state_reference().col(k) + m.b * c.input_reference().col(k);
        return next(row) - c.state_reference()(row, k + 1);
      };
      EXPECT_NEAR(step(*consistent), 0.0, 1e-12) << "k " << k << " row " << row;
      paper_miss = std::max(paper_miss, std::abs(step(*paper)));
    }
    EXPECT_EQ(consistent->input_reference()(kThrust, k), paper->input_reference()(kThrust, k));
  }
  EXPECT_EQ(consistent->state_reference(), paper->state_reference());
  // The 0.2 rad tilt of 2 m/s^2 turns at 1 rad/s: 0.020 rad short per step (measured).
  EXPECT_GT(paper_miss, 5e-3) << paper_miss;
}

TEST(LinearMpc, CondensedQpEqualsTheExplicitCost) {
  LinearMpcSettings s;
  s.r_delta_command = Vec3(0.3, 0.3, 0.01);
  LinearMpc c(test_vehicle(), s);
  std::mt19937 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  ReferenceHorizon ref = constant_reference(s.horizon_steps, s.dt_s, Vec3(1, 2, 3));
  for (auto& pt : ref.points) {
    pt.velocity_mps = Vec3(nd(rng), nd(rng), nd(rng));
    pt.acceleration_mps2 = Vec3(nd(rng), nd(rng), nd(rng));
  }
  HoverStateVector x;
  for (int i = 0; i < 8; ++i) x[i] = 0.3 * nd(rng);
  const Vec3 f(2.0, -1.0, 3.0);
  c.update(make_input(state_from_hover(x, 0.4, 0.0), ref, f));
  c.update(make_input(state_from_hover(x, 0.4, 0.01), ref, f));  // now with a previous input
  const int nv = 3 * s.horizon_steps;
  const Eigen::MatrixXd& h = c.condensed_hessian();
  const Eigen::VectorXd& g = c.condensed_gradient();
  // J(U)/2 - (1/2 U'HU + g'U) is the same constant for every U.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nv);
  const double c0 = 0.5 * explicit_cost(c, zero, f);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd u(nv);
    for (int i = 0; i < nv; ++i) u[i] = nd(rng);
    const double q = 0.5 * u.dot(h * u) + g.dot(u);
    EXPECT_NEAR(0.5 * explicit_cost(c, u, f) - c0, q, 1e-8 * (1.0 + std::abs(q)));
  }
}

TEST(LinearMpc, AtTheReferenceItCommandsHover) {
  const VehicleParams v = test_vehicle();
  LinearMpc c(v, LinearMpcSettings{});
  const ReferenceHorizon ref = constant_reference(20, 0.1, Vec3(1, -2, 3), 0.5);
  HoverStateVector x = HoverStateVector::Zero();
  x.segment<3>(0) = Vec3(1, -2, 3);
  const ControllerOutput out =
      c.update(make_input(state_from_hover(x, 0.5, 0.0), ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(out.command.roll_rad, 0.0, 1e-9);
  EXPECT_NEAR(out.command.pitch_rad, 0.0, 1e-9);
  EXPECT_NEAR(out.command.yaw_rate_radps, 0.0, 1e-9);
  EXPECT_NEAR(out.command.thrust_n, v.mass_kg * kGravity, 1e-7);
  EXPECT_LT(out.info.kkt_residual, 1e-8);
  EXPECT_GT(out.info.solve_time_us, 0.0);
}

TEST(LinearMpc, SteadyStateTargetsAccountForTheDisturbanceAndDrag) {
  const VehicleParams v = test_vehicle();
  LinearMpc c(v, LinearMpcSettings{});
  // Moving at constant velocity against a constant external force: the reference is an
  // equilibrium of the model, so the optimal plan is u_ref at every stage.
  const Vec3 vel(1.0, -0.5, 0.2);
  const Vec3 f(3.0, 2.0, -4.0);
  ReferenceHorizon ref(20, 0.1);
  for (int k = 0; k <= 20; ++k) {
    ref.points[k].position_m = Vec3(0.5, 0.5, 1.0) + vel * (0.1 * k);
    ref.points[k].velocity_mps = vel;
  }
  c.update(make_input(state_from_hover(HoverStateVector::Zero(), 0.0, 0.0), ref, f));
  const auto& xr = c.state_reference();
  const auto& ur = c.input_reference();
  const double kd = v.rotor_drag_coefficient * kGravity;
  EXPECT_NEAR(xr(kPitch, 0), (kd * vel.x() - f.x() / v.mass_kg) / kGravity, 1e-12);
  EXPECT_NEAR(xr(kRoll, 0), -(kd * vel.y() - f.y() / v.mass_kg) / kGravity, 1e-12);
  EXPECT_NEAR(ur(kRollCmd, 0), xr(kRoll, 0) / v.attitude_model.roll_gain, 1e-12);
  EXPECT_NEAR(ur(kThrust, 0), -f.z() / v.mass_kg, 1e-12);
  // (x_ref, u_ref) satisfies the discrete model.
  const HoverModel& m = c.model();
  for (int k = 0; k < 20; ++k) {
    const HoverStateVector next = m.a * xr.col(k) + m.b * ur.col(k) + m.b_d * f;
    EXPECT_LT((next - xr.col(k + 1)).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
  // Started on the reference, the plan is the feed-forward.
  HoverStateVector x0 = xr.col(0);
  const ControllerOutput out = c.update(make_input(state_from_hover(x0, 0.0, 0.0), ref, f));
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  for (int k = 0; k < 20; ++k) {
    EXPECT_LT((c.planned_inputs().segment<3>(3 * k) - ur.col(k)).cwiseAbs().maxCoeff(), 1e-7);
  }
}

struct LoopResult {
  bool converged = false;
  bool inputs_in_box = true;
  bool commands_in_limits = true;
  bool saturated_at_start = false;
  double overshoot_m = 0.0;
  double final_error_m = 0.0;
};

// Closed loop on the linear model itself: the controller at 100 Hz, the plant as the exact
// discretisation of the same continuous model at 10 ms.
LoopResult run_linear_loop(const LinearMpcSettings& s, const Vec3& start, const Vec3& force,
                           double yaw, double duration_s) {
  const VehicleParams v = test_vehicle();
  LinearMpc c(v, s);
  const HoverModel plant = discretize_zoh(hover_model_continuous(v), 0.01);
  const Vec3 target(0.0, 0.0, 1.0);
  const ReferenceHorizon ref = constant_reference(s.horizon_steps, s.dt_s, target, yaw);
  HoverStateVector x = HoverStateVector::Zero();
  x.segment<3>(0) = start;
  LoopResult r;
  const Vec3 dir = (target - start).normalized();
  const int steps = static_cast<int>(duration_s / 0.01);
  for (int i = 0; i < steps; ++i) {
    const ControllerOutput out =
        c.update(make_input(state_from_hover(x, yaw, 0.01 * i), ref, force));
    EXPECT_EQ(out.status, ControllerStatus::kOk) << "tick " << i;
    const HoverInputVector u = c.applied_input();
    const Eigen::VectorXd& lb = c.input_lower_bounds();
    const Eigen::VectorXd& ub = c.input_upper_bounds();
    for (int j = 0; j < 3; ++j) r.inputs_in_box = r.inputs_in_box && u[j] >= lb[j] && u[j] <= ub[j];
    r.commands_in_limits = r.commands_in_limits && within_limits(out.command, v.limits);
    if (i == 0) r.saturated_at_start = out.saturated;
    x = plant.a * x + plant.b * u + plant.b_d * force;
    r.overshoot_m = std::max(r.overshoot_m, (x.segment<3>(0) - target).dot(dir));
  }
  r.final_error_m = (x.segment<3>(0) - target).norm();
  r.converged = r.final_error_m < 0.01 && x.segment<3>(3).norm() < 0.01;
  return r;
}

TEST(LinearMpc, ClosedLoopOnTheModelFromTenMetresConverges) {
  const LoopResult r =
      run_linear_loop(LinearMpcSettings{}, Vec3(10.0, 0.0, 1.0), Vec3::Zero(), 0.0, 15.0);
  EXPECT_TRUE(r.converged) << "final error " << r.final_error_m;
  EXPECT_TRUE(r.inputs_in_box);
  EXPECT_TRUE(r.commands_in_limits);
  EXPECT_TRUE(r.saturated_at_start);
  EXPECT_LT(r.overshoot_m, 0.5) << "well damped: under 5 % of the 10 m step";
}

TEST(LinearMpc, ClosedLoopWithHeadingAndDisturbanceIsOffsetFree) {
  const LoopResult r =
      run_linear_loop(LinearMpcSettings{}, Vec3(-3.0, 4.0, -1.0), Vec3(4.0, -3.0, 5.0), 0.9, 15.0);
  EXPECT_TRUE(r.converged) << "final error " << r.final_error_m;
  EXPECT_LT(r.final_error_m, 1e-3);
  EXPECT_TRUE(r.inputs_in_box);
  EXPECT_TRUE(r.commands_in_limits);
}

TEST(LinearMpc, HorizonAndStepAreRunTimeSettings) {
  for (const auto& nd : {std::pair<int, double>{5, 0.2}, {10, 0.05}, {40, 0.05}, {30, 0.1}}) {
    LinearMpcSettings s;
    s.horizon_steps = nd.first;
    s.dt_s = nd.second;
    LinearMpc c(test_vehicle(), s);
    EXPECT_EQ(c.horizon_steps(), nd.first);
    EXPECT_DOUBLE_EQ(c.horizon_dt_s(), nd.second);
    if (nd.first < kLmpcRiccatiFrom) {
      EXPECT_EQ(c.qp_method(), QpMethod::kCondensed);
      EXPECT_EQ(c.condensed_hessian().rows(), 3 * nd.first);
    } else {
      ASSERT_NE(c.riccati_qp(), nullptr);  // auto: the Riccati path from kLmpcRiccatiFrom
      EXPECT_EQ(c.riccati_qp()->size(), 3 * nd.first);
    }
    const LoopResult r = run_linear_loop(s, Vec3(2.0, -2.0, 0.0), Vec3::Zero(), 0.3, 12.0);
    EXPECT_TRUE(r.converged) << "N " << nd.first << " dt " << nd.second << " error "
                             << r.final_error_m;
    EXPECT_TRUE(r.inputs_in_box);
  }
}

TEST(LinearMpc, HeadingFreeCommandIsRotatedIntoTheBodyFrame) {
  const VehicleParams v = test_vehicle();
  LinearMpc c(v, LinearMpcSettings{});
  const double yaw = 1.1;
  const ReferenceHorizon ref = constant_reference(20, 0.1, Vec3(0.5, 0.3, 0.0), yaw);
  const ControllerOutput out =
      c.update(make_input(state_from_hover(HoverStateVector::Zero(), yaw, 0.0), ref, Vec3::Zero()));
  ASSERT_EQ(out.status, ControllerStatus::kOk);
  const HoverInputVector u = c.applied_input();
  // eq. (6) inverted: body command back to heading-free.
  const double phi_i = std::cos(yaw) * out.command.roll_rad - std::sin(yaw) * out.command.pitch_rad;
  const double theta_i =
      std::sin(yaw) * out.command.roll_rad + std::cos(yaw) * out.command.pitch_rad;
  EXPECT_NEAR(phi_i, u(kRollCmd), 1e-12);
  EXPECT_NEAR(theta_i, u(kPitchCmd), 1e-12);
  // +x error at any heading: pitch forward in the heading-free frame, roll left for +y.
  EXPECT_GT(u(kPitchCmd), 0.0);
  EXPECT_LT(u(kRollCmd), 0.0);
}

TEST(LinearMpc, ThrustIsCompensatedForTheMeasuredTilt) {
  const VehicleParams v = test_vehicle();
  LinearMpc c(v, LinearMpcSettings{});
  const ReferenceHorizon ref = constant_reference(20, 0.1, Vec3::Zero());
  HoverStateVector x = HoverStateVector::Zero();
  x(kRoll) = 0.2;
  x(kPitch) = -0.1;
  const ControllerOutput out =
      c.update(make_input(state_from_hover(x, 0.0, 0.0), ref, Vec3::Zero()));
  ASSERT_EQ(out.status, ControllerStatus::kOk);
  // eq. (9)
  const double expected =
      v.mass_kg * (c.applied_input()(kThrust) + kGravity) / (std::cos(0.2) * std::cos(-0.1));
  EXPECT_NEAR(out.command.thrust_n, expected, 1e-9);
}

TEST(LinearMpc, InvalidInputsGiveAFiniteCommandInsideTheLimits) {
  const VehicleParams v = test_vehicle();
  LinearMpc c(v, LinearMpcSettings{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ReferenceHorizon ref = constant_reference(20, 0.1, Vec3(5, 5, 5));
  const VehicleState good = state_from_hover(HoverStateVector::Zero(), 0.0, 0.0);

  VehicleState bad_state = good;
  bad_state.position_m.x() = nan;
  ControllerOutput out = c.update(make_input(bad_state, ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  EXPECT_TRUE(within_limits(out.command, v.limits));

  out = c.update(make_input(good, ref, Vec3(nan, 0, 0)));
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  EXPECT_TRUE(within_limits(out.command, v.limits));
  EXPECT_GT(out.command.pitch_rad, 0.0);  // still steers towards the reference (LQR law)

  ReferenceHorizon bad_ref = ref;
  bad_ref.points[7].acceleration_mps2.y() = std::numeric_limits<double>::infinity();
  out = c.update(make_input(good, bad_ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  EXPECT_TRUE(within_limits(out.command, v.limits));

  bad_ref = ref;
  bad_ref.points[0].position_m.z() = nan;
  out = c.update(make_input(good, bad_ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  EXPECT_TRUE(within_limits(out.command, v.limits));

  ControllerInput no_ref = make_input(good, ref, Vec3::Zero());
  no_ref.reference = nullptr;
  out = c.update(no_ref);
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  EXPECT_TRUE(within_limits(out.command, v.limits));

  const ReferenceHorizon short_ref = constant_reference(5, 0.1, Vec3::Zero());
  out = c.update(make_input(good, short_ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kInvalidInput);
  EXPECT_TRUE(within_limits(out.command, v.limits));

  // And it recovers on the next good tick.
  out = c.update(make_input(good, ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kOk);
}

TEST(LinearMpc, QpFailureFallsBackToTheClampedLqrLaw) {
  const VehicleParams v = test_vehicle();
  LinearMpc c(v, LinearMpcSettings{});
  const ReferenceHorizon ref = constant_reference(20, 0.1, Vec3(0.3, -0.2, 0.1));
  const VehicleState s = state_from_hover(HoverStateVector::Zero(), 0.0, 0.0);
  const ControllerOutput mpc = c.update(make_input(s, ref, Vec3::Zero()));
  ASSERT_EQ(mpc.status, ControllerStatus::kOk);
  mavmpc::QpFailureInjection::set(c, true);
  const ControllerOutput out = c.update(make_input(s, ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kSolverFailed);
  EXPECT_TRUE(within_limits(out.command, v.limits));
  const HoverInputVector expected =
      (c.input_reference().col(0) - c.lqr_gain() * (c.initial_state() - c.state_reference().col(0)))
          .cwiseMax(c.input_lower_bounds().head<3>())
          .cwiseMin(c.input_upper_bounds().head<3>());
  EXPECT_LT((c.applied_input() - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Far away the LQR law saturates and the clamp holds it inside the limits.
  const ReferenceHorizon far = constant_reference(20, 0.1, Vec3(50, -50, 20));
  const ControllerOutput sat = c.update(make_input(s, far, Vec3::Zero()));
  EXPECT_EQ(sat.status, ControllerStatus::kSolverFailed);
  EXPECT_TRUE(sat.saturated);
  EXPECT_TRUE(within_limits(sat.command, v.limits));
  mavmpc::QpFailureInjection::set(c, false);
  EXPECT_EQ(c.update(make_input(s, ref, Vec3::Zero())).status, ControllerStatus::kOk);
}

TEST(LinearMpc, IterationCapGivesAFeasibleCommand) {
  const VehicleParams v = test_vehicle();
  LinearMpcSettings s;
  s.qp_max_iterations = 1;
  LinearMpc c(v, s);
  const ReferenceHorizon ref = constant_reference(20, 0.1, Vec3(10, 0, 0));
  const ControllerOutput out =
      c.update(make_input(state_from_hover(HoverStateVector::Zero(), 0.0, 0.0), ref, Vec3::Zero()));
  EXPECT_EQ(out.status, ControllerStatus::kIterationLimit);
  EXPECT_EQ(out.info.iterations, 1);
  EXPECT_TRUE(within_limits(out.command, v.limits));
}

TEST(LinearMpc, SettingsValidationNamesFieldValueAndRange) {
  const VehicleParams v = test_vehicle();
  auto message = [&](const LinearMpcSettings& s) -> std::string {
    try {
      LinearMpc c(v, s);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  LinearMpcSettings s;
  s.horizon_steps = 0;
  std::string m = message(s);
  EXPECT_NE(m.find("horizon_steps"), std::string::npos) << m;
  EXPECT_NE(m.find("= 0"), std::string::npos) << m;
  EXPECT_NE(m.find("[1, 200]"), std::string::npos) << m;
  s = LinearMpcSettings{};
  s.dt_s = -0.1;
  EXPECT_NE(message(s).find("dt_s"), std::string::npos);
  s = LinearMpcSettings{};
  s.r_command.z() = 0.0;
  EXPECT_NE(message(s).find("r_command[2]"), std::string::npos);
  s = LinearMpcSettings{};
  s.q_velocity.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(s).find("q_velocity[0]"), std::string::npos);
  s = LinearMpcSettings{};
  s.qp_max_iterations = -3;
  EXPECT_NE(message(s).find("qp_max_iterations"), std::string::npos);
  VehicleParams weak = v;
  weak.limits.thrust_max_n = 0.5 * v.mass_kg * kGravity;  // cannot hover
  EXPECT_THROW(LinearMpc(weak, LinearMpcSettings{}), ConfigError);
  EXPECT_NO_THROW(LinearMpcSettings{}.validate());
}

TEST(LinearMpc, ResetForgetsTheWarmStart) {
  LinearMpc c(test_vehicle(), LinearMpcSettings{});
  const ReferenceHorizon ref = constant_reference(20, 0.1, Vec3(10, 0, 0));
  const ControllerInput in =
      make_input(state_from_hover(HoverStateVector::Zero(), 0.0, 0.0), ref, Vec3::Zero());
  const ControllerOutput cold = c.update(in);
  const Eigen::VectorXd u_cold = c.planned_inputs();
  const ControllerOutput warm = c.update(in);
  EXPECT_LE(warm.info.iterations, cold.info.iterations);
  EXPECT_LT((c.planned_inputs() - u_cold).cwiseAbs().maxCoeff(), 1e-9);
  c.reset();
  const ControllerOutput again = c.update(in);
  EXPECT_EQ(again.info.iterations, cold.info.iterations);
  EXPECT_EQ(c.name(), "lmpc");
}

}  // namespace
}  // namespace mavmpc
