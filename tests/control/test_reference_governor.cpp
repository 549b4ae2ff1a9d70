// The reference governor: a far reference becomes a near one, an infeasible one a position hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/core/config_error.hpp"
#include "support/allocation_counter.hpp"
#include "test_lmpc_util.hpp"

namespace mavmpc {
namespace {

// Records the reference the governor hands on.
class RecordingController final : public Controller {
 public:
  explicit RecordingController(int steps) : seen(steps, 0.1) {}
  ReferenceHorizon seen;
  const ReferenceHorizon* seen_pointer = nullptr;
  ControllerStatus status = ControllerStatus::kOk;
  int resets = 0;
  std::string name() const override { return "recording"; }
  int horizon_steps() const override { return seen.steps(); }
  double horizon_dt_s() const override { return 0.1; }
  ControllerOutput update(const ControllerInput& in) noexcept override {
    seen_pointer = in.reference;
    if (in.reference != nullptr && in.reference->points.size() == seen.points.size()) {
      for (std::size_t k = 0; k < seen.points.size(); ++k) seen.points[k] = in.reference->points[k];
    }
    ControllerOutput out;
    out.status = status;
    return out;
  }
  void reset() noexcept override { ++resets; }
};

struct Governed {
  RecordingController* inner;
  std::unique_ptr<ReferenceGovernor> governor;
};

Governed make(const ReferenceGovernorSettings& s = {}, int steps = 4) {
  auto inner = std::make_unique<RecordingController>(steps);
  RecordingController* raw = inner.get();
  return {raw, std::make_unique<ReferenceGovernor>(std::move(inner), neo_hexacopter(), s)};
}

ControllerInput at(const Vec3& p, const ReferenceHorizon* ref) {
  ControllerInput in;
  in.state.position_m = p;
  in.reference = ref;
  return in;
}

// A moving reference: constant velocity and acceleration along x.
ReferenceHorizon moving(int steps, const Vec3& p0, const Vec3& v, const Vec3& a) {
  ReferenceHorizon r(steps, 0.1);
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.1 * k;
    auto& q = r.points[static_cast<std::size_t>(k)];
    q.time_s = t;
    q.position_m = p0 + v * t + 0.5 * a * t * t;
    q.velocity_mps = v + a * t;
    q.acceleration_mps2 = a;
  }
  return r;
}

TEST(ReferenceGovernor, PassesAReachableReferenceThroughUntouched) {
  Governed g = make();
  const ReferenceHorizon ref = moving(4, Vec3(1, 0, 2), Vec3(2, 0, 0), Vec3(3, 0, 0));
  const ControllerOutput out = g.governor->update(at(Vec3(0, 0, 2), &ref));
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_EQ(g.inner->seen_pointer, &ref);  // the very same horizon, not a copy
  EXPECT_FALSE(g.governor->holding());
}

TEST(ReferenceGovernor, MovesAFarReferenceToTheLimitKeepingItsShape) {
  ReferenceGovernorSettings s;
  s.max_position_error_m = 3.0;
  Governed g = make(s);
  const ReferenceHorizon ref = moving(4, Vec3(20, 0, 2), Vec3(1, 0, 0), Vec3::Zero());
  const ControllerOutput out = g.governor->update(at(Vec3(0, 0, 2), &ref));
  EXPECT_EQ(out.status, ControllerStatus::kReferenceLimited);
  ASSERT_NE(g.inner->seen_pointer, &ref);
  const auto& seen = g.inner->seen.points;
  EXPECT_NEAR((seen[0].position_m - Vec3(3, 0, 2)).norm(), 0.0, 1e-12);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    // Shifted by the same 17 m: velocities and spacing kept.
    EXPECT_NEAR((ref.points[k].position_m - seen[k].position_m - Vec3(17, 0, 0)).norm(), 0.0,
                1e-12);
    EXPECT_EQ(seen[k].velocity_mps, ref.points[k].velocity_mps);
  }
  // Diagonal: the point lands on the sphere along the error.
  const ReferenceHorizon diag = moving(4, Vec3(10, -10, 12), Vec3::Zero(), Vec3::Zero());
  g.governor->update(at(Vec3(0, 0, 2), &diag));
  const Vec3 e = g.inner->seen.points[0].position_m - Vec3(0, 0, 2);
  EXPECT_NEAR(e.norm(), 3.0, 1e-12);
  EXPECT_NEAR(e.normalized().dot(Vec3(10, -10, 10).normalized()), 1.0, 1e-12);
}

