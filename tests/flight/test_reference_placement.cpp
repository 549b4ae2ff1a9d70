// Where `fly` puts the reference (flight/reference_placement.hpp): moved to start where the
// vehicle is, or kept and refused when the vehicle is too far from its start; a step's set
// points move with it.
#include <gtest/gtest.h>

#include <memory>

#include "mavmpc/flight/reference_placement.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"

namespace mavmpc {
namespace {

TEST(ReferencePlacement, RelativeToTheStartMovesTheReferenceToTheVehicle) {
  const ReferencePlacement p = place_reference(Vec3(3.0, -1.0, 1.5), Vec3(0, 0, 1), true, 0.5);
  EXPECT_FALSE(p.refused);
  EXPECT_TRUE(p.offset_m.isApprox(Vec3(3.0, -1.0, 0.5)));
  EXPECT_EQ(p.text, "reference starts where the vehicle is: moved by (3.00, -1.00, 0.50) m");
}

TEST(ReferencePlacement, AnAbsoluteReferenceIsKeptWithinTheDistanceAndRefusedBeyondIt) {
  const ReferencePlacement near = place_reference(Vec3(0.3, 0.0, 1.0), Vec3(0, 0, 1), false, 0.5);
  EXPECT_FALSE(near.refused);
  EXPECT_TRUE(near.offset_m.isZero());
  const ReferencePlacement far = place_reference(Vec3(3.0, -1.0, 1.5), Vec3(0, 0, 1), false, 0.5);
  EXPECT_TRUE(far.refused);
  EXPECT_TRUE(far.offset_m.isZero());
  EXPECT_EQ(far.text,
            "the vehicle is 3.20 m from the reference's start (0.00, 0.00, 1.00) m (at 3.00, "
            "-1.00, 1.50) m, more than --max-start-distance 0.50 m: fly with --reference start, "
            "or move the vehicle");
}

TEST(ReferencePlacement, ShiftingMovesTheTrajectoryAndTheStepsSetPoints) {
  FlightPlan plan;
  plan.trajectory = std::make_shared<StepTrajectory>(Vec3(0, 0, 1), 0.0, Vec3(2, 0, 0), 1.0);
  plan.step = StepSpec{0, 1.0, 0.0, 2.0};
  shift_reference(&plan, Vec3(1.0, 2.0, 0.5));
  EXPECT_TRUE(plan.trajectory->sample(0.0).position_m.isApprox(Vec3(1.0, 2.0, 1.5)));
  EXPECT_TRUE(plan.trajectory->sample(5.0).position_m.isApprox(Vec3(3.0, 2.0, 1.5)));
  EXPECT_DOUBLE_EQ(plan.step->from_m, 1.0);
  EXPECT_DOUBLE_EQ(plan.step->to_m, 3.0);
}

}  // namespace
}  // namespace mavmpc
