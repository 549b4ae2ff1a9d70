#include "data_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc::cli {

std::string find_shipped_file(const std::string& relative) {
  namespace fs = std::filesystem;
  std::vector<fs::path> roots = {fs::path(".")};
  const char* env = std::getenv("MAVMPC_DATA_DIR");
  if (env != nullptr && *env != '\0') roots.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) roots.push_back(exe.parent_path().parent_path() / "share" / "mavmpc");
  roots.emplace_back(MAVMPC_SOURCE_ROOT);
  std::string looked;
  for (const fs::path& root : roots) {
    const fs::path p = root / relative;
    if (fs::exists(p, ec)) return root == "." ? relative : p.lexically_normal().string();
    looked += (looked.empty() ? "" : ", ") + (root / relative).lexically_normal().string();
  }
  throw ConfigError(relative + ": cannot find this shipped file (looked in " + looked +
                    (env == nullptr ? "; MAVMPC_DATA_DIR is not set" : "") +
                    "): run from the repository root, set MAVMPC_DATA_DIR to the folder that holds "
                    "config/ (an installed <prefix>/share/mavmpc or a checkout), or give the path "
                    "explicitly");
}

}  // namespace mavmpc::cli
