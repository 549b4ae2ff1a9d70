// sample() runs every control tick: check that no trajectory allocates in it, by counting calls
// to the allocator while sampling (tests/support/allocation_counter).

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"
#include "mavmpc/trajectory/hover_trajectory.hpp"
#include "mavmpc/trajectory/lemniscate_trajectory.hpp"
#include "mavmpc/trajectory/polynomial_trajectory.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"
#include "support/allocation_counter.hpp"

namespace mavmpc {
namespace {

TEST(TrajectorySample, DoesNotAllocate) {
  std::vector<std::unique_ptr<Trajectory>> all;
  all.push_back(std::make_unique<HoverTrajectory>(Vec3(0, 0, 1), 0.3));
  all.push_back(std::make_unique<StepTrajectory>(Vec3(0, 0, 1), 0.0, Vec3(1, 0, 0), 1.0));
  CircleSettings c;
  c.ramp_time_s = 1.0;
  c.duration_s = 5.0;
  c.yaw_mode = YawMode::kTangent;
  all.push_back(std::make_unique<CircleTrajectory>(c));
  LemniscateSettings l;
  l.shape = LemniscateShape::kBernoulli;
  l.yaw_mode = YawMode::kTangent;
  all.push_back(std::make_unique<LemniscateTrajectory>(l));
  all.push_back(std::make_unique<CsvTrajectory>(CsvTrajectory::from_text(
      "t,x,y,z,yaw\n0,0,0,0,0\n1,1,0,0,1\n2,0,1,0,3\n3,0,0,1,-3\n", "inline.csv")));
  std::vector<Waypoint> w(3);
  w[1].position_m = Vec3(1, 2, 3);
  w[2].position_m = Vec3(-1, 0, 1);
  w[1].yaw_rad = 1.0;
  all.push_back(std::make_unique<PolynomialTrajectory>(w, std::vector<double>{1.0, 2.0}));
  ReferenceHorizon horizon(20, 0.1);

  double sum = 0.0;
  test::AllocationScope scope;
  for (const auto& traj : all) {
    for (double t = -1.0; t < 8.0; t += 0.013) sum += traj->sample(t).position_m.sum();
    traj->sample_horizon(2.0, horizon);
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));

  // The counter itself works.
  test::AllocationScope check;
  {
    std::vector<double> v(10, 1.0);
    sum += v[3];
  }
  EXPECT_GT(check.count(), 0);
}

}  // namespace
}  // namespace mavmpc