TEST(ReferenceGovernor, AShiftThatNoiseMakesIsNotALimitation) {
  // A 3 m set point seen through odometry 4 mm off: moved back to the limit, but not reported
  // as a limited reference (the run would read as "could not follow").
  ReferenceGovernorSettings s;
  s.max_position_error_m = 3.0;
  Governed g = make(s);
  const ReferenceHorizon ref = moving(4, Vec3(3, 0, 1), Vec3::Zero(), Vec3::Zero());
  const ControllerOutput noisy = g.governor->update(at(Vec3(-0.004, 0, 1), &ref));
  EXPECT_EQ(noisy.status, ControllerStatus::kOk);
  EXPECT_NEAR((g.inner->seen.points[0].position_m - Vec3(2.996, 0, 1)).norm(), 0.0, 1e-12);
  // Beyond the tolerance it is a limitation.
  const ControllerOutput far = g.governor->update(at(Vec3(-0.2, 0, 1), &ref));
  EXPECT_EQ(far.status, ControllerStatus::kReferenceLimited);
}

TEST(ReferenceGovernor, HoldsWhereAnInfeasibleReferenceWasFirstSeen) {
  Governed g = make();  // NEO: T_max / m = 11.8 m/s^2, the limit 1.5 x that
  const ReferenceHorizon fine = moving(4, Vec3(0, 0, 2), Vec3::Zero(), Vec3(4, 0, 0));
  ReferenceHorizon wild = moving(4, Vec3(0.5, 0, 2), Vec3(1, 0, 0), Vec3::Zero());
  wild.points.back().acceleration_mps2 = Vec3(48, 0, 0);  // one point beyond is enough
  wild.points.front().yaw_rad = 0.7;

  EXPECT_EQ(g.governor->update(at(Vec3(0, 0, 2), &fine)).status, ControllerStatus::kOk);
  EXPECT_EQ(g.governor->update(at(Vec3(0.2, 0.1, 2), &wild)).status,
            ControllerStatus::kReferenceLimited);
  EXPECT_TRUE(g.governor->holding());
  // Later ticks keep the first hold point even as the vehicle drifts.
  g.governor->update(at(Vec3(0.4, 0.0, 2.1), &wild));
  for (const ReferencePoint& q : g.inner->seen.points) {
    EXPECT_EQ(q.position_m, Vec3(0.2, 0.1, 2));
    EXPECT_EQ(q.velocity_mps, Vec3::Zero());
    EXPECT_EQ(q.acceleration_mps2, Vec3::Zero());
    EXPECT_EQ(q.yaw_rad, 0.7);
  }
  // A feasible horizon releases the hold.
  EXPECT_EQ(g.governor->update(at(Vec3(0.4, 0, 2), &fine)).status, ControllerStatus::kOk);
  EXPECT_FALSE(g.governor->holding());
  EXPECT_EQ(g.inner->seen_pointer, &fine);
}

TEST(ReferenceGovernor, TheExternalForceCountsInTheThrustDemand) {
  // 11 m/s^2 lateral alone is within 1.5 T_max / m (17.7 m/s^2); against a 30 N push from the
  // other side (8.8 m/s^2 more on the NEO) it is not.
  Governed g = make();
  const ReferenceHorizon ref = moving(4, Vec3(0, 0, 2), Vec3::Zero(), Vec3(11, 0, 0));
  ControllerInput in = at(Vec3(0, 0, 2), &ref);
  EXPECT_EQ(g.governor->update(in).status, ControllerStatus::kOk);
  in.external_force_n = Vec3(-30, 0, 0);
  EXPECT_EQ(g.governor->update(in).status, ControllerStatus::kReferenceLimited);
}

