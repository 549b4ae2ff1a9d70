// YamlMap::rethrow_at_field: a validate() error ("<where>: '<field>' ...") is moved to the line of
// the field in the file, following a field path into nested mappings and lists, so each range is
// stated once (in validate()) and a file's error still names its line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/yaml_map.hpp"
#include "mavmpc/core/config_error.hpp"

namespace mavmpc {
namespace {

using ::testing::StrEq;

const char* kText =
    "name: x\n"                // 1
    "limits:\n"                // 2
    "  roll_max_deg: 95\n"     // 3
    "gusts:\n"                 // 4
    "  - {start_s: 1}\n"       // 5
    "  - start_s: 2\n"         // 6
    "    duration_s: -1\n"     // 7
    "position_m: [0, 0, 1]\n"  // 8
    "section:\n"               // 9
    "  gain: 3\n";             // 10

// The message rethrow_at_field makes of `thrown`, raised by a check named `where`, in map m.
std::string rethrown(const detail::YamlMap& m, const std::string& where,
                     const std::string& thrown) {
  try {
    m.rethrow_at_field(ConfigError(thrown), where);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "not thrown";
}

TEST(YamlMapRethrow, MovesTheMessageToTheFieldsLine) {
  const detail::YamlMap root = detail::YamlMap::parse(kText, "f.yaml");
  const detail::YamlMap section = root.map("section");
  struct Case {
    const detail::YamlMap* map;
    std::string where, thrown, expected;
  };
  const std::vector<Case> cases = {
      // A nested field, a list entry's field, a vector entry.
      {&root, "v", "v: 'limits.roll_max_deg' = 95: must be in (0, 90)",
       "f.yaml:3: 'limits.roll_max_deg' = 95: must be in (0, 90)"},
      {&root, "v", "v: 'gusts[1].duration_s' = -1: must be > 0",
       "f.yaml:7: 'gusts[1].duration_s' = -1: must be > 0"},
      {&root, "v", "v: 'position_m[2]' = 1: must be <= 0",
       "f.yaml:8: 'position_m[2]' = 1: must be <= 0"},
      // A part the file does not hold: the line of the deepest part it does hold.
      {&root, "v", "v: 'limits.thrust_max_n' = 0: must be > 0",
       "f.yaml:3: 'limits.thrust_max_n' = 0: must be > 0"},
      // A nested mapping prefixes its path; a field it does not hold, and a rule over no one
      // field, get its line and path.
      {&section, "s", "s: 'gain' = 3: must be in [0, 1]",
       "f.yaml:10: 'section.gain' = 3: must be in [0, 1]"},
      {&section, "s", "s: 'other' = 0: must be > 0", "f.yaml:10: 'section.other' = 0: must be > 0"},
      {&section, "s", "s: hover is outside the thrust range",
       "f.yaml:10: 'section': hover is outside the thrust range"},
      // The document keeps a message about none of its keys as it is.
      {&root, "f.yaml", "f.yaml: hover thrust is outside the thrust range",
       "f.yaml: hover thrust is outside the thrust range"},
      {&root, "f.yaml", "f.yaml: 'latency_s' = 2: must be in [0, 1]",
       "f.yaml: 'latency_s' = 2: must be in [0, 1]"},
      {&root, "f.yaml", "f.yaml: controller.pid: 'x' = 1: must be 0",
       "f.yaml: controller.pid: 'x' = 1: must be 0"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(rethrown(*c.map, c.where, c.thrown), StrEq(c.expected)) << c.thrown;
  }
}

struct Settings {
  double gain = 0.0;
  void validate(const std::string& where) const {
    require_in_range(where, "gain", gain, Range::closed(0.0, 1.0));
  }
};

TEST(YamlMapRethrow, ValidateAtChecksTheSettingsAndNamesTheLine) {
  const detail::YamlMap section = detail::YamlMap::parse(kText, "f.yaml").map("section");
  Settings s;
  s.gain = section.number("gain", Range::any());
  try {
    section.validate_at(s, "section");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), StrEq("f.yaml:10: 'section.gain' = 3: must be in [0, 1]"));
  }
  s.gain = 0.5;
  EXPECT_NO_THROW(section.validate_at(s, "section"));
}

}  // namespace
}  // namespace mavmpc
