#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"
#include "trajectory_checks.hpp"

namespace mavmpc {
namespace {

using ::testing::HasSubstr;

// The function sampled into the test files, with its analytic derivatives.
Vec3 pos(double t) { return Vec3(std::sin(t), 2.0 * std::cos(0.5 * t), 1.0 + 0.1 * t * t); }
Vec3 vel(double t) { return Vec3(std::cos(t), -std::sin(0.5 * t), 0.2 * t); }
Vec3 acc(double t) { return Vec3(-std::sin(t), -0.5 * std::cos(0.5 * t), 0.2); }
double yaw(double t) { return 1.5 * t; }  // wraps several times over the file
double yaw_rate(double) { return 1.5; }

std::string sine_csv(bool with_derivatives, double dt, double t_end) {
  std::ostringstream s;
  s.precision(17);
  s << (with_derivatives ? "yaw,t,x,y,z,vx,vy,vz,ax,ay,az,yaw_rate\n" : "t,x,y,z,yaw\n");
  for (int k = 0; k * dt <= t_end + 1e-12; ++k) {
    const double t = k * dt;
    const Vec3 p = pos(t), v = vel(t), a = acc(t);
    if (with_derivatives) {
      s << wrap_angle(yaw(t)) << "," << t << "," << p.x() << "," << p.y() << "," << p.z() << ","
        << v.x() << "," << v.y() << "," << v.z() << "," << a.x() << "," << a.y() << "," << a.z()
        << "," << yaw_rate(t) << "\n";
    } else {
      s << t << ", " << p.x() << ", " << p.y() << ", " << p.z() << ", " << wrap_angle(yaw(t))
        << "\n";
    }
  }
  return s.str();
}

std::string write_temp(const std::string& name, const std::string& text) {
  std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void expect_matches_function(const CsvTrajectory& traj, double t0, double t1, double tol_p,
                             double tol_v, double tol_a) {
  for (int i = 0; i < 400; ++i) {  // t1 itself may be the end, where the hold starts
    const double t = t0 + (t1 - t0) * i / 400.0;
    const ReferencePoint p = traj.sample(t);
    EXPECT_LT((p.position_m - pos(t)).norm(), tol_p) << "t = " << t;
    EXPECT_LT((p.velocity_mps - vel(t)).norm(), tol_v) << "t = " << t;
    EXPECT_LT((p.acceleration_mps2 - acc(t)).norm(), tol_a) << "t = " << t;
    EXPECT_NEAR(wrap_angle(p.yaw_rad - yaw(t)), 0.0, tol_p) << "t = " << t;
    EXPECT_NEAR(p.yaw_rate_radps, yaw_rate(t), tol_v) << "t = " << t;
  }
}

TEST(CsvTrajectory, WithoutDerivativesComputesThemFromASpline) {
  const std::string path = write_temp("sine_plain.csv", sine_csv(false, 0.02, 6.0));
  const CsvTrajectory traj(path);
  EXPECT_EQ(traj.rows(), 301u);
  EXPECT_DOUBLE_EQ(traj.duration_s(), 6.0);
  // Cubic spline, h = 0.02: errors O(h^4), O(h^3), O(h^2) (largest near the ends).
  expect_matches_function(traj, 0.0, 6.0, 1e-6, 2e-5, 2e-3);
  expect_matches_function(traj, 0.5, 5.5, 1e-7, 1e-6, 3e-4);
  // The rows themselves are reproduced exactly.
  EXPECT_LT((traj.sample(2.0).position_m - pos(2.0)).norm(), 1e-12);
  test::expect_derivatives_match(traj, 0.0, 6.0, 300, 1e-5);
  test::expect_holds_after_end(traj);
  test::expect_start_before_zero(traj);
}

TEST(CsvTrajectory, WithDerivativeColumnsUsesThem) {
  const CsvTrajectory traj = CsvTrajectory::from_text(sine_csv(true, 0.1, 6.0), "sine_full.csv");
  // Quintic Hermite with exact derivatives, h = 0.1: errors O(h^6), O(h^5), O(h^4).
  expect_matches_function(traj, 0.0, 6.0, 1e-8, 1e-6, 5e-5);
  EXPECT_LT((traj.sample(3.0).velocity_mps - vel(3.0)).norm(), 1e-12);
  EXPECT_LT((traj.sample(3.0).acceleration_mps2 - acc(3.0)).norm(), 1e-12);
  test::expect_derivatives_match(traj, 0.0, 6.0, 300, 1e-5);
  test::expect_holds_after_end(traj);
}

TEST(CsvTrajectory, VelocityColumnsOnly) {
  std::ostringstream s;
  s.precision(17);
  s << "t,x,y,z,vx,vy,vz\n";
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.1 * k;
    s << t << "," << pos(t).x() << "," << pos(t).y() << "," << pos(t).z() << "," << vel(t).x()
      << "," << vel(t).y() << "," << vel(t).z() << "\n";
  }
  const CsvTrajectory traj = CsvTrajectory::from_text(s.str(), "vel.csv");
  for (double t : {0.55, 2.0, 4.33}) {
    EXPECT_LT((traj.sample(t).velocity_mps - vel(t)).norm(), 1e-5);
    EXPECT_LT((traj.sample(t).acceleration_mps2 - acc(t)).norm(), 1e-3);  // spline of v
  }
  test::expect_derivatives_match(traj, 0.0, 6.0, 200, 1e-5);
}

TEST(CsvTrajectory, FewRowsAndShippedFile) {
  const CsvTrajectory two = CsvTrajectory::from_text("t,x,y,z\n1,0,0,0\n3,2,4,6\n", "two.csv");
  EXPECT_LT((two.sample(2.0).position_m - Vec3(1.0, 2.0, 3.0)).norm(), 1e-12);
  EXPECT_LT((two.sample(2.0).velocity_mps - Vec3(1.0, 2.0, 3.0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(two.start_time_s(), 1.0);
  EXPECT_EQ(two.sample(0.5).position_m, Vec3::Zero());  // before the first row: held at rest
  EXPECT_EQ(two.sample(0.5).velocity_mps, Vec3::Zero());
  const CsvTrajectory three =
      CsvTrajectory::from_text("t,x,y,z\n0,0,0,0\n1,1,0,0\n2,4,0,0\n", "three.csv");
  EXPECT_NEAR(three.sample(1.5).position_m.x(), 2.25, 1e-12);  // the parabola x = t^2
  EXPECT_NEAR(three.sample(1.5).acceleration_mps2.x(), 2.0, 1e-12);
  const CsvTrajectory line(std::string(MAVMPC_SOURCE_DIR) + "/tests/data/trajectory/line.csv");
  EXPECT_NEAR(line.sample(1.5).position_m.x(), 1.5, 1e-12);
  EXPECT_NEAR(line.sample(1.5).velocity_mps.x(), 1.0, 1e-12);
  EXPECT_NEAR(line.sample(1.5).yaw_rad, kPi / 2.0, 1e-12);
}

TEST(CsvTrajectory, YawUnwrappedAcrossPi) {
  const CsvTrajectory traj =
      CsvTrajectory::from_text("t,x,y,z,yaw\n0,0,0,0,3.0\n1,0,0,0,-3.0\n2,0,0,0,-2.9\n", "yaw.csv");
  for (double t = 0.0; t <= 1.0; t += 0.05) {
    EXPECT_GT(std::abs(traj.sample(t).yaw_rad), 2.9) << "t = " << t;  // through pi, not 0
  }
  EXPECT_GT(traj.sample(0.5).yaw_rate_radps, 0.0);
  // A wrap across pi between rows that are close the short way stays accepted.
  EXPECT_NO_THROW(CsvTrajectory::from_text("t,x,y,z,yaw\n0,0,0,0,3.1\n1,0,0,0,-0.9\n", "wrap.csv"));
}

std::string error_of(const std::string& name, const std::string& text) {
  const std::string path = write_temp(name, text);
  try {
    CsvTrajectory traj(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CsvTrajectory, BadFilesNameFileAndLine) {
  struct Case {
    const char* name;
    const char* text;
    const char* where;
    const char* what;
  };
  const Case cases[] = {
      {"bad_cell.csv", "t,x,y,z\n0,0,0,0\n1,abc,0,0\n", "bad_cell.csv:3:", "'abc' is not a number"},
      {"partial_cell.csv", "t,x,y,z\n0,0,0,0\n1,2.5m,0,0\n", "partial_cell.csv:3:", "not a number"},
      {"empty_cell.csv", "t,x,y,z\n0,0,0,0\n1,,0,0\n", "empty_cell.csv:3:", "not a number"},
      {"cells.csv", "t,x,y,z\n0,0,0,0\n1,0,0,0\n2,0,0\n", "cells.csv:4:", "3 cells, header has 4"},
      {"extra.csv", "t,x,y,z\n0,0,0,0,9\n1,0,0,0\n", "extra.csv:2:", "5 cells"},
      {"time.csv", "t,x,y,z\n0,0,0,0\n1,0,0,0\n1,0,0,0\n", "time.csv:4:", "does not increase"},
      {"back.csv", "t,x,y,z\n0,0,0,0\n2,0,0,0\n\n1,0,0,0\n", "back.csv:5:", "does not increase"},
      {"nan.csv", "t,x,y,z\n0,0,0,0\n1,0,nan,0\n", "nan.csv:3:", "not finite"},
      {"inf.csv", "t,x,y,z\n0,0,0,0\n1,0,0,inf\n", "inf.csv:3:", "not finite"},
      {"one_row.csv", "t,x,y,z\n0,0,0,0\n", "one_row.csv:2:", "need at least 2"},
      {"no_rows.csv", "t,x,y,z\n", "no_rows.csv:1:", "need at least 2"},
      {"empty.csv", "", "empty.csv:1:", "no header"},
      {"missing.csv", "# comment\nt,x,y\n0,0,0\n1,0,0\n",
       "missing.csv:2:", "missing required column 'z'"},
      {"unknown.csv", "t,x,y,z,vq\n0,0,0,0,0\n1,0,0,0,0\n",
       "unknown.csv:1:", "unknown column 'vq'"},
      {"duplicate.csv", "t,x,y,z,x\n0,0,0,0,0\n1,0,0,0,0\n",
       "duplicate.csv:1:", "duplicate column 'x'"},
      // 200 deg apart (3.49 rad): -160 deg the short way or +200 the long way?
      {"yaw_ambiguous.csv", "t,x,y,z,yaw\n0,0,0,0,0\n1,0,0,0,0.5\n2,0,0,0,3.990658503988659\n",
       "yaw_ambiguous.csv:4:",
       "yaw changes by -160 deg from the previous row the short way (200 deg"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.name, c.text);
    EXPECT_THAT(msg, HasSubstr(c.where)) << c.name;
    EXPECT_THAT(msg, HasSubstr(c.what)) << c.name;
  }
  try {
    CsvTrajectory traj(::testing::TempDir() + "/does_not_exist.csv");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("does_not_exist.csv"));
  }
}

}  // namespace
}  // namespace mavmpc
