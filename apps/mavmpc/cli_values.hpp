#pragma once
// Strict parsing of command-line values: a value is refused with the option's name,
// the value and what is allowed, never silently ignored or saturated.

#include <cstdint>
#include <string>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc::cli {

/// A whole number in [min, max] written in decimal (no sign for a non-negative range, no
/// fraction, no exponent). Throws ConfigError "<option> = '<text>': must be a whole number in
/// [min, max]".
std::int64_t parse_whole_number(const std::string& option, const std::string& text,
                                std::int64_t min, std::int64_t max);

/// A finite number inside range. Throws ConfigError "<option> = '<text>': must be a number" /
/// "must be finite" / "must be <range>".
double parse_number(const std::string& option, const std::string& text, const Range& range);

/// `--duration TEXT` over a scenario (run, fly): the scenario key's range, at least one control
/// tick; the metrics window start is kept inside the shorter run.
void apply_duration_override(const std::string& text, Scenario* scenario);

/// Help text of a `--controller` option: "Controller: pid, lmpc or nmpc", from controller_names()
/// (the one list of controllers).
std::string controller_option_help();

}  // namespace mavmpc::cli
