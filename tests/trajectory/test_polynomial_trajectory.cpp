#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/polynomial_trajectory.hpp"
#include "mavmpc/trajectory/trajectory_stats.hpp"
#include "trajectory_checks.hpp"

namespace mavmpc {
namespace {

using ::testing::HasSubstr;

double deg(double d) { return d * kPi / 180.0; }

std::vector<Waypoint> sample_waypoints() {
  std::vector<Waypoint> w(5);
  w[0].position_m = Vec3(0.0, 0.0, 1.0);
  w[1].position_m = Vec3(2.0, 1.0, 1.5);
  w[2].position_m = Vec3(3.0, -1.0, 2.0);
  w[3].position_m = Vec3(1.0, -2.0, 1.0);
  w[4].position_m = Vec3(-1.0, 0.5, 1.2);
  w[0].yaw_rad = 0.0;
  w[1].yaw_rad = deg(90.0);
  w[2].yaw_rad = deg(170.0);
  w[3].yaw_rad = deg(-170.0);
  w[4].yaw_rad = deg(-90.0);
  return w;
}
const std::vector<double> kTimes = {1.5, 2.0, 1.0, 2.5};

class PolynomialOrderTest : public ::testing::TestWithParam<PolynomialOrder> {};

TEST_P(PolynomialOrderTest, HitsWaypointsAndRestsAtTheEnds) {
  const auto w = sample_waypoints();
  const PolynomialTrajectory traj(w, kTimes, GetParam());
  EXPECT_EQ(traj.degree(), GetParam() == PolynomialOrder::kMinimumSnap ? 7 : 5);
  ASSERT_EQ(traj.knot_times_s().size(), w.size());
  EXPECT_DOUBLE_EQ(traj.duration_s(), 7.0);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const ReferencePoint p = traj.sample(traj.knot_times_s()[i]);
    EXPECT_LT((p.position_m - w[i].position_m).norm(), 1e-9) << "waypoint " << i;
    EXPECT_NEAR(wrap_angle(p.yaw_rad - *w[i].yaw_rad), 0.0, 1e-9) << "waypoint " << i;
  }
  const int rest_orders = GetParam() == PolynomialOrder::kMinimumSnap ? 3 : 2;
  for (int k = 1; k <= rest_orders; ++k) {
    EXPECT_LT(traj.segment_derivative(0, 0.0, k).norm(), 1e-9) << "order " << k;
    EXPECT_LT(traj.segment_derivative(3, kTimes[3], k).norm(), 1e-9) << "order " << k;
  }
  EXPECT_NEAR(traj.segment_yaw_derivative(0, 0.0, 1), 0.0, 1e-9);
  EXPECT_NEAR(traj.segment_yaw_derivative(3, kTimes[3], 2), 0.0, 1e-9);
  test::expect_derivatives_match(traj, 0.0, 7.0, 300);
  test::expect_holds_after_end(traj);
  test::expect_start_before_zero(traj);
}

TEST_P(PolynomialOrderTest, ContinuousAtEveryJoin) {
  const PolynomialTrajectory traj(sample_waypoints(), kTimes, GetParam());
  // Imposed: C^(r-1) (snap: through jerk; jerk: through acceleration). At the optimum with
  // free interior derivatives the Euler-Lagrange conditions make it C^(2r-2).
  const int optimal_orders = GetParam() == PolynomialOrder::kMinimumSnap ? 6 : 4;
  for (int i = 0; i + 1 < traj.segments(); ++i) {
    for (int k = 0; k <= optimal_orders; ++k) {
      const Vec3 left = traj.segment_derivative(i, kTimes[i], k);
      const Vec3 right = traj.segment_derivative(i + 1, 0.0, k);
      EXPECT_LT((left - right).norm(), 1e-7 * (1.0 + left.norm()))
          << "join " << i << " derivative " << k;
    }
    for (int k = 0; k <= 4; ++k) {  // yaw is minimum jerk: C^4
      const double left = traj.segment_yaw_derivative(i, kTimes[i], k);
      const double right = traj.segment_yaw_derivative(i + 1, 0.0, k);
      EXPECT_NEAR(left, right, 1e-7 * (1.0 + std::abs(left))) << "yaw join " << i << " d" << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SnapAndJerk, PolynomialOrderTest,
                         ::testing::Values(PolynomialOrder::kMinimumSnap,
                                           PolynomialOrder::kMinimumJerk),
                         [](const ::testing::TestParamInfo<PolynomialOrder>& info) {
                           return std::string(info.param == PolynomialOrder::kMinimumSnap
                                                  ? "MinimumSnap"
                                                  : "MinimumJerk");
                         });

// Independent reference: the equality-constrained QP in the raw coefficients of
// p_i(tau) = sum_j c_ij tau^j (tau in [0, T_i]), solved through its dense KKT system.
struct KktSolution {
  Eigen::VectorXd c;  // all coefficients, segment-major
  Eigen::MatrixXd q;  // cost Hessian: cost = c^T q c
  Eigen::MatrixXd a;  // constraints a c = b
  int n = 0;          // coefficients per segment
};

double falling(int j, int k) {
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= (j - i);
  return k > j ? 0.0 : f;
}

KktSolution kkt_solve(const std::vector<double>& x, const std::vector<double>& times, int r) {
  const int m = static_cast<int>(times.size());
  const int n = 2 * r;
  const Eigen::Index mn = static_cast<Eigen::Index>(m) * n;  // number of coefficients
  KktSolution s;
  s.n = n;
  s.q = Eigen::MatrixXd::Zero(mn, mn);
  for (int i = 0; i < m; ++i) {
    for (int j = r; j < n; ++j) {
      for (int l = r; l < n; ++l) {
        const int e = j + l - 2 * r + 1;
        s.q(i * n + j, i * n + l) = falling(j, r) * falling(l, r) * std::pow(times[i], e) / e;
      }
    }
  }
  // Row of the k-th derivative of segment i at tau.
  auto deriv_row = [&](int i, double tau, int k) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(mn);
    for (int j = k; j < n; ++j) row(i * n + j) = falling(j, k) * std::pow(tau, j - k);
    return row;
  };
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  for (int i = 0; i < m; ++i) {  // positions at both ends of every segment
    rows.push_back(deriv_row(i, 0.0, 0));
    rhs.push_back(x[i]);
    rows.push_back(deriv_row(i, times[i], 0));
    rhs.push_back(x[i + 1]);
  }
  for (int k = 1; k < r; ++k) {  // rest at both ends
    rows.push_back(deriv_row(0, 0.0, k));
    rhs.push_back(0.0);
    rows.push_back(deriv_row(m - 1, times[m - 1], k));
    rhs.push_back(0.0);
  }
  for (int i = 0; i + 1 < m; ++i) {  // continuity of derivatives 1..r-1 at the joins
    for (int k = 1; k < r; ++k) {
      rows.push_back(deriv_row(i, times[i], k) - deriv_row(i + 1, 0.0, k));
      rhs.push_back(0.0);
    }
  }
  const int nc = static_cast<int>(rows.size());
  s.a.resize(nc, mn);
  Eigen::VectorXd b(nc);
  for (int k = 0; k < nc; ++k) {
    s.a.row(k) = rows[k];
    b[k] = rhs[k];
  }
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(mn + nc, mn + nc);
  kkt.topLeftCorner(mn, mn) = 2.0 * s.q;
  kkt.topRightCorner(mn, nc) = s.a.transpose();
  kkt.bottomLeftCorner(nc, mn) = s.a;
  Eigen::VectorXd r_side = Eigen::VectorXd::Zero(mn + nc);
  r_side.tail(nc) = b;
  s.c = kkt.fullPivLu().solve(r_side).head(mn);
  return s;
}

void check_against_kkt(PolynomialOrder order) {
  const int r = order == PolynomialOrder::kMinimumSnap ? 4 : 3;
  const std::vector<double> x = {0.0, 1.0, -0.5, 2.0};
  const std::vector<double> times = {1.0, 1.5, 0.8};
  std::vector<Waypoint> w(4);
  for (int i = 0; i < 4; ++i) w[i].position_m = Vec3(x[i], 0.0, 0.0);
  const PolynomialTrajectory traj(w, times, order);
  const KktSolution ref = kkt_solve(x, times, r);
  const double ref_cost = ref.c.dot(ref.q * ref.c);

  // Same polynomials: every derivative at several points of every segment.
  for (int i = 0; i < 3; ++i) {
    for (double frac : {0.0, 0.3, 0.77, 1.0}) {
      const double tau = frac * times[i];
      for (int k = 0; k < 2 * r; ++k) {
        double expected = 0.0;
        for (int j = k; j < 2 * r; ++j) {
          expected += ref.c(i * ref.n + j) * falling(j, k) * std::pow(tau, j - k);
        }
        EXPECT_NEAR(traj.segment_derivative(i, tau, k).x(), expected, 1e-6)
            << "segment " << i << " tau " << tau << " derivative " << k;
        EXPECT_NEAR(traj.segment_derivative(i, tau, k).y(), 0.0, 1e-12);
      }
    }
  }
  EXPECT_NEAR(traj.cost(), ref_cost, 1e-6 * (1.0 + ref_cost));

  // The cost the trajectory reports is the integral of its r-th derivative squared
  // (Gauss-Legendre, 5 points per segment: exact for these polynomial degrees).
  const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                        0.9061798459386640};
  const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                        0.4786286704993665, 0.2369268850561891};
  double integral = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int g = 0; g < 5; ++g) {
      const double tau = 0.5 * times[i] * (gx[g] + 1.0);
      integral += 0.5 * times[i] * gw[g] * traj.segment_derivative(i, tau, r).squaredNorm();
    }
  }
  EXPECT_NEAR(integral, traj.cost(), 1e-8 * (1.0 + integral));

  // Optimality: no feasible perturbation (null space of the constraints) lowers the cost.
  const Eigen::MatrixXd null_space = ref.a.fullPivLu().kernel();
  ASSERT_GT(null_space.cols(), 0);
  std::mt19937 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd z(null_space.cols());
    for (int k = 0; k < z.size(); ++k) z[k] = normal(rng);
    const double scale = std::pow(10.0, -3.0 + 3.0 * (trial % 4) / 3.0);
    const Eigen::VectorXd delta = scale * null_space * z / z.norm();
    ASSERT_LT((ref.a * delta).norm(), 1e-9);
    const Eigen::VectorXd c = ref.c + delta;
    EXPECT_GE(c.dot(ref.q * c), traj.cost() - 1e-9) << "trial " << trial;
  }
}

