#pragma once
// Private: builds VehicleParams from an already-open YAML mapping (scenario files may inline a
// vehicle). Validates every field and rejects unknown keys.
#include "core/yaml_map.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc {
VehicleParams vehicle_from_map(const detail::YamlMap& map);
}
