// The real-time contract of docs/design.md, checked the same way for every controller and for the
// observer: update() is noexcept, allocates nothing and does no I/O, with normal and with faulty
// inputs (NaN state, NaN reference and force, a stale state behind the watchdog, a reference
// jump of a kilometre), and every command is finite and inside the vehicle limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <utility>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"
#include "support/allocation_counter.hpp"
#include "support/io_counter.hpp"
#include "test_lmpc_util.hpp"

namespace mavmpc {
namespace {

using test::AllocationScope;
using test::IoScope;

static_assert(noexcept(std::declval<Controller&>().update(std::declval<const ControllerInput&>())));
static_assert(
    noexcept(std::declval<PidController&>().update(std::declval<const ControllerInput&>())));
static_assert(noexcept(std::declval<LinearMpc&>().update(std::declval<const ControllerInput&>())));
static_assert(
    noexcept(std::declval<NonlinearMpc&>().update(std::declval<const ControllerInput&>())));
static_assert(
    noexcept(std::declval<StaleStateWatchdog&>().update(std::declval<const ControllerInput&>())));
static_assert(
    noexcept(std::declval<ReferenceGovernor&>().update(std::declval<const ControllerInput&>())));
static_assert(
    noexcept(std::declval<DisturbanceObserver&>().update(std::declval<const VehicleState&>())));
static_assert(noexcept(
    std::declval<DisturbanceObserver&>().set_command(std::declval<const AttitudeCommand&>())));

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The checks must be able to fail: each counter sees what it is meant to see.
TEST(RealtimeContract, CountersSeeAllocationAndIo) {
  {
    AllocationScope scope;
    auto p = std::make_unique<int>(1);
    EXPECT_GE(scope.count(), 1);
  }
  {
    IoScope scope;
    std::FILE* f = std::fopen("/dev/null", "w");  // 1
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "%d", 1);   // 2
    std::fputs("x", f);         // 3
    std::fwrite("x", 1, 1, f);  // 4
    std::fclose(f);
    std::ofstream("/dev/null") << 1 << std::flush;  // opens and writes
    EXPECT_GE(scope.count(), 5);
  }
  IoScope quiet;
  EXPECT_EQ(quiet.count(), 0);
}

// One tick's input, owned together with its reference horizon.
struct Tick {
  ReferenceHorizon horizon;
  ControllerInput input;
};

// Normal ticks, then every kind of bad input, then normal again.
std::vector<Tick> faulty_sequence(int steps, double dt) {
  std::vector<Tick> seq;
  const Vec3 p0(0, 0, 2);
  auto make = [&](double t, const Vec3& ref) {
    Tick k;
    k.horizon = lmpc_test::constant_reference(steps, dt, ref);
    k.input.state.time_s = t;
    k.input.state.position_m = p0;
    k.input.state_age_s = 0.005;
    return k;
  };
  double t = 0.0;
  for (int i = 0; i < 5; ++i, t += 0.01) seq.push_back(make(t, p0 + Vec3(0.5, 0, 0)));
  Tick nan_state = make(t += 0.01, p0);
  nan_state.input.state.position_m.x() = kNan;
  seq.push_back(nan_state);
  Tick nan_quat = make(t += 0.01, p0);
  nan_quat.input.state.attitude.coeffs().setConstant(kNan);
  seq.push_back(nan_quat);
  Tick nan_ref = make(t += 0.01, p0);
  nan_ref.horizon.points.back().position_m.y() = kNan;
  seq.push_back(nan_ref);
  Tick nan_ref_now = make(t += 0.01, p0);
  nan_ref_now.horizon.points.front().velocity_mps.z() = kNan;
  seq.push_back(nan_ref_now);
  Tick nan_force = make(t += 0.01, p0);
  nan_force.input.external_force_n = Vec3(kNan, 0, 0);
  seq.push_back(nan_force);
  Tick inf_force = make(t += 0.01, p0);
  inf_force.input.external_force_n = Vec3(0, 0, std::numeric_limits<double>::infinity());
  seq.push_back(inf_force);
  for (int i = 0; i < 3; ++i) {
    Tick stale = make(t += 0.01, p0);
    stale.input.state_age_s = 1.0 + i;
    seq.push_back(stale);
  }
  Tick stale_nan = make(t += 0.01, p0);
  stale_nan.input.state_age_s = kNan;
  seq.push_back(stale_nan);
  for (int i = 0; i < 5; ++i) seq.push_back(make(t += 0.01, p0 + Vec3(1000, -1000, 500)));
  Tick back_in_time = make(t - 5.0, p0);
  seq.push_back(back_in_time);
  for (int i = 0; i < 5; ++i) seq.push_back(make(t += 0.01, p0));
  return seq;
}

void expect_realtime_contract(Controller& c, const VehicleParams& v) {
  const std::vector<Tick> seq = faulty_sequence(c.horizon_steps(), c.horizon_dt_s());
  // The inputs point at their own horizons; fix the pointers once the vector stays put.
  std::vector<ControllerInput> inputs;
  for (const Tick& k : seq) {
    inputs.push_back(k.input);
    inputs.back().reference = &k.horizon;
  }
  std::vector<ControllerOutput> outputs(inputs.size());
  long allocations = 0;
  long io = 0;
  {
    AllocationScope a;
    IoScope i;
    for (std::size_t k = 0; k < inputs.size(); ++k) outputs[k] = c.update(inputs[k]);
    io = i.count();
    allocations = a.count();
  }
  EXPECT_EQ(allocations, 0) << c.name();
  EXPECT_EQ(io, 0) << c.name();
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    EXPECT_TRUE(within_limits(outputs[k].command, v.limits))
        << c.name() << " tick " << k << " status " << to_string(outputs[k].status);
  }
  EXPECT_EQ(outputs[5].status, ControllerStatus::kInvalidInput) << c.name();  // NaN state
  EXPECT_EQ(outputs[6].status, ControllerStatus::kInvalidInput) << c.name();  // NaN attitude
}

