#include "mavmpc/model/vehicle_params.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/yaml_settings.hpp"
#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/allocation.hpp"
#include "model/vehicle_yaml.hpp"

namespace mavmpc {

const char* to_string(FrameLayout layout) { return enum_name(kFrameLayoutNames, layout); }

std::vector<RotorSpec> rotors_for_layout(FrameLayout layout, double arm_length_m) {
  const bool hexa = layout == FrameLayout::kHexaX || layout == FrameLayout::kHexaPlus;
  const bool x_frame = layout == FrameLayout::kQuadX || layout == FrameLayout::kHexaX;
  const int n = hexa ? 6 : 4;
  const double spacing = 2.0 * kPi / n;
  const double first = x_frame ? 0.5 * spacing : 0.0;
  std::vector<RotorSpec> rotors(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double angle = first + i * spacing;  // counter-clockwise seen from above
    rotors[i].position_m = Vec3(arm_length_m * std::cos(angle), arm_length_m * std::sin(angle), 0);
    rotors[i].yaw_moment_sign = (i % 2 == 0) ? 1.0 : -1.0;  // (-1)^(i-1), i counted from 1
  }
  return rotors;
}

double VehicleParams::max_rotor_thrust_n() const {
  return static_cast<double>(rotors.size()) * thrust_constant * rotor_speed_max_radps *
         rotor_speed_max_radps;
}

void VehicleParams::validate(const std::string& where) const {
  // Each field's range is its table's (fields() beside each struct); the rules that tie fields
  // together are here.
  // The idle speed's bound is the maximum speed's: both by hand first, so that the error names
  // the real bound ([0, max), not the table's widest [0, 1e5)).
  const Range max_speed = Range::open_closed(0.0, 1e5);
  require_in_range(where, "rotor_speed_max_radps", rotor_speed_max_radps, max_speed);
  require_in_range(where, "rotor_speed_min_radps", rotor_speed_min_radps,
                   {0.0, rotor_speed_max_radps, true, false});
  validate_fields(*this, fields(), where);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      require_in_range(where, "inertia_kgm2[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                       inertia_kgm2(i, j), Range::closed(-1000.0, 1000.0));
    }
  }
  if ((inertia_kgm2 - inertia_kgm2.transpose()).cwiseAbs().maxCoeff() > 1e-12) {
    throw ConfigError(where + ": 'inertia_kgm2' must be symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_kgm2);
  const Vec3 principal = eig.eigenvalues();  // ascending
  if (principal(0) <= 0.0) {
    throw ConfigError(where +
                      ": 'inertia_kgm2' must be positive definite; smallest principal "
                      "moment is " +
                      format_number(principal(0)) + " kg m^2");
  }
  // Every rigid body satisfies the triangle inequality on its principal moments.
  if (principal(0) + principal(1) < principal(2) * (1.0 - 1e-9)) {
    throw ConfigError(where + ": 'inertia_kgm2' principal moments " + format_number(principal(0)) +
                      ", " + format_number(principal(1)) + ", " + format_number(principal(2)) +
                      " break the triangle inequality I1 + I2 >= I3 that every rigid body "
                      "satisfies");
  }
  if (rotors.size() < 4) {
    throw ConfigError(where + ": needs at least 4 rotors, has " + std::to_string(rotors.size()));
  }

  validate_fields(attitude_model, AttitudeLoopModel::fields(), where, "attitude_model.");

  const CommandLimits& l = limits;
  validate_fields(l, CommandLimits::fields(), where, "limits.");
  if (!(l.thrust_max_n > l.thrust_min_n)) {
    throw ConfigError(
        where + ": 'limits.thrust_max_n' = " + format_number(l.thrust_max_n) +
        ": must be greater than limits.thrust_min_n = " + format_number(l.thrust_min_n));
  }
  const double hover = hover_thrust_n();
  if (hover < l.thrust_min_n || hover > l.thrust_max_n) {
    throw ConfigError(where + ": hover thrust m g = " + format_number(hover) +
                      " N is outside the thrust range [" + format_number(l.thrust_min_n) + ", " +
                      format_number(l.thrust_max_n) + "] N (check mass_kg and limits)");
  }
  const double rotor_max = max_rotor_thrust_n();
  if (l.thrust_max_n > rotor_max) {
    throw ConfigError(where + ": 'limits.thrust_max_n' = " + format_number(l.thrust_max_n) +
                      " N is more than the rotors can give (" + std::to_string(rotors.size()) +
                      " x k_n x n_max^2 = " + format_number(rotor_max) + " N)");
  }
  const double rotor_min = static_cast<double>(rotors.size()) * thrust_constant *
                           rotor_speed_min_radps * rotor_speed_min_radps;
  if (hover < rotor_min) {
    throw ConfigError(where + ": hover thrust " + format_number(hover) +
                      " N is below the idle thrust of the rotors (" + format_number(rotor_min) +
                      " N); lower rotor_speed_min_radps");
  }

  // The allocation (eq. 2) must be invertible; say which file holds the geometry that is not.
  try {
    const Allocation allocation(*this);
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what() +
                      "; check layout, arm_length_m, thrust_constant and moment_constant_m");
  }

  validate_fields(attitude_controller, AttitudeControllerGains::fields(), where,
                  "attitude_controller.");
  if (mavlink) mavlink->validate(where);
}

void ThrottleMapSettings::validate(const std::string& where) const {
  validate_fields(*this, fields(), where, "mavlink.");
}

VehicleParams neo_hexacopter() {
  VehicleParams p;
  p.name = "neo";
  p.rotors = rotors_for_layout(p.layout, p.arm_length_m);
  return p;
}

namespace {

FrameLayout parse_layout(const detail::YamlMap& m) {
  return m.enum_choice("layout", kFrameLayoutNames);
}

Mat3 parse_inertia(const detail::YamlMap& m) {
  // Either 3 principal moments (diagonal) or a full row-major 3x3 matrix.
  const std::vector<double> v = m.numbers("inertia_kgm2", 3, 9, Range::any());
  Mat3 j = Mat3::Zero();
  if (v.size() == 3) {
    j.diagonal() << v[0], v[1], v[2];
  } else if (v.size() == 9) {
    j << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  } else {
    m.fail("inertia_kgm2", "has " + std::to_string(v.size()) +
                               " entries: give 3 principal moments or a row-major 3x3 matrix (9)");
  }
  return j;
}

}  // namespace

// Values only: every range and cross-field rule is VehicleParams::validate()'s, rethrown at the
// line of the field.
VehicleParams vehicle_from_map(const detail::YamlMap& m) {
  VehicleParams p;
  p.name = m.text("name");
  p.inertia_kgm2 = parse_inertia(m);
  p.layout = parse_layout(m);
  detail::read_required_fields(m, VehicleParams::fields(), &p);
  p.rotors = rotors_for_layout(p.layout, p.arm_length_m);

  const detail::YamlMap a = m.map("attitude_model");
  detail::read_required_fields(a, AttitudeLoopModel::fields(), &p.attitude_model);
  a.finish();
  const detail::YamlMap l = m.map("limits");
  detail::read_required_fields(l, CommandLimits::fields(), &p.limits);
  l.finish();
  const detail::YamlMap g = m.map("attitude_controller");
  detail::read_required_fields(g, AttitudeControllerGains::fields(), &p.attitude_controller);
  g.finish();
  if (m.has("mavlink")) {
    const detail::YamlMap k = m.map("mavlink");
    p.mavlink = detail::read_required<ThrottleMapSettings>(k);
    k.finish();
  }

  m.finish();
  m.validate_at(p, m.source());
  return p;
}

VehicleParams parse_vehicle_yaml(const std::string& text, const std::string& source) {
  return vehicle_from_map(detail::YamlMap::parse(text, source));
}

VehicleParams load_vehicle_file(const std::string& path) {
  return vehicle_from_map(detail::YamlMap::load_file(path));
}

}  // namespace mavmpc
