#include "mavmpc/control/mpc_cost.hpp"

#include "mavmpc/core/config_error.hpp"

namespace mavmpc {

void MpcCostSettings::validate(const std::string& where) const {
  require_in_range(where, "horizon_steps", horizon_steps, Range::closed(1, 200));
  require_in_range(where, "dt_s", dt_s, Range::open_closed(0.0, 1.0));
  const char* axes3[] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) {
    require_in_range(where, std::string("q_position") + axes3[i], q_position[i],
                     Range::non_negative());
    require_in_range(where, std::string("q_velocity") + axes3[i], q_velocity[i],
                     Range::non_negative());
    require_in_range(where, std::string("r_command") + axes3[i], r_command[i], Range::positive());
    require_in_range(where, std::string("r_delta_command") + axes3[i], r_delta_command[i],
                     Range::non_negative());
  }
  for (int i = 0; i < 2; ++i) {
    require_in_range(where, std::string("q_attitude") + axes3[i], q_attitude[i],
                     Range::non_negative());
  }
  require_in_range(where, "yaw_gain_per_s", yaw_gain_per_s, Range::closed(0.0, 100.0));
}

}  // namespace mavmpc