class RealtimeContract : public ::testing::TestWithParam<std::string> {};

std::unique_ptr<Controller> make(const std::string& name, const VehicleParams& v) {
  if (name == "pid") return std::make_unique<PidController>(v, PidSettings{});
  if (name == "lmpc") return std::make_unique<LinearMpc>(v, LinearMpcSettings{});
  if (name == "lmpc_riccati_n80") {
    LinearMpcSettings l;
    l.horizon_steps = 80;
    l.dt_s = 0.025;
    l.qp_method = QpMethod::kRiccati;
    return std::make_unique<LinearMpc>(v, l);
  }
  NonlinearMpcSettings s;
  if (name.find("riccati_n80") != std::string::npos) {
    s.horizon_steps = 80;
    s.dt_s = 0.025;
    s.qp_method = QpMethod::kRiccati;
  }
  if (name == "nmpc_sqp") {
    s.sqp_iterations = 4;
    s.deadline_us = 0.0;  // the deadline path too
  }
  if (name == "nmpc_converge" || name == "nmpc_converge_riccati_n80") {
    s.sqp_iterations = 10;
    s.sqp_converge = true;
  }
  return std::make_unique<NonlinearMpc>(v, s);
}

TEST_P(RealtimeContract, BareController) {
  const VehicleParams v = lmpc_test::test_vehicle();
  auto c = make(GetParam(), v);
  expect_realtime_contract(*c, v);
}

TEST_P(RealtimeContract, BehindTheWatchdog) {
  const VehicleParams v = lmpc_test::test_vehicle();
  StaleStateWatchdog w(make(GetParam(), v), v, StaleStateWatchdogSettings{});
  expect_realtime_contract(w, v);
}

// As make_controller builds them: the watchdog around the reference governor around the
// controller (the 1000 m reference of the sequence makes the governor act).
TEST_P(RealtimeContract, BehindTheGovernorAndTheWatchdog) {
  const VehicleParams v = lmpc_test::test_vehicle();
  StaleStateWatchdog w(
      std::make_unique<ReferenceGovernor>(make(GetParam(), v), v, ReferenceGovernorSettings{}), v,
      StaleStateWatchdogSettings{});
  expect_realtime_contract(w, v);
}

INSTANTIATE_TEST_SUITE_P(AllControllers, RealtimeContract,
                         ::testing::Values("pid", "lmpc", "nmpc", "nmpc_sqp", "nmpc_converge",
                                           "lmpc_riccati_n80", "nmpc_riccati_n80",
                                           "nmpc_converge_riccati_n80"));

TEST(RealtimeContract, Observer) {
  const VehicleParams v = lmpc_test::test_vehicle();
  DisturbanceObserver o(v, DisturbanceObserverSettings{});
  std::vector<VehicleState> msgs;
  for (int i = 0; i < 20; ++i) {
    VehicleState s;
    s.time_s = 0.01 * i;
    s.position_m = Vec3(0, 0, 2);
    msgs.push_back(s);
  }
  msgs[5].position_m.x() = kNan;     // non-finite
  msgs[8].position_m.x() += 1.0;     // outlier
  msgs[10].time_s = msgs[9].time_s;  // out of order
  msgs[15].time_s = 3.0;             // gap: restart
  for (int i = 16; i < 20; ++i) msgs[static_cast<std::size_t>(i)].time_s = 3.0 + 0.01 * (i - 15);
  AttitudeCommand bad;
  bad.thrust_n = kNan;
  long allocations = 0;
  long io = 0;
  std::vector<ObserverStatus> st;
  st.reserve(msgs.size());
  {
    AllocationScope a;
    IoScope i;
    for (std::size_t k = 0; k < msgs.size(); ++k) {
      o.set_command(k == 3 ? bad : AttitudeCommand{0, 0, 0, v.hover_thrust_n()});
      st.push_back(o.update(msgs[k]));
    }
    io = i.count();
    allocations = a.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(io, 0);
  EXPECT_EQ(st[5], ObserverStatus::kRejectedNonFinite);
  EXPECT_EQ(st[8], ObserverStatus::kRejectedOutlier);
  EXPECT_EQ(st[10], ObserverStatus::kRejectedOutOfOrder);
  EXPECT_EQ(st[15], ObserverStatus::kRestartedAfterGap);
  EXPECT_TRUE(o.state().allFinite());
  EXPECT_TRUE(o.external_force_n().allFinite());
}

}  // namespace
}  // namespace mavmpc