TEST(ReferenceGovernor, LeavesOtherStatusesAndBadInputToTheController) {
  Governed g = make();
  g.inner->status = ControllerStatus::kDeadline;
  const ReferenceHorizon far = moving(4, Vec3(50, 0, 2), Vec3::Zero(), Vec3::Zero());
  EXPECT_EQ(g.governor->update(at(Vec3(0, 0, 2), &far)).status, ControllerStatus::kDeadline);
  g.inner->status = ControllerStatus::kOk;
  // NaN reference, NaN state, another horizon length, no reference: passed through as given.
  ReferenceHorizon nan_ref = far;
  nan_ref.points[2].position_m.x() = std::numeric_limits<double>::quiet_NaN();
  g.governor->update(at(Vec3(0, 0, 2), &nan_ref));
  EXPECT_EQ(g.inner->seen_pointer, &nan_ref);
  g.governor->update(at(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 2), &far));
  EXPECT_EQ(g.inner->seen_pointer, &far);
  const ReferenceHorizon longer = moving(6, Vec3(50, 0, 2), Vec3::Zero(), Vec3::Zero());
  g.governor->update(at(Vec3(0, 0, 2), &longer));
  EXPECT_EQ(g.inner->seen_pointer, &longer);
  g.governor->update(at(Vec3(0, 0, 2), nullptr));
  EXPECT_EQ(g.inner->seen_pointer, nullptr);
  // Disabled: nothing is governed.
  ReferenceGovernorSettings off;
  off.enabled = false;
  Governed h = make(off);
  EXPECT_EQ(h.governor->update(at(Vec3(0, 0, 2), &far)).status, ControllerStatus::kOk);
  EXPECT_EQ(h.inner->seen_pointer, &far);
  h.governor->reset();
  EXPECT_EQ(h.inner->resets, 1);
}

TEST(ReferenceGovernor, RejectsBadSettingsNamingTheField) {
  ReferenceGovernorSettings s;
  s.max_position_error_m = 0.0;
  try {
    make(s);
    FAIL() << "accepted max_position_error_m = 0";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_position_error_m"), std::string::npos) << e.what();
  }
  s = ReferenceGovernorSettings{};
  s.infeasible_thrust_ratio = 0.5;
  EXPECT_THROW(make(s), ConfigError);
  EXPECT_THROW(ReferenceGovernor(nullptr, neo_hexacopter(), ReferenceGovernorSettings{}),
               ConfigError);
}

TEST(ReferenceGovernor, GovernsARealMpcWithoutAllocating) {
  const VehicleParams v = neo_hexacopter();
  ReferenceGovernor g(std::make_unique<LinearMpc>(v, LinearMpcSettings{}), v,
                      ReferenceGovernorSettings{});
  const ReferenceHorizon far =
      lmpc_test::constant_reference(g.horizon_steps(), g.horizon_dt_s(), Vec3(20, 0, 2));
  ReferenceHorizon wild = far;
  for (auto& q : wild.points) q.acceleration_mps2 = Vec3(0, 40, 0);
  ControllerInput in = at(Vec3(0, 0, 2), &far);
  g.update(in);  // warm up
  long allocations = 0;
  ControllerOutput a, b;
  {
    test::AllocationScope scope;
    a = g.update(in);
    in.reference = &wild;
    b = g.update(in);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(a.status, ControllerStatus::kReferenceLimited);
  EXPECT_EQ(b.status, ControllerStatus::kReferenceLimited);
  // The MPC tracks the 3 m set point: its command and plan are those of an MPC given that set
  // point (the QP is strictly convex: warm starts do not change its solution).
  in.reference = &far;
  a = g.update(in);
  LinearMpc direct(v, LinearMpcSettings{});
  const ReferenceHorizon near =
      lmpc_test::constant_reference(g.horizon_steps(), g.horizon_dt_s(), Vec3(3, 0, 2));
  direct.update(at(Vec3(0, 0, 2), &near));
  const ControllerOutput d = direct.update(at(Vec3(0, 0, 2), &near));
  EXPECT_NEAR(a.command.pitch_rad, d.command.pitch_rad, 1e-12);
  EXPECT_NEAR(a.command.thrust_n, d.command.thrust_n, 1e-9);
  const auto& governed_plan = static_cast<const LinearMpc&>(g.inner()).planned_inputs();
  EXPECT_LT((governed_plan - direct.planned_inputs()).cwiseAbs().maxCoeff(), 1e-9);
  LinearMpc raw(v, LinearMpcSettings{});  // the 20 m set point itself plans a longer saturation
  raw.update(at(Vec3(0, 0, 2), &far));
  raw.update(at(Vec3(0, 0, 2), &far));
  EXPECT_GT((governed_plan - raw.planned_inputs()).cwiseAbs().maxCoeff(), 0.05);
}

}  // namespace
}  // namespace mavmpc
