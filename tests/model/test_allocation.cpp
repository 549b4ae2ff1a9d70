// Allocation matrix from the rotor geometry (eq. 2, 3d): rank, signs, round trip.
#include <gtest/gtest.h>

#include <cmath>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/allocation.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {
namespace {

VehicleParams with_layout(FrameLayout layout) {
  VehicleParams v = neo_hexacopter();
  v.layout = layout;
  v.rotors = rotors_for_layout(layout, v.arm_length_m);
  return v;
}

const FrameLayout kLayouts[] = {FrameLayout::kQuadX, FrameLayout::kQuadPlus, FrameLayout::kHexaX,
                                FrameLayout::kHexaPlus};

TEST(Allocation, EveryStandardLayoutHasFullRankAndRoundTrips) {
  for (FrameLayout layout : kLayouts) {
    const VehicleParams v = with_layout(layout);
    const Allocation a(v);
    EXPECT_EQ(a.rotor_count(), static_cast<int>(v.rotors.size()));
    const Eigen::MatrixXd dense = a.matrix();
    Eigen::FullPivLU<Eigen::MatrixXd> lu(dense);
    EXPECT_EQ(lu.rank(), 4) << to_string(layout);
    // A A^+ = I (right inverse).
    const Eigen::Matrix4d aap = a.matrix() * a.inverse();
    EXPECT_LT((aap - Eigen::Matrix4d::Identity()).norm(), 1e-9) << to_string(layout);
    // Wrench -> n^2 -> wrench.
    const Wrench w(33.0, 0.4, -0.3, 0.05);
    const RotorVector n_sq = a.rotor_speed_squared(w);
    EXPECT_LT((a.wrench(n_sq) - w).norm(), 1e-10 * w.norm()) << to_string(layout);
    // Realisable with positive rotor speeds around hover.
    EXPECT_GT(n_sq.minCoeff(), 0.0);
  }
}

TEST(Allocation, ColumnsFollowTheGeometry) {
  const VehicleParams v = with_layout(FrameLayout::kHexaX);
  const Allocation a(v);
  const double kn = v.thrust_constant, km = v.moment_constant_m;
  for (int i = 0; i < a.rotor_count(); ++i) {
    const RotorSpec& r = v.rotors[static_cast<std::size_t>(i)];
    EXPECT_DOUBLE_EQ(a.matrix()(0, i), kn);                             // eq. (2a)
    EXPECT_NEAR(a.matrix()(1, i), kn * r.position_m.y(), 1e-15);        // r x F, x component
    EXPECT_NEAR(a.matrix()(2, i), -kn * r.position_m.x(), 1e-15);       // r x F, y component
    EXPECT_NEAR(a.matrix()(3, i), r.yaw_moment_sign * km * kn, 1e-18);  // eq. (2b)
    // (-1)^(i-1) with i counted from 1.
    EXPECT_EQ(r.yaw_moment_sign, i % 2 == 0 ? 1.0 : -1.0);
  }
}

TEST(Allocation, TorqueSigns) {
  for (FrameLayout layout : kLayouts) {
    const VehicleParams v = with_layout(layout);
    const Allocation a(v);
    for (int i = 0; i < a.rotor_count(); ++i) {
      const Vec3& p = v.rotors[static_cast<std::size_t>(i)].position_m;
      RotorVector n_sq = RotorVector::Zero(a.rotor_count());
      n_sq(i) = 1e5;
      const Wrench w = a.wrench(n_sq);
      // A rotor on +y (left) lifts the left side: positive roll torque about +x.
      if (p.y() > 1e-9) {
        EXPECT_GT(w(1), 0.0);
      } else if (p.y() < -1e-9) {
        EXPECT_LT(w(1), 0.0);
      } else {
        EXPECT_NEAR(w(1), 0.0, 1e-12);
      }
      // A rotor in front (+x) pitches the nose up: negative torque about +y (z up frame).
      if (p.x() > 1e-9) {
        EXPECT_LT(w(2), 0.0);
      } else if (p.x() < -1e-9) {
        EXPECT_GT(w(2), 0.0);
      } else {
        EXPECT_NEAR(w(2), 0.0, 1e-12);
      }
      EXPECT_GT(w(0), 0.0);
    }
    // Inverse: a pure positive roll torque speeds up the left rotors and slows the right ones.
    const RotorVector d = a.rotor_speed_squared(Wrench(0.0, 1.0, 0.0, 0.0));
    for (int i = 0; i < a.rotor_count(); ++i) {
      const double y = v.rotors[static_cast<std::size_t>(i)].position_m.y();
      if (std::abs(y) > 1e-9) {
        EXPECT_EQ(d(i) > 0.0, y > 0.0) << to_string(layout) << " " << i;
      }
    }
    // A pure yaw torque speeds up the rotors with a positive moment sign.
    const RotorVector dy = a.rotor_speed_squared(Wrench(0.0, 0.0, 0.0, 1.0));
    for (int i = 0; i < a.rotor_count(); ++i) {
      EXPECT_EQ(dy(i) > 0.0, v.rotors[static_cast<std::size_t>(i)].yaw_moment_sign > 0.0);
    }
  }
}

TEST(Allocation, HoverSpeedsGiveWeightAndNoTorque) {
  const VehicleParams v = neo_hexacopter();
  const Allocation a(v);
  const RotorVector n_sq = a.hover_rotor_speed_squared(v.hover_thrust_n());
  const Wrench w = a.wrench(n_sq);
  EXPECT_NEAR(w(0), v.mass_kg * kGravity, 1e-12);
  EXPECT_LT(w.tail<3>().norm(), 1e-14);
  EXPECT_NEAR(n_sq(0), v.hover_thrust_n() / (6.0 * v.thrust_constant), 1e-6);
}

TEST(Allocation, RejectsDegenerateGeometry) {
  VehicleParams v = neo_hexacopter();
  for (RotorSpec& r : v.rotors) r.position_m = Vec3(0.3, 0.0, 0.0);  // all rotors on one spot
  EXPECT_THROW(Allocation a(v), ConfigError);
  VehicleParams few = neo_hexacopter();
  few.rotors.resize(3);
  EXPECT_THROW(Allocation a(few), ConfigError);
}

}  // namespace
}  // namespace mavmpc
