#include "trajectory/trajectory_yaml.hpp"

#include <limits>

#include "mavmpc/trajectory/circle_trajectory.hpp"
#include "mavmpc/trajectory/csv_trajectory.hpp"
#include "mavmpc/trajectory/hover_trajectory.hpp"
#include "mavmpc/trajectory/lemniscate_trajectory.hpp"
#include "mavmpc/trajectory/polynomial_trajectory.hpp"
#include "mavmpc/trajectory/step_trajectory.hpp"

namespace mavmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Values only: each type's settings validate() or constructor holds the ranges, and its error is
// rethrown at the field's line (the fields are named by the keys of this mapping).
const Range kAny = Range::any();

YawMode read_yaw_mode(const detail::YamlMap& map, const std::vector<std::string>& allowed,
                      double& yaw_rad) {
  const std::string mode = map.choice_or("yaw_mode", "fixed", allowed);
  if (mode == "fixed") {
    yaw_rad = map.angle_deg_or("yaw_deg", 0.0, kAny);
    return YawMode::kFixed;
  }
  if (map.has("yaw_deg")) map.fail("yaw_deg", "applies only with yaw_mode: fixed");
  return mode == "tangent" ? YawMode::kTangent : YawMode::kCenter;
}

// The `type:` words, the one list (build() has a branch for each).
std::vector<std::string> trajectory_types() {
  return {"hover", "step", "circle", "lemniscate", "csv", "polynomial"};
}

// make(), which throws "<where>: '<key>' ..." on a bad value, with its error at the key's line.
template <class Make>
std::unique_ptr<Trajectory> made_at(const detail::YamlMap& map, const std::string& where,
                                    const Make& make) {
  std::unique_ptr<Trajectory> trajectory;
  map.check_at(where, [&] { trajectory = make(); });
  return trajectory;
}

std::unique_ptr<Trajectory> build(const detail::YamlMap& map, const std::string& type,
                                  const std::string& base_dir) {
  if (type == "hover") {
    const Vec3 position = map.vec3("position_m", kAny);
    const double yaw = map.angle_deg_or("yaw_deg", 0.0, kAny);
    map.finish();
    return made_at(map, "hover trajectory",
                   [&] { return std::make_unique<HoverTrajectory>(position, yaw); });
  }
  if (type == "step") {
    const Vec3 start = map.vec3("position_m", kAny);
    const double yaw = map.angle_deg_or("yaw_deg", 0.0, kAny);
    const Vec3 amplitude = map.vec3("amplitude_m", kAny);
    const double step_time = map.number_or("step_time_s", 0.0, kAny);
    const double yaw_step = map.angle_deg_or("yaw_step_deg", 0.0, kAny);
    map.finish();
    return made_at(map, "step trajectory", [&] {
      return std::make_unique<StepTrajectory>(start, yaw, amplitude, step_time, yaw_step);
    });
  }
  if (type == "circle") {
    CircleSettings s;
    s.center_m = map.vec3("center_m", kAny);
    s.radius_m = map.number("radius_m", kAny);
    s.speed_mps = map.number("speed_mps", kAny);
    s.ramp_time_s = map.number_or("ramp_time_s", 0.0, kAny);
    s.duration_s = map.number_or("duration_s", kInf, kAny);
    s.start_angle_rad = map.angle_deg_or("start_angle_deg", 0.0, kAny);
    s.clockwise = map.choice_or("direction", "ccw", {"ccw", "cw"}) == "cw";
    s.yaw_mode = read_yaw_mode(map, {"fixed", "tangent", "center"}, s.yaw_rad);
    map.finish();
    map.validate_at(s, "circle trajectory");
    return std::make_unique<CircleTrajectory>(s);
  }
  if (type == "lemniscate") {
    LemniscateSettings s;
    s.shape = map.choice_or("shape", "gerono", {"gerono", "bernoulli"}) == "bernoulli"
                  ? LemniscateShape::kBernoulli
                  : LemniscateShape::kGerono;
    s.center_m = map.vec3("center_m", kAny);
    s.size_m = map.number("size_m", kAny);
    s.speed_mps = map.number("speed_mps", kAny);
    s.ramp_time_s = map.number_or("ramp_time_s", 0.0, kAny);
    s.duration_s = map.number_or("duration_s", kInf, kAny);
    s.yaw_mode = read_yaw_mode(map, {"fixed", "tangent"}, s.yaw_rad);
    map.finish();
    map.validate_at(s, "lemniscate trajectory");
    return std::make_unique<LemniscateTrajectory>(s);
  }
  if (type == "csv") {
    const std::string file = map.text("file");
    const bool absolute = !file.empty() && file[0] == '/';
    const std::string path = (absolute || base_dir.empty()) ? file : base_dir + "/" + file;
    map.finish();  // before reading the file, so a typo is reported first
    try {
      return std::make_unique<CsvTrajectory>(path);
    } catch (const ConfigError& e) {  // names the CSV file; say which file asked for it
      map.fail("file", "= '" + file + "': " + e.what());
    }
  }
  if (type != "polynomial") {  // a type without a branch is an error, never a polynomial
    std::string allowed;
    for (const std::string& t : trajectory_types()) allowed += (allowed.empty() ? "" : ", ") + t;
    map.fail("type", "= '" + type + "': must be one of " + allowed);
  }
  // The size is checked before the waypoints are read: too many is an error at the key's line.
  if (map.has("waypoints") && map.raw("waypoints").IsSequence() &&
      map.raw("waypoints").size() > kMaxPolynomialWaypoints) {
    map.fail("waypoints", "has " + std::to_string(map.raw("waypoints").size()) +
                              " waypoints: at most " + std::to_string(kMaxPolynomialWaypoints) +
                              " (use a CSV trajectory for more)");
  }
  std::vector<Waypoint> waypoints;
  for (const detail::YamlMap& w : map.maps("waypoints")) {
    Waypoint wp;
    wp.position_m = w.vec3("position_m", kAny);
    if (w.has("yaw_deg")) wp.yaw_rad = w.angle_deg("yaw_deg", kAny);
    w.finish();
    waypoints.push_back(wp);
  }
  if (waypoints.size() < 2) map.fail("waypoints", "needs at least 2 waypoints");
  const std::vector<double> times =
      map.numbers("segment_times_s", waypoints.size() - 1, waypoints.size() - 1, kAny);
  const PolynomialOrder order = map.choice_or("order", "snap", {"snap", "jerk"}) == "jerk"
                                    ? PolynomialOrder::kMinimumJerk
                                    : PolynomialOrder::kMinimumSnap;
  map.finish();
  return made_at(map, "polynomial trajectory",
                 [&] { return std::make_unique<PolynomialTrajectory>(waypoints, times, order); });
}

}  // namespace

std::unique_ptr<Trajectory> trajectory_from_yaml(const detail::YamlMap& map,
                                                 const std::string& base_dir) {
  const std::string type = map.choice("type", trajectory_types());
  return build(map, type, base_dir);  // each branch calls map.finish(): unknown keys are errors
}

}  // namespace mavmpc
