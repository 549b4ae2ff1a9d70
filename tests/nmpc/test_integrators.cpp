// Shooting integrators: order of accuracy (error against a very fine reference solution as the
// step shrinks) and sensitivities against central finite differences, for RK4 and GL4.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mavmpc/control/integrators.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {
namespace {

using State = ShootingIntegrator::State;
using Input = ShootingIntegrator::Input;

AttitudeLoopDynamics test_model() {
  AttitudeLoopDynamics m(neo_hexacopter());
  m.set_yaw_rate(0.7);
  m.set_external_acceleration(Vec3(0.4, -0.3, 0.2));
  m.set_wind_velocity(Vec3(1.0, 0.5, 0.0));
  m.parameters().rotor_drag_coefficient = 0.05;  // larger drag: more nonlinearity
  return m;
}

State test_state() {
  State x;
  x << 0.3, -0.2, 1.0, 2.0, -1.5, 0.4, 0.35, -0.3, 0.8;
  return x;
}

Input test_input() {
  Input u;
  u << -0.4, 0.5, 13.0;
  return u;
}

double slope(const std::vector<double>& h, const std::vector<double>& err) {
  // Least-squares slope of log(err) against log(h).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double lx = std::log(h[i]), ly = std::log(err[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

class IntegratorTest : public ::testing::TestWithParam<IntegratorType> {};

TEST_P(IntegratorTest, ErrorFallsAtFourthOrder) {
  const AttitudeLoopDynamics model = test_model();
  const double interval = 0.2;
  State ref;
  ASSERT_TRUE(ShootingIntegrator(IntegratorType::kRk4, interval, 1000)
                  .integrate(model, test_state(), test_input(), &ref));
  std::vector<double> hs, errs;
  for (int m : {2, 4, 8, 16}) {
    State x;
    ASSERT_TRUE(ShootingIntegrator(GetParam(), interval, m)
                    .integrate(model, test_state(), test_input(), &x));
    hs.push_back(interval / m);
    errs.push_back((x - ref).lpNorm<Eigen::Infinity>());
  }
  const double p = slope(hs, errs);
  EXPECT_GT(p, 3.6) << "errors " << errs[0] << " " << errs[1] << " " << errs[2] << " " << errs[3];
  EXPECT_LT(p, 4.6);
  EXPECT_LT(errs.back(), 1e-6);                 // h = 12.5 ms
  EXPECT_GT(errs.front(), 1e-3 * errs.back());  // the errors really shrink (test can fail)
}

TEST_P(IntegratorTest, SensitivitiesMatchCentralDifferences) {
  const AttitudeLoopDynamics model = test_model();
  for (int substeps : {1, 3}) {
    const ShootingIntegrator integ(GetParam(), 0.1, substeps);
    State x1;
    ShootingIntegrator::StateJacobian a;
    ShootingIntegrator::InputJacobian b;
    ASSERT_TRUE(integ.integrate(model, test_state(), test_input(), &x1, &a, &b));
    State x_plain;
    ASSERT_TRUE(integ.integrate(model, test_state(), test_input(), &x_plain));
    EXPECT_LT((x1 - x_plain).lpNorm<Eigen::Infinity>(), 1e-12);
    const double eps = 1e-6;
    for (int i = 0; i < 9; ++i) {
      State xp = test_state(), xm = test_state(), fp, fm;
      xp(i) += eps;
      xm(i) -= eps;
      ASSERT_TRUE(integ.integrate(model, xp, test_input(), &fp));
      ASSERT_TRUE(integ.integrate(model, xm, test_input(), &fm));
      const State fd = (fp - fm) / (2 * eps);
      EXPECT_LT((fd - a.col(i)).lpNorm<Eigen::Infinity>(), 1e-7) << "state column " << i;
    }
    for (int i = 0; i < 3; ++i) {
      Input up = test_input(), um = test_input();
      up(i) += eps;
      um(i) -= eps;
      State fp, fm;
      ASSERT_TRUE(integ.integrate(model, test_state(), up, &fp));
      ASSERT_TRUE(integ.integrate(model, test_state(), um, &fm));
      const State fd = (fp - fm) / (2 * eps);
      EXPECT_LT((fd - b.col(i)).lpNorm<Eigen::Infinity>(), 1e-7) << "input column " << i;
    }
    // Non-trivial coupling: thrust moves the velocity, angles move the velocity.
    EXPECT_GT(std::abs(b(3, 2)) + std::abs(b(4, 2)), 1e-3);
    EXPECT_GT(std::abs(a(3, 7)), 1e-2);
  }
}

TEST_P(IntegratorTest, NonFiniteInputIsReported) {
  const AttitudeLoopDynamics model = test_model();
  const ShootingIntegrator integ(GetParam(), 0.1, 2);
  Input u = test_input();
  u(2) = std::nan("");
  State x1;
  ShootingIntegrator::StateJacobian a;
  ShootingIntegrator::InputJacobian b;
  EXPECT_FALSE(integ.integrate(model, test_state(), u, &x1, &a, &b));
  EXPECT_FALSE(integ.integrate(model, test_state(), u, &x1));
}

INSTANTIATE_TEST_SUITE_P(Schemes, IntegratorTest,
                         ::testing::Values(IntegratorType::kRk4, IntegratorType::kGaussLegendre4),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Integrators, BothSchemesMatchTheFineSolutionOnOneShootingInterval) {
  // One 0.1 s interval in one step (the NMPC default) is accurate to well below the tracking
  // tolerances for both schemes.
  const AttitudeLoopDynamics model = test_model();
  State ref, xr, xg;
  ASSERT_TRUE(ShootingIntegrator(IntegratorType::kRk4, 0.1, 1000)
                  .integrate(model, test_state(), test_input(), &ref));
  ASSERT_TRUE(ShootingIntegrator(IntegratorType::kRk4, 0.1, 1)
                  .integrate(model, test_state(), test_input(), &xr));
  ASSERT_TRUE(ShootingIntegrator(IntegratorType::kGaussLegendre4, 0.1, 1)
                  .integrate(model, test_state(), test_input(), &xg));
  // A fast attitude transient (h / tau = 0.5) on a 0.1 s step: both within a few mm / mrad.
  EXPECT_LT((xr - ref).lpNorm<Eigen::Infinity>(), 5e-3);
  EXPECT_LT((xg - ref).lpNorm<Eigen::Infinity>(), 5e-3);
}

TEST(Integrators, RejectsBadConfiguration) {
  EXPECT_THROW(ShootingIntegrator(IntegratorType::kRk4, 0.0, 1), ConfigError);
  EXPECT_THROW(ShootingIntegrator(IntegratorType::kRk4, 0.1, 0), ConfigError);
  try {
    ShootingIntegrator(IntegratorType::kGaussLegendre4, 0.1, -2);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("substeps"), std::string::npos);
  }
}

}  // namespace
}  // namespace mavmpc
