#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/yaml_map.hpp"
#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"
#include "mavmpc/trajectory/hover_trajectory.hpp"
#include "mavmpc/trajectory/lemniscate_trajectory.hpp"
#include "mavmpc/trajectory/polynomial_trajectory.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"
#include "trajectory/trajectory_yaml.hpp"

namespace mavmpc {
namespace {

using ::testing::HasSubstr;

const std::string kDataDir = std::string(MAVMPC_SOURCE_DIR) + "/tests/data/trajectory";

std::unique_ptr<Trajectory> load(const std::string& yaml) {
  return trajectory_from_yaml(detail::YamlMap::parse(yaml, "scenario.yaml"), kDataDir);
}

std::string error_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

double deg(double d) { return d * kPi / 180.0; }

TEST(TrajectoryYaml, Hover) {
  const auto t = load("type: hover\nposition_m: [1, 2, 3]\nyaw_deg: 90\n");
  ASSERT_NE(dynamic_cast<HoverTrajectory*>(t.get()), nullptr);
  EXPECT_EQ(t->sample(5.0).position_m, Vec3(1, 2, 3));
  EXPECT_NEAR(t->sample(5.0).yaw_rad, deg(90), 1e-12);
}

TEST(TrajectoryYaml, Step) {
  const auto t = load(
      "type: step\nposition_m: [0, 0, 1]\namplitude_m: [1, 0, 0]\nstep_time_s: 1.5\n"
      "yaw_deg: 10\nyaw_step_deg: 20\n");
  ASSERT_NE(dynamic_cast<StepTrajectory*>(t.get()), nullptr);
  EXPECT_EQ(t->sample(1.0).position_m, Vec3(0, 0, 1));
  EXPECT_EQ(t->sample(1.5).position_m, Vec3(1, 0, 1));
  EXPECT_NEAR(t->sample(2.0).yaw_rad, deg(30), 1e-12);
}

TEST(TrajectoryYaml, Circle) {
  const auto t = load(
      "type: circle\ncenter_m: [0, 0, 2]\nradius_m: 2\nspeed_mps: 1\nramp_time_s: 2\n"
      "duration_s: 30\nstart_angle_deg: 90\ndirection: cw\nyaw_mode: tangent\n");
  const auto* c = dynamic_cast<CircleTrajectory*>(t.get());
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->settings().clockwise);
  EXPECT_EQ(c->settings().yaw_mode, YawMode::kTangent);
  EXPECT_NEAR(c->settings().start_angle_rad, deg(90), 1e-12);
  EXPECT_DOUBLE_EQ(t->duration_s(), 30.0);
  EXPECT_LT((t->sample(0.0).position_m - Vec3(0, 2, 2)).norm(), 1e-12);
  const auto fixed = load("type: circle\ncenter_m: [0, 0, 2]\nradius_m: 2\nspeed_mps: 1\n");
  EXPECT_TRUE(std::isinf(fixed->duration_s()));
}

TEST(TrajectoryYaml, Lemniscate) {
  const auto t = load(
      "type: lemniscate\nshape: bernoulli\ncenter_m: [0, 0, 1]\nsize_m: 2\nspeed_mps: 1.5\n"
      "yaw_mode: fixed\nyaw_deg: 45\n");
  const auto* l = dynamic_cast<LemniscateTrajectory*>(t.get());
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->settings().shape, LemniscateShape::kBernoulli);
  EXPECT_DOUBLE_EQ(l->settings().size_m, 2.0);
  EXPECT_NEAR(t->sample(3.0).yaw_rad, deg(45), 1e-12);
}

TEST(TrajectoryYaml, CsvRelativeToBaseDir) {
  const auto t = load("type: csv\nfile: line.csv\n");
  ASSERT_NE(dynamic_cast<CsvTrajectory*>(t.get()), nullptr);
  EXPECT_NEAR(t->sample(2.5).position_m.x(), 2.5, 1e-12);
  EXPECT_THAT(error_of("type: csv\nfile: nope.csv\n"), HasSubstr("nope.csv"));
}

TEST(TrajectoryYaml, Polynomial) {
  const auto t = load(
      "type: polynomial\norder: jerk\nsegment_times_s: [2, 3]\nwaypoints:\n"
      "  - {position_m: [0, 0, 1], yaw_deg: 170}\n"
      "  - {position_m: [1, 1, 1]}\n"
      "  - {position_m: [2, 0, 1.5], yaw_deg: -170}\n");
  const auto* p = dynamic_cast<PolynomialTrajectory*>(t.get());
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->order(), PolynomialOrder::kMinimumJerk);
  EXPECT_DOUBLE_EQ(t->duration_s(), 5.0);
  EXPECT_LT((t->sample(2.0).position_m - Vec3(1, 1, 1)).norm(), 1e-9);
  EXPECT_NEAR(t->sample(5.0).yaw_rad, deg(-170), 1e-9);
  const auto snap = load(
      "type: polynomial\nsegment_times_s: [2]\nwaypoints:\n"
      "  - {position_m: [0, 0, 1]}\n  - {position_m: [1, 1, 1]}\n");
  EXPECT_EQ(dynamic_cast<PolynomialTrajectory*>(snap.get())->order(),
            PolynomialOrder::kMinimumSnap);
}

