// Hover linearisation, exact ZOH discretisation against RK4 integration, and the DARE solver
// against the Riccati recursion iterated to convergence.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/linear_model.hpp"

namespace mavmpc {
namespace {

using namespace hover_index;

VehicleParams test_vehicle() {
  VehicleParams v;  // defaults are the NEO of Table 2
  v.rotor_drag_coefficient = 0.05;
  return v;
}

TEST(HoverModel, ContinuousModelHasThePaperStructure) {
  const VehicleParams v = test_vehicle();
  const HoverModel m = hover_model_continuous(v);
  EXPECT_EQ(m.dt_s, 0.0);
  EXPECT_DOUBLE_EQ(m.a(kPx, kVx), 1.0);
  EXPECT_DOUBLE_EQ(m.a(kPz, kVz), 1.0);
  // x_dd = g theta, y_dd = -g phi (world z up, R = Rz Ry Rx, psi = 0).
  EXPECT_DOUBLE_EQ(m.a(kVx, kPitch), kGravity);
  EXPECT_DOUBLE_EQ(m.a(kVy, kRoll), -kGravity);
  EXPECT_DOUBLE_EQ(m.a(kVx, kVx), -0.05 * kGravity);
  EXPECT_DOUBLE_EQ(m.a(kVz, kVz), 0.0);
  EXPECT_DOUBLE_EQ(m.b(kVz, kThrust), 1.0);
  EXPECT_DOUBLE_EQ(m.a(kRoll, kRoll), -1.0 / v.attitude_model.roll_time_constant_s);
  EXPECT_DOUBLE_EQ(m.b(kPitch, kPitchCmd),
                   v.attitude_model.pitch_gain / v.attitude_model.pitch_time_constant_s);
  EXPECT_DOUBLE_EQ(m.b_d(kVy, 1), 1.0 / v.mass_kg);
  // Steady state of the attitude loop: phi = k_phi phi_cmd (eq. 5).
  EXPECT_NEAR(-m.b(kRoll, kRollCmd) / m.a(kRoll, kRoll), v.attitude_model.roll_gain, 1e-15);
}

HoverStateVector rk4(const HoverModel& c, HoverStateVector x, const HoverInputVector& u,
                     const Vec3& f, double dt, int steps) {
  const double h = dt / steps;
  auto rhs = [&](const HoverStateVector& s) -> HoverStateVector {
    return c.a * s + c.b * u + c.b_d * f;
  };
  for (int i = 0; i < steps; ++i) {
    const HoverStateVector k1 = rhs(x);
    const HoverStateVector k2 = rhs(x + 0.5 * h * k1);
    const HoverStateVector k3 = rhs(x + 0.5 * h * k2);
    const HoverStateVector k4 = rhs(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(HoverModel, ZeroOrderHoldMatchesIntegratingTheContinuousModel) {
  const HoverModel c = hover_model_continuous(test_vehicle());
  std::mt19937 rng(42);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (double dt : {0.01, 0.05, 0.1, 0.2}) {
    const HoverModel d = discretize_zoh(c, dt);
    EXPECT_EQ(d.dt_s, dt);
    for (int trial = 0; trial < 20; ++trial) {
      HoverStateVector x;
      for (int i = 0; i < kHoverStateSize; ++i) x[i] = nd(rng);
      const HoverInputVector u(0.3 * nd(rng), 0.3 * nd(rng), 2.0 * nd(rng));
      const Vec3 f(5.0 * nd(rng), 5.0 * nd(rng), 5.0 * nd(rng));
      const HoverStateVector exact = rk4(c, x, u, f, dt, 2000);
      const HoverStateVector disc = d.a * x + d.b * u + d.b_d * f;
      EXPECT_LT((exact - disc).cwiseAbs().maxCoeff(), 1e-11) << "dt " << dt;
    }
  }
}

TEST(HoverModel, DiscretisationRejectsBadInput) {
  const HoverModel c = hover_model_continuous(test_vehicle());
  EXPECT_THROW(discretize_zoh(c, 0.0), ConfigError);
  EXPECT_THROW(discretize_zoh(c, -0.1), ConfigError);
  EXPECT_THROW(discretize_zoh(discretize_zoh(c, 0.1), 0.1), ConfigError);
  VehicleParams bad = test_vehicle();
  bad.attitude_model.roll_time_constant_s = 0.0;
  EXPECT_THROW(hover_model_continuous(bad), ConfigError);
}

// Independent method: iterate P <- Q + A'PA - A'PB (R + B'PB)^-1 B'PA from P = Q.
Eigen::MatrixXd riccati_recursion(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                  const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  Eigen::MatrixXd p = q;
  for (int it = 0; it < 200000; ++it) {
    const Eigen::MatrixXd bpa = b.transpose() * p * a;
    Eigen::MatrixXd next =
        q + a.transpose() * p * a - bpa.transpose() * (r + b.transpose() * p * b).ldlt().solve(bpa);
    next = 0.5 * (next + next.transpose()).eval();
    const double change = (next - p).cwiseAbs().maxCoeff();
    p = next;
    if (change < 1e-14 * std::max(1.0, p.cwiseAbs().maxCoeff())) break;
  }
  return p;
}

double spectral_radius(const Eigen::MatrixXd& m) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(m).eigenvalues().cwiseAbs().maxCoeff();
}

TEST(Dare, HoverModelSolutionIsStabilisingAndMatchesTheRecursion) {
  const HoverModel d = discretize_zoh(hover_model_continuous(test_vehicle()), 0.1);
  HoverStateMatrix q = HoverStateMatrix::Zero();
  q.diagonal() << 40, 40, 60, 20, 20, 25, 20, 20;
  const Eigen::Matrix3d r = Eigen::Vector3d(25, 25, 1).asDiagonal();
  const DareResult res = solve_dare(d.a, d.b, q, r);
  ASSERT_TRUE(res.converged);
  EXPECT_LT(res.iterations, 30);  // doubling converges quadratically
  EXPECT_LT(res.residual, 1e-10);
  EXPECT_LT(dare_residual(d.a, d.b, q, r, res.p), 1e-8);
  EXPECT_LT((res.p - res.p.transpose()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(res.p).eigenvalues().minCoeff(), 0.0);
  // The open loop is not stable (integrators); A - BK is Schur stable.
  EXPECT_GE(spectral_radius(d.a), 1.0 - 1e-12);
  EXPECT_LT(spectral_radius(d.a - d.b * res.k), 1.0);
  const Eigen::MatrixXd p_rec = riccati_recursion(d.a, d.b, q, r);
  EXPECT_LT((res.p - p_rec).cwiseAbs().maxCoeff() / p_rec.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Dare, RandomStabilisableSystemsMatchTheRecursion) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 7;
    const int m = 1 + trial % 3;
    Eigen::MatrixXd a(n, n), b(n, m), lq(n, n), lr(m, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = 0.5 * nd(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) b(i, j) = nd(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) lq(i, j) = nd(rng);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) lr(i, j) = nd(rng);
    const Eigen::MatrixXd q = lq * lq.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd r = lr * lr.transpose() + 0.1 * Eigen::MatrixXd::Identity(m, m);
    const DareResult res = solve_dare(a, b, q, r);
    ASSERT_TRUE(res.converged) << trial;
    EXPECT_LT(res.residual, 1e-9) << trial;
    EXPECT_LT(spectral_radius(a - b * res.k), 1.0) << trial;
    const Eigen::MatrixXd p_rec = riccati_recursion(a, b, q, r);
    EXPECT_LT((res.p - p_rec).cwiseAbs().maxCoeff() / p_rec.cwiseAbs().maxCoeff(), 1e-8) << trial;
  }
}

TEST(Dare, RejectsIndefiniteInputWeight) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Identity(2, 1);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(solve_dare(a, b, q, Eigen::MatrixXd::Constant(1, 1, -1.0)), ConfigError);
  EXPECT_THROW(solve_dare(a, b, Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(1, 1)),
               ConfigError);
}

}  // namespace
}  // namespace mavmpc
