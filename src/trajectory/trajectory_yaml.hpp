#pragma once
// Private: builds a Trajectory from a scenario's `trajectory:` mapping (keys in
// docs/trajectories.md).

#include <memory>
#include <string>

#include "core/yaml_map.hpp"
#include "mavmpc/trajectory/trajectory.hpp"

namespace mavmpc {

/// map is the `trajectory:` mapping; `type:` is one of hover, step, circle, lemniscate, csv,
/// polynomial, the other keys depend on it. A relative `file:` (csv) is resolved against
/// base_dir (the scenario file's folder; empty for the working directory). Unknown keys and bad
/// values throw ConfigError naming the source, line and key.
std::unique_ptr<Trajectory> trajectory_from_yaml(const detail::YamlMap& map,
                                                 const std::string& base_dir);

}  // namespace mavmpc
