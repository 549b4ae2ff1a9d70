#include "mavmpc/sim/sim_settings.hpp"

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

void SimSettings::validate(const std::string& where) const {
  require_in_range(where, "rate_hz", rate_hz, Range::closed(10.0, 100000.0));
}

}  // namespace mavmpc
