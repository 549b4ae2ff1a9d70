#pragma once
// Private: the reader of a scenario's `faults:` section (docs/faults.md), beside faults.cpp.
#include "core/yaml_map.hpp"
#include "mavmpc/experiment/scenario.hpp"

namespace mavmpc {

/// Reads `faults:` into s->faults. Sensor, wind and trajectory faults are folded into the
/// scenario's own settings (s->sensor, s->wind, s->trajectory); the rest is applied by the
/// runner. Needs s->vehicle, s->sensor and s->trajectory read first.
void faults_from_yaml(const detail::YamlMap& m, Scenario* s);

}  // namespace mavmpc
