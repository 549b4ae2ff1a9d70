// No heap allocation in NonlinearMpc::prepare(), feedback() or update() after construction.
// The global operator new is replaced and the C allocation functions are interposed (Eigen's
// aligned allocator calls malloc/posix_memalign directly, bypassing operator new); both count
// while the scope flag is set. This file makes the counters process-wide for the nmpc test
// program, which is why they are test-only globals.

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/sim/attitude_loop_plant.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "nmpc_test_util.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
void* counted_new(std::size_t size) {
  note_allocation();
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_aligned_new(std::size_t size, std::align_val_t al) {
  note_allocation();
  void* p = __libc_memalign(static_cast<std::size_t>(al), size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, std::align_val_t al) { return counted_aligned_new(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) {
  return counted_aligned_new(size, al);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

extern "C" {
void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note_allocation();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace mavmpc {
namespace {

class AllocationScope {
 public:
  AllocationScope() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationScope() { g_counting = false; }
  long count() {
    g_counting = false;
    return g_allocations.load();
  }
};

TEST(NmpcNoAllocation, CounterSeesAllocations) {
  long n_new = 0, n_eigen = 0;
  {
    AllocationScope scope;
    auto* p = new std::vector<int>(100);
    (*p)[3] = 1;
    delete p;
    n_new = scope.count();
  }
  {
    AllocationScope scope;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(50, 50);
    m(1, 1) = 1.0;
    n_eigen = scope.count();
  }
  EXPECT_GE(n_new, 2);
  EXPECT_GE(n_eigen, 1);
}

void run_without_allocation(IntegratorType type, int sqp_iterations) {
  const VehicleParams v = nmpc_test::test_vehicle();
  NonlinearMpcSettings s;
  s.integrator = type;
  s.sqp_iterations = sqp_iterations;
  s.r_delta_command = Vec3(0.2, 0.2, 0.01);
  NonlinearMpc c(v, s);
  AttitudeLoopPlant plant(v);
  CircleSettings cs;
  cs.radius_m = 2.0;
  cs.speed_mps = 3.0;
  cs.ramp_time_s = 1.0;
  const CircleTrajectory circle(cs);
  ReferenceHorizon ref(s.horizon_steps, s.dt_s);
  ReferenceHorizon bad(s.horizon_steps, s.dt_s);
  ControllerInput in;
  in.reference = &ref;
  in.external_force_n = Vec3(1.0, -0.5, 0.3);
  std::vector<ControllerStatus> statuses;
  statuses.reserve(400);
  long count = 0;
  {
    AllocationScope scope;
    for (int i = 0; i < 300; ++i) {
      in.state = plant.state();
      circle.sample_horizon(in.state.time_s, ref);
      const ControllerOutput out = c.update(in);
      statuses.push_back(out.status);
      plant.set_command(out.command);
      plant.advance(0.01);
    }
    c.prepare(0.01);
    statuses.push_back(c.feedback(in).status);
    c.reset();
    statuses.push_back(c.update(in).status);  // cold start after reset
    bad = ref;
    bad.points[3].position_m.x() = std::numeric_limits<double>::quiet_NaN();
    in.reference = &bad;
    statuses.push_back(c.update(in).status);  // invalid input
    in.reference = &ref;
    c.force_qp_failure_for_testing(true);
    statuses.push_back(c.update(in).status);  // solver failure fallback
    c.force_qp_failure_for_testing(false);
    statuses.push_back(c.update(in).status);
    count = scope.count();
  }
  EXPECT_EQ(count, 0);
  const std::size_t n = statuses.size();
  ASSERT_EQ(n, 305u);
  for (std::size_t i = 0; i < 302; ++i) EXPECT_EQ(statuses[i], ControllerStatus::kOk) << i;
  EXPECT_EQ(statuses[302], ControllerStatus::kInvalidInput);
  EXPECT_EQ(statuses[303], ControllerStatus::kSolverFailed);
  EXPECT_EQ(statuses[304], ControllerStatus::kOk);
}

TEST(NmpcNoAllocation, RtiWithRk4) { run_without_allocation(IntegratorType::kRk4, 1); }
TEST(NmpcNoAllocation, SqpWithGaussLegendre) {
  run_without_allocation(IntegratorType::kGaussLegendre4, 3);
}

}  // namespace
}  // namespace mavmpc