// Each trajectory type holds its ranges (settings validate() or constructor, so C++ users get
// them too); the loader reads values only and rethrows the error at the field's line.
TEST(TrajectoryYaml, RangeErrorsNameTheFieldsLine) {
  EXPECT_THAT(error_of("type: circle\ncenter_m: [0, 0, 2]\nradius_m: 2e4\nspeed_mps: 1\n"),
              HasSubstr("scenario.yaml:3: 'radius_m' = 20000: must be in (0, 10000]"));
  EXPECT_THAT(error_of("type: circle\ncenter_m: [0, 0, 2]\nradius_m: 2\nspeed_mps: 1\n"
                       "ramp_time_s: 5\nduration_s: 6\n"),
              HasSubstr("scenario.yaml:6: 'duration_s' = 6: must be >= 2 * ramp_time_s = 10"));
  EXPECT_THAT(error_of("type: lemniscate\ncenter_m: [0, 0, 2]\nsize_m: 2\nspeed_mps: 200\n"),
              HasSubstr("scenario.yaml:4: 'speed_mps' = 200: must be in (0, 100]"));
  EXPECT_THAT(error_of("type: hover\nposition_m: [0, 0, 2e6]\n"),
              HasSubstr("scenario.yaml:2: 'position_m[2]' = 2000000: must be in [-1000000, "
                        "1000000]"));
  EXPECT_THAT(error_of("type: step\nposition_m: [0, 0, 1]\namplitude_m: [1, 0, 0]\n"
                       "step_time_s: -1\n"),
              HasSubstr("scenario.yaml:4: 'step_time_s' = -1: must be in [0, 1000000]"));
  EXPECT_THAT(
      error_of("type: polynomial\nsegment_times_s: [2]\nwaypoints:\n"
               "  - {position_m: [0, 0, 1]}\n  - position_m: [1, 1, 1]\n"
               "    yaw_deg: 5000\n"),
      HasSubstr("scenario.yaml:6: 'waypoints[1].yaw_deg' = 5000: must be in [-3600, 3600]"));

  CircleSettings circle;  // the same ranges for a circle built in code
  circle.radius_m = 2e4;
  try {
    CircleTrajectory{circle};
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("circle trajectory: 'radius_m' = 20000: must be in (0, 10000]"));
  }
  EXPECT_THROW(HoverTrajectory(Vec3(0, 0, 1), deg(4000)), ConfigError);
}

TEST(TrajectoryYaml, RejectsTyposAndBadValues) {
  EXPECT_THAT(error_of("type: hover\nposition_m: [0, 0, 1]\nyaw_dge: 3\n"),
              HasSubstr("unknown key 'yaw_dge'"));
  EXPECT_THAT(error_of("type: circle\ncenter_m: [0, 0, 2]\nradius_m: 2\nspeed_mps: 1\n"
                       "ramp_tme_s: 2\n"),
              HasSubstr("unknown key 'ramp_tme_s'"));
  EXPECT_THAT(error_of("type: polynomial\nsegment_times_s: [2]\nwaypoints:\n"
                       "  - {position_m: [0, 0, 1], yaw: 3}\n  - {position_m: [1, 1, 1]}\n"),
              HasSubstr("unknown key 'waypoints[0].yaw'"));
  EXPECT_THAT(error_of("type: csv\nfile: line.csv\nfiel: x.csv\n"), HasSubstr("'fiel'"));
  // An unknown type names the key, the value and every allowed type (never a polynomial).
  EXPECT_THAT(error_of("type: spiral\n"),
              HasSubstr("'type' = 'spiral': must be one of hover, step, circle, lemniscate, csv, "
                        "polynomial"));
  EXPECT_THAT(error_of("type: circle\ncenter_m: [0, 0, 2]\nradius_m: -2\nspeed_mps: 1\n"),
              HasSubstr("radius_m"));
  EXPECT_THAT(error_of("type: circle\ncenter_m: [0, 0, 2]\nradius_m: 2\nspeed_mps: 1\n"
                       "yaw_mode: tangent\nyaw_deg: 3\n"),
              HasSubstr("yaw_deg' applies only with yaw_mode: fixed"));
  EXPECT_THAT(error_of("type: lemniscate\ncenter_m: [0, 0, 2]\nsize_m: 2\nspeed_mps: 1\n"
                       "yaw_mode: center\n"),
              HasSubstr("yaw_mode"));
  EXPECT_THAT(error_of("type: polynomial\nsegment_times_s: [2, 1]\nwaypoints:\n"
                       "  - {position_m: [0, 0, 1]}\n  - {position_m: [1, 1, 1]}\n"),
              HasSubstr("segment_times_s"));
  EXPECT_THAT(error_of("type: polynomial\nsegment_times_s: [0]\nwaypoints:\n"
                       "  - {position_m: [0, 0, 1]}\n  - {position_m: [1, 1, 1]}\n"),
              HasSubstr("segment_times_s"));
  EXPECT_THAT(error_of("type: polynomial\nsegment_times_s: []\nwaypoints:\n"
                       "  - {position_m: [0, 0, 1]}\n"),
              HasSubstr("at least 2 waypoints"));
  EXPECT_THAT(error_of("type: step\nposition_m: [0, 0, 1]\n"), HasSubstr("amplitude_m"));
  EXPECT_THAT(error_of("type: circle\ncenter_m: [0, 0, 2]\nradius_m: 2\nspeed_mps: 1\n"
                       "ramp_time_s: 5\nduration_s: 6\n"),
              HasSubstr("duration_s"));
}

}  // namespace
}  // namespace mavmpc