TEST(PolynomialTrajectory, MinimumSnapEqualsKktSolutionAndIsOptimal) {
  check_against_kkt(PolynomialOrder::kMinimumSnap);
}

TEST(PolynomialTrajectory, MinimumJerkEqualsKktSolutionAndIsOptimal) {
  check_against_kkt(PolynomialOrder::kMinimumJerk);
}

TEST(PolynomialTrajectory, TwoWaypointsRestToRest) {
  std::vector<Waypoint> w(2);
  w[1].position_m = Vec3(1.0, 0.0, 0.0);
  const PolynomialTrajectory traj(w, {2.0}, PolynomialOrder::kMinimumJerk);
  // The classic minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5.
  for (double s : {0.1, 0.5, 0.8}) {
    EXPECT_NEAR(traj.sample(2.0 * s).position_m.x(),
                10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5), 1e-12);
  }
  EXPECT_NEAR(peak_speed_mps(traj, 2.0), 1.875 / 2.0, 1e-6);  // 15/8 at s = 1/2, over T
}

TEST(PolynomialTrajectory, YawTakesTheShortWayThrough180) {
  std::vector<Waypoint> w(2);
  w[0].yaw_rad = deg(170.0);
  w[1].position_m = Vec3(1.0, 0.0, 0.0);
  w[1].yaw_rad = deg(-170.0);
  const PolynomialTrajectory traj(w, {2.0});
  for (double t = 0.0; t <= 2.0; t += 0.01) {
    const double yaw = traj.sample(t).yaw_rad;
    EXPECT_LE(std::cos(yaw), std::cos(deg(170.0)) + 1e-12) << "t = " << t << " yaw " << yaw;
  }
  EXPECT_NEAR(std::abs(traj.sample(1.0).yaw_rad), kPi, 1e-9);
  EXPECT_GT(traj.sample(1.0).yaw_rate_radps, 0.0);  // 170 -> 190 deg: increasing
  EXPECT_NEAR(traj.sample(5.0).yaw_rad, deg(-170.0), 1e-9);
  test::expect_derivatives_match(traj, 0.0, 2.0, 100);
}

