// Vehicle files: the shipped ones load and match the paper; every kind of bad input is rejected
// with a message naming the file, the key, the value and what is allowed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "support/file_text.hpp"

namespace mavmpc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kNeoPath = std::string(MAVMPC_SOURCE_DIR) + "/config/vehicles/neo.yaml";

std::string neo_text() { return test::file_text(kNeoPath); }

// Replaces the first line that starts (after indentation) with "key:" by "key: value".
std::string with_value(std::string text, const std::string& key, const std::string& value) {
  const std::regex line("(^|\\n)( *)" + key + ":[^\\n]*");
  EXPECT_TRUE(std::regex_search(text, line)) << key;
  return std::regex_replace(text, line, "$1$2" + key + ": " + value,
                            std::regex_constants::format_first_only);
}

std::string without_key(std::string text, const std::string& key) {
  const std::regex line("(^|\\n) *" + key + ":[^\\n]*");
  return std::regex_replace(text, line, "", std::regex_constants::format_first_only);
}

std::string error_of(const std::string& text) {
  try {
    parse_vehicle_yaml(text, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

TEST(VehicleParams, NeoFileMatchesPaperTable2AndBuiltIn) {
  const VehicleParams v = load_vehicle_file(kNeoPath);
  EXPECT_EQ(v.name, "neo");
  EXPECT_DOUBLE_EQ(v.mass_kg, 3.42);
  EXPECT_DOUBLE_EQ(v.attitude_model.roll_time_constant_s, 0.1901);
  EXPECT_DOUBLE_EQ(v.attitude_model.pitch_time_constant_s, 0.1721);
  EXPECT_DOUBLE_EQ(v.attitude_model.roll_gain, 0.91);
  EXPECT_DOUBLE_EQ(v.attitude_model.pitch_gain, 0.96);
  EXPECT_NEAR(v.limits.roll_max_rad, kPi / 4, 1e-12);
  EXPECT_NEAR(v.limits.pitch_max_rad, kPi / 4, 1e-12);
  EXPECT_DOUBLE_EQ(v.limits.thrust_min_n, 13.5);
  EXPECT_DOUBLE_EQ(v.limits.thrust_max_n, 40.3);
  EXPECT_EQ(v.rotors.size(), 6u);
  EXPECT_NEAR(v.hover_thrust_n(), 3.42 * 9.81, 1e-12);

  // The built-in default is the same airframe as the shipped file.
  const VehicleParams d = neo_hexacopter();
  EXPECT_EQ(d.mass_kg, v.mass_kg);
  EXPECT_TRUE(d.inertia_kgm2.isApprox(v.inertia_kgm2));
  EXPECT_EQ(d.thrust_constant, v.thrust_constant);
  EXPECT_EQ(d.moment_constant_m, v.moment_constant_m);
  EXPECT_EQ(d.motor_time_constant_s, v.motor_time_constant_s);
  EXPECT_EQ(d.rotor_speed_max_radps, v.rotor_speed_max_radps);
  EXPECT_EQ(d.rotor_speed_min_radps, v.rotor_speed_min_radps);
  EXPECT_EQ(d.rotor_drag_coefficient, v.rotor_drag_coefficient);
  EXPECT_EQ(d.attitude_controller.roll_p, v.attitude_controller.roll_p);
  EXPECT_EQ(d.attitude_controller.pitch_p, v.attitude_controller.pitch_p);
  EXPECT_EQ(d.attitude_controller.rate_p_roll, v.attitude_controller.rate_p_roll);
  EXPECT_EQ(d.attitude_controller.rate_p_pitch, v.attitude_controller.rate_p_pitch);
  EXPECT_EQ(d.attitude_controller.rate_p_yaw, v.attitude_controller.rate_p_yaw);
  EXPECT_EQ(d.attitude_controller.roll_command_scale, v.attitude_controller.roll_command_scale);
  EXPECT_EQ(d.attitude_controller.pitch_command_scale, v.attitude_controller.pitch_command_scale);
  EXPECT_NEAR(d.limits.yaw_rate_max_radps, v.limits.yaw_rate_max_radps, 1e-12);
  EXPECT_NO_THROW(d.validate());
}

TEST(VehicleParams, QuadFileLoadsWithFourRotors) {
  const VehicleParams v =
      load_vehicle_file(std::string(MAVMPC_SOURCE_DIR) + "/config/vehicles/quad_x.yaml");
  EXPECT_EQ(v.rotors.size(), 4u);
  EXPECT_GE(v.mass_kg, 0.7);
  EXPECT_LE(v.mass_kg, 1.5);
  EXPECT_EQ(v.layout, FrameLayout::kQuadX);
}

TEST(VehicleParams, LayoutsPlaceRotorsOnTheArmsWithAlternatingMoments) {
  for (FrameLayout layout :
       {FrameLayout::kQuadX, FrameLayout::kQuadPlus, FrameLayout::kHexaX, FrameLayout::kHexaPlus}) {
    const auto rotors = rotors_for_layout(layout, 0.25);
    double moment_sum = 0.0;
    Vec3 centroid = Vec3::Zero();
    for (std::size_t i = 0; i < rotors.size(); ++i) {
      EXPECT_NEAR(rotors[i].position_m.norm(), 0.25, 1e-12);
      EXPECT_EQ(rotors[i].yaw_moment_sign, i % 2 == 0 ? 1.0 : -1.0);  // (-1)^(i-1), eq. (2b)
      moment_sum += rotors[i].yaw_moment_sign;
      centroid += rotors[i].position_m;
    }
    EXPECT_EQ(moment_sum, 0.0) << to_string(layout);
    EXPECT_LT(centroid.norm(), 1e-12) << to_string(layout);
  }
  // X: no rotor on the x axis; plus: the first rotor is on +x.
  EXPECT_GT(std::abs(rotors_for_layout(FrameLayout::kQuadX, 1.0)[0].position_m.y()), 0.5);
  EXPECT_NEAR(rotors_for_layout(FrameLayout::kQuadPlus, 1.0)[0].position_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(rotors_for_layout(FrameLayout::kHexaX, 1.0)[0].position_m.y(), 0.5, 1e-12);
}

struct BadCase {
  const char* what;
  std::string text;
  std::vector<std::string> must_contain;
};

TEST(VehicleParams, EveryKindOfBadInputIsRejectedWithAClearMessage) {
  const std::string neo = neo_text();
  const std::vector<BadCase> cases = {
      {"missing key", without_key(neo, "mass_kg"), {"bad.yaml", "missing", "mass_kg"}},
      {"unknown key (typo)", neo + "\nmas_kg: 3.0\n", {"bad.yaml", "unknown key", "mas_kg"}},
      {"unknown nested key",
       with_value(neo, "roll_gain", "0.91\n  rol_gain: 1"),
       {"attitude_model.rol_gain", "unknown"}},
      {"wrong type", with_value(neo, "mass_kg", "heavy"), {"mass_kg", "heavy", "number"}},
      {"list instead of number", with_value(neo, "mass_kg", "[1, 2]"), {"mass_kg", "number"}},
      {"negative mass",
       with_value(neo, "mass_kg", "-1.0"),
       {"mass_kg", "-1", "must be in (0, 1000]"}},
      {"zero motor time constant",
       with_value(neo, "motor_time_constant_s", "0"),
       {"motor_time_constant_s", "= 0", "must be in (0, 10]"}},
      {"non-positive attitude time constant",
       with_value(neo, "roll_time_constant_s", "-0.1"),
       {"attitude_model.roll_time_constant_s", "-0.1"}},
      {"inertia not positive definite",
       with_value(neo, "inertia_kgm2", "[0.06, -0.07, 0.1]"),
       {"inertia_kgm2", "positive definite"}},
      {"inertia breaks triangle inequality",
       with_value(neo, "inertia_kgm2", "[0.0347, 0.0458, 0.0977]"),
       {"inertia_kgm2", "triangle inequality"}},
      {"inertia not symmetric",
       with_value(neo, "inertia_kgm2", "[0.06, 0.001, 0, 0, 0.07, 0, 0, 0, 0.1]"),
       {"inertia_kgm2", "symmetric"}},
      {"inertia wrong count",
       with_value(neo, "inertia_kgm2", "[0.06, 0.07]"),
       {"inertia_kgm2", "2 entries"}},
      {"min thrust above max",
       with_value(neo, "thrust_min_n", "45"),
       {"thrust_max_n", "thrust_min_n"}},
      {"hover thrust outside range",
       with_value(neo, "mass_kg", "4.5"),
       {"hover thrust", "outside the thrust range"}},
      {"hover thrust below range",
       with_value(neo, "mass_kg", "1.0"),
       {"hover thrust", "outside the thrust range"}},
      {"max thrust beyond rotors",
       with_value(neo, "rotor_speed_max_radps", "700"),
       {"thrust_max_n", "more than the rotors can give"}},
      {"limit beyond 90 deg",
       with_value(neo, "roll_max_deg", "95"),
       {"limits.roll_max_deg", "95", "(0, 90)"}},
      {"limit of exactly 90 deg",
       with_value(neo, "pitch_max_deg", "90"),
       {"limits.pitch_max_deg", "90"}},
      {"bad layout", with_value(neo, "layout", "octo_x"), {"layout", "octo_x", "one of"}},
      {"nan value", with_value(neo, "thrust_constant", ".nan"), {"thrust_constant"}},
      {"idle above max",
       with_value(neo, "rotor_speed_min_radps", "2000"),
       {"rotor_speed_min_radps", "2000"}},
      {"yaml syntax", neo + "\nfoo: [1, 2\n", {"bad.yaml", "YAML syntax error"}},
      {"document not a mapping", "- 1\n- 2\n", {"bad.yaml", "mapping"}},
      {"attitude-controller rate",
       with_value(neo, "rate_hz", "0"),
       {"attitude_controller.rate_hz", "= 0"}},
  };
  for (const BadCase& c : cases) {
    const std::string msg = error_of(c.text);
    for (const std::string& s : c.must_contain) {
      EXPECT_THAT(msg, HasSubstr(s)) << c.what;
    }
  }
}

TEST(VehicleParams, ErrorsNameTheLine) {
  const std::string neo = neo_text();
  const std::string msg = error_of(with_value(neo, "mass_kg", "-3"));
  // mass_kg is on a known line of the shipped file.
  std::istringstream lines(neo);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (line.rfind("mass_kg:", 0) == 0) break;
  }
  EXPECT_THAT(msg, HasSubstr("bad.yaml:" + std::to_string(number) + ":"));
}

// The ranges live in VehicleParams::validate() only: the reader rethrows its error at the line of
// the field, also inside a nested mapping, and for a rule over two fields (idle below maximum).
TEST(VehicleParams, ValidateErrorsNameTheFieldsLineAndPath) {
  const std::string neo = neo_text();
  const auto line_of = [&](const std::string& key) {
    std::istringstream lines(neo);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
      if (line.find(key + ":") != std::string::npos) return std::to_string(number);
    }
    ADD_FAILURE() << key;
    return std::string();
  };
  struct Case {
    std::string key, value, message;  // message: what follows "bad.yaml:<line of key>: "
  };
  for (const Case& c : std::vector<Case>{
           {"roll_gain", "3", "'attitude_model.roll_gain' = 3: must be in (0, 2]"},
           {"thrust_max_n", "2e5", "'limits.thrust_max_n' = 200000: must be in (0, 100000]"},
           {"rotor_speed_min_radps", "2000",
            "'rotor_speed_min_radps' = 2000: must be in [0, 1047.2)"},
           {"inertia_kgm2", "[0.06, 2000, 0.1]",
            "'inertia_kgm2[1][1]' = 2000: must be in [-1000, 1000]"},
           {"hover_throttle", "0.99", "'mavlink.hover_throttle' = 0.99: must be in (0.05, 0.95)"},
       }) {
    EXPECT_THAT(error_of(with_value(neo, c.key, c.value)),
                HasSubstr("bad.yaml:" + line_of(c.key) + ": " + c.message));
  }
  // A rule over the whole vehicle names the file (no one line holds it).
  EXPECT_THAT(error_of(with_value(neo, "mass_kg", "4.5")),
              HasSubstr("bad.yaml: hover thrust m g = "));
}

TEST(VehicleParams, MissingFileIsNamed) {
  try {
    load_vehicle_file("/nonexistent/vehicle.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("/nonexistent/vehicle.yaml"), HasSubstr("cannot open")));
  }
}

TEST(VehicleParams, ValidateRejectsProgrammaticBadValues) {
  VehicleParams v = neo_hexacopter();
  v.mass_kg = std::nan("");
  EXPECT_THROW(v.validate(), ConfigError);
  v = neo_hexacopter();
  v.rotors.resize(3);
  EXPECT_THROW(v.validate(), ConfigError);
  // The file's range of limits.thrust_max_n holds for a vehicle built in code too.
  v = neo_hexacopter();
  v.rotor_speed_max_radps = 1e5;
  v.limits.thrust_max_n = 2e5;
  try {
    v.validate("code");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("code: 'limits.thrust_max_n' = 200000: must be in (0, 100000]"));
  }
}

}  // namespace
}  // namespace mavmpc
