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

std::string parse_error(const std::string& text) {
  try {
    detail::YamlMap::parse(text, "f.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlMapParse, ASecondDocumentIsAnErrorAtItsLine) {
  EXPECT_THAT(parse_error("name: x\nduration_s: 5\n---\nduration_s: 9\n"),
              ::testing::StartsWith("f.yaml:4: a second YAML document (after '---')"));
  // A leading '---' and a trailing one with nothing after it are one document.
  EXPECT_EQ(parse_error("---\nname: x\n---\n"), "no error");
}

// yaml-cpp 0.7's LoadAll never returns from a token that cannot start a node where the parser
// stands: every input here hung the loaders once (scripts/fuzz.sh found the first eight). The
// parse reads the documents one by one and refuses the token that a document would start at a
// second time, naming its line and column; or yaml-cpp names the syntax error itself.
TEST(YamlMapParse, ATokenThatCannotStartAValueIsAnErrorNotAHang) {
  const auto cannot_start = [](int line, const std::string& token, int column) {
    return "f.yaml:" + std::to_string(line) + ": YAML syntax error: " + token + " at column " +
           std::to_string(column) + " cannot start a value here";
  };
  EXPECT_EQ(parse_error(","), cannot_start(1, "','", 1));
  EXPECT_EQ(parse_error("\n,2  "), cannot_start(2, "','", 1));
  EXPECT_EQ(parse_error("# a comment\n  , x"), cannot_start(2, "','", 3));
  EXPECT_EQ(parse_error("name: x\n---\n,"), cannot_start(3, "','", 1));
  EXPECT_EQ(parse_error("--- ,"), cannot_start(1, "','", 5));
  EXPECT_EQ(parse_error(" -\n, "), cannot_start(2, "','", 1));
  EXPECT_EQ(parse_error("- a\n,"), cannot_start(2, "','", 1));
  EXPECT_EQ(parse_error("!,"), cannot_start(1, "','", 2));  // after a tag
  EXPECT_EQ(parse_error(" ?\n, "), cannot_start(2, "','", 1));
  // A tagged or anchored scalar followed by an explicit key.
  EXPECT_EQ(parse_error("! \xa7_,\n?\n_,"), cannot_start(2, "'?'", 1));
  EXPECT_EQ(parse_error("! a\n? b"), cannot_start(2, "'?'", 1));
  EXPECT_EQ(parse_error("&x a\n\n? b"), cannot_start(3, "'?'", 1));
  EXPECT_EQ(parse_error("# c\n!!str a b\n? b"), cannot_start(3, "'?'", 1));
  // Inside a mapping yaml-cpp finds the error itself.
  EXPECT_EQ(parse_error("name: x\n,\n"), "f.yaml:2: YAML syntax error: end of map not found");
  EXPECT_EQ(parse_error("a: &x ,"), "f.yaml:1: YAML syntax error: end of map not found");
  EXPECT_EQ(parse_error("a: *x,"),
            "f.yaml:1: YAML syntax error: the referenced anchor is not "
            "defined");
  EXPECT_EQ(parse_error("? :"), "f.yaml:1: a key must be a word, found a mapping");
  // Commas and question marks anywhere else are YAML: inside a value, a flow list (also one that
  // goes over lines), a quoted scalar, a comment, or an explicit key.
  EXPECT_EQ(parse_error("name: a, b\nlist: [1, 2]\nl2: [1\n  , 2]\nq: 'x\n, y'\n# c, d\n"
                        "d: Take off, fly , land  # and, a comment\n"),
            "no error");
  EXPECT_EQ(parse_error("name: is it? yes\nq: '? x'\nl: [? a, b]\n# ? c\nd: \"?\"\n"), "no error");
  EXPECT_EQ(parse_error("vehicle:\n  ? mass_kg\n  : 1"), "no error");
}

TEST(YamlMapParse, AControlCharacterIsAnErrorNamingItsLineAndColumn) {
  const std::string what = ": a YAML file holds printable text only (tabs and line ends aside)";
  // yaml-cpp 0.7 never returned from this one (scripts/fuzz.sh found it).
  EXPECT_EQ(parse_error(std::string("\n\n\0'\n#\n,", 8)),
            "f.yaml:3: YAML syntax error: a control character (0x00) at column 1" + what);
  EXPECT_EQ(parse_error(std::string("\0, ", 3)),
            "f.yaml:1: YAML syntax error: a control character (0x00) at column 1" + what);
  EXPECT_EQ(parse_error("name: a\x01"
                        "b"),
            "f.yaml:1: YAML syntax error: a control character (0x01) at column 8" + what);
  EXPECT_EQ(parse_error("a: 1\nname: x\x7f"),
            "f.yaml:2: YAML syntax error: a control character (0x7f) at column 8" + what);
  // Tabs (in a value), CRLF line ends and UTF-8 text are fine.
  EXPECT_EQ(parse_error("name: a\tb\r\nd: \xc2\xb5s \xe2\x80\x94 ok\r\n"), "no error");
}

TEST(YamlMapParse, AnUnclosedQuoteIsASyntaxErrorWhereItOpens) {
  EXPECT_THAT(parse_error("description: \"a test\nvehicle: neo.yaml\nduration_s: 5\n"),
              StrEq("f.yaml:1: YAML syntax error: the double quote opened at column 14 is never "
                    "closed"));
  EXPECT_THAT(parse_error("name: x\ndescription: 'it''s\nduration_s: 5\n"),
              StrEq("f.yaml:2: YAML syntax error: the single quote opened at column 14 is never "
                    "closed"));
  // Closed quotes, escapes and doubled single quotes are fine, in keys, values and lists.
  const detail::YamlMap m = detail::YamlMap::parse(
      "\"name\": \"say \\\"hi\\\"\"\nnote: 'it''s'\nlist: ['a', \"b\"]\n", "f.yaml");
  EXPECT_EQ(m.text_or("name", ""), "say \"hi\"");
  EXPECT_EQ(m.text_or("note", ""), "it's");
}

}  // namespace
}  // namespace mavmpc
