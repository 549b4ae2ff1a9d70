#include "cli_values.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "mavmpc/experiment/controller_factory.hpp"

namespace mavmpc::cli {

std::int64_t parse_whole_number(const std::string& option, const std::string& text,
                                std::int64_t min, std::int64_t max) {
  const std::string allowed =
      "must be a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  bool digits = !text.empty();
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (!(c >= '0' && c <= '9') && !(i == 0 && (c == '-' || c == '+') && text.size() > 1)) {
      digits = false;
    }
  }
  if (!digits) throw ConfigError(option + " = '" + text + "': " + allowed);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0' || v < min || v > max) {
    throw ConfigError(option + " = '" + text + "': " + allowed);
  }
  return v;
}

double parse_number(const std::string& option, const std::string& text, const Range& range) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0') {
    throw ConfigError(option + " = '" + text + "': must be a number");
  }
  if (!std::isfinite(v) || errno == ERANGE) {
    throw ConfigError(option + " = '" + text + "': must be finite");
  }
  if (!range.contains(v)) {
    throw ConfigError(option + " = '" + text + "': must be " + range.describe());
  }
  return v;
}

void apply_duration_override(const std::string& text, Scenario* scenario) {
  const double d = parse_number("--duration", text, scenario_duration_range());
  if (d * scenario->control_rate_hz < 1.0) {
    throw ConfigError("--duration = '" + text + "': must be at least one control tick (" +
                      format_number(1.0 / scenario->control_rate_hz) + " s at " +
                      format_number(scenario->control_rate_hz) + " Hz)");
  }
  scenario->duration_s = d;
  scenario->metrics_start_s = std::min(scenario->metrics_start_s, 0.5 * d);
}

std::string controller_option_help() {
  const std::vector<std::string> names = controller_names();
  std::string help = "Controller: ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    help += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return help;
}

}  // namespace mavmpc::cli