TEST(PolynomialTrajectory, MissingYawIsFreeAndNoYawIsZero) {
  auto w = sample_waypoints();
  w[2].yaw_rad.reset();
  const PolynomialTrajectory free_yaw(w, kTimes);
  EXPECT_NEAR(free_yaw.sample(kTimes[0]).yaw_rad, deg(90.0), 1e-9);
  test::expect_derivatives_match(free_yaw, 0.0, 7.0, 100);
  for (auto& wp : w) wp.yaw_rad.reset();
  const PolynomialTrajectory no_yaw(w, kTimes);
  for (double t : {0.0, 2.0, 6.5}) {
    EXPECT_EQ(no_yaw.sample(t).yaw_rad, 0.0);
    EXPECT_EQ(no_yaw.sample(t).yaw_rate_radps, 0.0);
  }
}

TEST(PolynomialTrajectory, RejectsBadInput) {
  const auto w = sample_waypoints();
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message([&] { PolynomialTrajectory({w[0]}, {}); }),
              HasSubstr("at least 2 waypoints"));
  EXPECT_THAT(message([&] {
                PolynomialTrajectory(w, {1.0, 2.0});
              }),
              HasSubstr("need 4 segment times, got 2"));
  EXPECT_THAT(message([&] {
                PolynomialTrajectory(w, {1.0, 0.0, 1.0, 1.0});
              }),
              HasSubstr("segment_times_s[1]"));
  EXPECT_THAT(message([&] {
                PolynomialTrajectory(w, {1.0, 1.0, -2.0, 1.0});
              }),
              HasSubstr("segment_times_s[2]"));
  EXPECT_THAT(message([&] {
                PolynomialTrajectory(w, {1.0, 1.0, NAN, 1.0});
              }),
              HasSubstr("segment_times_s[2]"));
  auto bad = w;
  bad[3].position_m.y() = INFINITY;
  EXPECT_THAT(message([&] { PolynomialTrajectory(bad, kTimes); }),
              HasSubstr("'waypoints[3].position_m[1]' = inf: must be in [-1000000, 1000000]"));
  bad = w;
  bad[1].yaw_rad = NAN;
  EXPECT_THAT(message([&] { PolynomialTrajectory(bad, kTimes); }),
              HasSubstr("'waypoints[1].yaw_deg' = nan: must be in [-3600, 3600]"));
}

