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

YawMode read_yaw_mode(const detail::YamlMap& map, const std::vector<std::string>& allowed,
                      double& yaw_rad) {
  const std::string mode = map.choice_or("yaw_mode", "fixed", allowed);
  if (mode == "fixed") {
    yaw_rad = map.angle_deg_or("yaw_deg", 0.0, Range::closed(-3600.0, 3600.0));
    return YawMode::kFixed;
  }
  if (map.has("yaw_deg")) map.fail("yaw_deg", "applies only with yaw_mode: fixed");
  return mode == "tangent" ? YawMode::kTangent : YawMode::kCenter;
}

double read_duration(const detail::YamlMap& map) {
  return map.number_or("duration_s", kInf, Range::open_closed(0.0, 1e6));
}

// The `type:` words, the one list (build() has a branch for each).
std::vector<std::string> trajectory_types() {
  return {"hover", "step", "circle", "lemniscate", "csv", "polynomial"};
}

std::unique_ptr<Trajectory> build(const detail::YamlMap& map, const std::string& type,
                                  const std::string& base_dir) {
  if (type == "hover") {
    const Vec3 position = map.vec3("position_m", Range::closed(-1e6, 1e6));
    const double yaw = map.angle_deg_or("yaw_deg", 0.0, Range::closed(-3600.0, 3600.0));
    map.finish();
    return std::make_unique<HoverTrajectory>(position, yaw);
  }
  if (type == "step") {
    const Vec3 start = map.vec3("position_m", Range::closed(-1e6, 1e6));
    const double yaw = map.angle_deg_or("yaw_deg", 0.0, Range::closed(-3600.0, 3600.0));
    const Vec3 amplitude = map.vec3("amplitude_m", Range::closed(-1e6, 1e6));
    const double step_time = map.number_or("step_time_s", 0.0, Range::closed(0.0, 1e6));
    const double yaw_step = map.angle_deg_or("yaw_step_deg", 0.0, Range::closed(-3600.0, 3600.0));
    map.finish();
    return std::make_unique<StepTrajectory>(start, yaw, amplitude, step_time, yaw_step);
  }
  if (type == "circle") {
    CircleSettings s;
    s.center_m = map.vec3("center_m", Range::closed(-1e6, 1e6));
    s.radius_m = map.number("radius_m", Range::open_closed(0.0, 1e4));
    s.speed_mps = map.number("speed_mps", Range::open_closed(0.0, 100.0));
    s.ramp_time_s = map.number_or("ramp_time_s", 0.0, Range::closed(0.0, 1e4));
    s.duration_s = read_duration(map);
    s.start_angle_rad = map.angle_deg_or("start_angle_deg", 0.0, Range::closed(-3600.0, 3600.0));
    s.clockwise = map.choice_or("direction", "ccw", {"ccw", "cw"}) == "cw";
    s.yaw_mode = read_yaw_mode(map, {"fixed", "tangent", "center"}, s.yaw_rad);
    if (!(s.duration_s >= 2.0 * s.ramp_time_s)) {
      map.fail("duration_s", "= " + format_number(s.duration_s) + ": must be >= 2 * ramp_time_s");
    }
    map.finish();
    return std::make_unique<CircleTrajectory>(s);
  }
  if (type == "lemniscate") {
    LemniscateSettings s;
    s.shape = map.choice_or("shape", "gerono", {"gerono", "bernoulli"}) == "bernoulli"
                  ? LemniscateShape::kBernoulli
                  : LemniscateShape::kGerono;
    s.center_m = map.vec3("center_m", Range::closed(-1e6, 1e6));
    s.size_m = map.number("size_m", Range::open_closed(0.0, 1e4));
    s.speed_mps = map.number("speed_mps", Range::open_closed(0.0, 100.0));
    s.ramp_time_s = map.number_or("ramp_time_s", 0.0, Range::closed(0.0, 1e4));
    s.duration_s = read_duration(map);
    s.yaw_mode = read_yaw_mode(map, {"fixed", "tangent"}, s.yaw_rad);
    if (!(s.duration_s >= 2.0 * s.ramp_time_s)) {
      map.fail("duration_s", "= " + format_number(s.duration_s) + ": must be >= 2 * ramp_time_s");
    }
    map.finish();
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
  std::vector<Waypoint> waypoints;
  for (const detail::YamlMap& w : map.maps("waypoints")) {
    Waypoint wp;
    wp.position_m = w.vec3("position_m", Range::closed(-1e6, 1e6));
    if (w.has("yaw_deg")) wp.yaw_rad = w.angle_deg("yaw_deg", Range::closed(-3600.0, 3600.0));
    w.finish();
    waypoints.push_back(wp);
  }
  if (waypoints.size() < 2) map.fail("waypoints", "needs at least 2 waypoints");
  const std::vector<double> times = map.numbers("segment_times_s", waypoints.size() - 1,
                                                waypoints.size() - 1, Range::open_closed(0.0, 1e6));
  const PolynomialOrder order = map.choice_or("order", "snap", {"snap", "jerk"}) == "jerk"
                                    ? PolynomialOrder::kMinimumJerk
                                    : PolynomialOrder::kMinimumSnap;
  map.finish();
  return std::make_unique<PolynomialTrajectory>(waypoints, times, order);
}

}  // namespace

std::unique_ptr<Trajectory> trajectory_from_yaml(const detail::YamlMap& map,
                                                 const std::string& base_dir) {
  const std::string type = map.choice("type", trajectory_types());
  return build(map, type, base_dir);  // each branch calls map.finish(): unknown keys are errors
}

}  // namespace mavmpc
