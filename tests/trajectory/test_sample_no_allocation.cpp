// sample() runs every control tick: check that no trajectory allocates in it, by counting calls
// to the global operator new while sampling (the replacement covers this test program only).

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

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// GCC's -Wmismatched-new-delete cannot see that these replacements pair malloc with free.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t size) {
  if (g_counting.load()) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;  // NOLINT(cppcoreguidelines-no-malloc)
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }  // NOLINT(cppcoreguidelines-no-malloc)
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);  // NOLINT(cppcoreguidelines-no-malloc)
}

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

  g_allocations = 0;
  g_counting = true;
  double sum = 0.0;
  for (const auto& traj : all) {
    for (double t = -1.0; t < 8.0; t += 0.013) sum += traj->sample(t).position_m.sum();
    traj->sample_horizon(2.0, horizon);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sum));

  // The counter itself works.
  g_counting = true;
  {
    std::vector<double> v(10, 1.0);
    sum += v[3];
  }
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
}

}  // namespace
}  // namespace mavmpc