TEST(PolynomialTrajectory, ShortSegmentsStayAccurate) {
  // Very different segment times stress the conditioning of the solve.
  auto w = sample_waypoints();
  const std::vector<double> times = {0.05, 8.0, 0.2, 3.0};
  const PolynomialTrajectory traj(w, times);
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_LT((traj.sample(traj.knot_times_s()[i]).position_m - w[i].position_m).norm(), 1e-8);
  }
  for (int i = 0; i + 1 < traj.segments(); ++i) {
    for (int k = 0; k <= 3; ++k) {
      const Vec3 l = traj.segment_derivative(i, times[i], k);
      const Vec3 r = traj.segment_derivative(i + 1, 0.0, k);
      EXPECT_LT((l - r).norm(), 1e-6 * (1.0 + l.norm())) << "join " << i << " d" << k;
    }
  }
}

TEST(PolynomialTrajectory, TenThousandWaypointsSolveThroughTheBand) {
  // A dense solve needed 12.8 GB here (std::bad_alloc); the band solve needs a few MB. Checked
  // against what any minimum-snap solution must be: through every waypoint, at rest at both
  // ends, and C^3 at every join.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t count = 10000;
  std::vector<Waypoint> w(count);
  std::vector<double> times(count - 1);
  for (std::size_t i = 0; i < count; ++i) {
    w[i].position_m = Vec3(0.5 * static_cast<double>(i), u(rng), 1.5 + 0.5 * u(rng));
    if (i + 1 < count) times[i] = 0.5 + 0.4 * (u(rng) + 1.0);
  }
  const PolynomialTrajectory traj(w, times);
  for (std::size_t i = 0; i < count; i += 97) {
    EXPECT_LT((traj.sample(traj.knot_times_s()[i]).position_m - w[i].position_m).norm(), 1e-8)
        << "waypoint " << i;
  }
  EXPECT_LT(traj.sample(traj.duration_s()).velocity_mps.norm(), 1e-12);
  EXPECT_LT(traj.segment_derivative(0, 0.0, 1).norm(), 1e-9);
  for (int i = 0; i + 1 < traj.segments(); i += 101) {
    for (int k = 0; k <= 3; ++k) {
      const Vec3 l = traj.segment_derivative(i, times[static_cast<std::size_t>(i)], k);
      const Vec3 r = traj.segment_derivative(i + 1, 0.0, k);
      EXPECT_LT((l - r).norm(), 1e-6 * (1.0 + l.norm())) << "join " << i << " d" << k;
    }
  }
  // Beyond the limit: an error naming the key, never an allocation failure.
  std::vector<Waypoint> many(kMaxPolynomialWaypoints + 1);
  try {
    PolynomialTrajectory(many, std::vector<double>(many.size() - 1, 1.0));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'waypoints' has 100001 waypoints: at most 100000"));
  }
}

}  // namespace
}  // namespace mavmpc
