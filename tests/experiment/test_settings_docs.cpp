// The docs' key tables are generated from the settings tables (src/experiment/settings_docs.cpp):
// each committed table between "<!-- settings:<name> -->" and "<!-- /settings -->" must be the
// generated one.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "experiment/settings_docs.hpp"
#include "mavmpc/core/config_error.hpp"
#include "support/file_text.hpp"

namespace mavmpc {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRegenerate =
    "MAVMPC_UPDATE_DOCS=1 build/ci/tests/mavmpc_test_experiment "
    "--gtest_filter='SettingsDocs.*'";

TEST(SettingsDocs, CommittedTablesAreTheGeneratedOnes) {
  const bool update = std::getenv("MAVMPC_UPDATE_DOCS") != nullptr;
  std::set<std::string> seen;
  for (const auto& entry : fs::directory_iterator(fs::path(MAVMPC_SOURCE_DIR) / "docs")) {
    if (entry.path().extension() != ".md") continue;
    const std::string text = test::file_text(entry.path());
    for (std::size_t at = text.find("<!-- settings:"); at != std::string::npos;
         at = text.find("<!-- settings:", at + 1)) {
      const std::size_t name_at = at + std::string("<!-- settings:").size();
      seen.insert(text.substr(name_at, text.find(" -->", name_at) - name_at));
    }
    const std::string generated = with_settings_tables(text);
    if (generated == text) continue;
    if (update) {
      std::ofstream(entry.path(), std::ios::binary) << generated;
      continue;
    }
    ADD_FAILURE() << entry.path().filename().string()
                  << ": a settings table differs from the settings' declarations; regenerate "
                     "the tables with\n  "
                  << kRegenerate;
  }
  for (const std::string& name : settings_table_names()) {
    EXPECT_EQ(seen.count(name), 1u) << "no page holds the table '" << name << "'";
  }
}

TEST(SettingsDocs, TablesComeFromTheDeclarations) {
  const std::string lmpc = settings_table("lmpc");
  EXPECT_NE(lmpc.find("| `horizon_steps` | 20 | - | an integer in [1, 200] |"), std::string::npos)
      << lmpc;
  EXPECT_NE(lmpc.find("| `q_position` | (40, 40, 60) | 1/m^2 | each >= 0 |"), std::string::npos);
  EXPECT_NE(lmpc.find("| `qp_method` | auto | | auto, condensed or riccati |"), std::string::npos);
  EXPECT_EQ(lmpc.find("deadline_us"), std::string::npos) << "a key of controller:, not lmpc:";
  const std::string pid = settings_table("pid");
  EXPECT_NE(pid.find("| `tilt_max_deg` | 45 | deg | in (0, 90) |"), std::string::npos) << pid;
  const std::string nmpc = settings_table("nmpc");
  EXPECT_EQ(nmpc.find("horizon_steps"), std::string::npos) << "the linear MPC's in a scenario";
  EXPECT_NE(nmpc.find("`r_command`"), std::string::npos);
  EXPECT_NE(settings_table("controller").find("| `deadline_us` | none |"), std::string::npos);
  // The vehicle file's sections: required keys say so, optional ones give their default.
  const std::string vehicle = settings_table("vehicle");
  EXPECT_NE(vehicle.find("| `mass_kg` | required | kg | in (0, 1000] |"), std::string::npos)
      << vehicle;
  EXPECT_NE(vehicle.find("| `body_drag_coefficient` | 0 | N s^2/m^2 | in [0, 100] |"),
            std::string::npos);
  EXPECT_NE(
      settings_table("vehicle.limits").find("| `roll_max_deg` | required | deg | in (0, 90) |"),
      std::string::npos);
  EXPECT_NE(settings_table("vehicle.attitude_model").find("| `delay_s` | 0 | s | in [0, 0.5] |"),
            std::string::npos);
  EXPECT_THROW(settings_table("no_such_table"), ConfigError);
}

TEST(SettingsDocs, MarkersAreReplacedAndKept) {
  const std::string text = "a\n<!-- settings:predictor -->\nold\n<!-- /settings -->\nb\n";
  EXPECT_EQ(
      with_settings_tables(text),
      "a\n<!-- settings:predictor -->\n" + settings_table("predictor") + "<!-- /settings -->\nb\n");
  EXPECT_THROW(with_settings_tables("<!-- settings:pid -->\n| x |\n"), ConfigError);
}

}  // namespace
}  // namespace mavmpc
