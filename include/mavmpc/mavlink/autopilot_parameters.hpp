#pragma once
/// \file The autopilot parameters that change what our set-points do, read before the flight
/// (PARAM_REQUEST_READ, 20 -> PARAM_VALUE, 22), and what each must be (docs/mavlink.md,
/// "Autopilot parameters"; config/ardupilot/mavmpc.parm has ArduPilot's).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavmpc/mavlink/messages.hpp"
#include "mavmpc/model/vehicle_params.hpp"

namespace mavmpc::mavlink {

/// One parameter's verdict.
struct ParameterFinding {
  std::string name;
  double value = 0.0;
  bool refuse = false;  ///< the flight cannot go on (our set-points would be misread)
  std::string text;     ///< what it does to our set-points, and the fix
};

/// Checks the parameters of one autopilot against what `mavmpc fly` needs.
///
/// ArduPilot (GUIDED_NOGPS, attitude set-points): GUID_OPTIONS bit 3 ("SetAttitudeTarget
/// interprets Thrust As Thrust") must be set, or the throttle is read as a climb rate;
/// ATC_ANGLE_BOOST must be 0, or the thrust (already tilted by the controllers, eq. 9) is divided
/// by cos(tilt) again. MOT_THST_HOVER is compared with the vehicle file's hover_throttle and
/// MOT_THST_EXPO with its thrust_model_factor (warnings). PX4: MPC_THR_HOVER against
/// hover_throttle (a warning). Other autopilots: nothing is read.
class ParameterCheck {
 public:
  /// position_setpoints: the autopilot's own position controller flies (only the attitude
  /// path's parameters matter otherwise).
  ParameterCheck(std::uint8_t autopilot, const std::optional<ThrottleMapSettings>& map,
                 bool position_setpoints);

  /// The names to request, in order.
  const std::vector<std::string>& names() const { return names_; }
  /// A PARAM_VALUE; true if it was one we asked for.
  bool on_value(const ParamValue& m);
  bool complete() const { return values_.size() == names_.size(); }
  /// The names not answered yet.
  std::vector<std::string> missing() const;
  /// The verdicts of the answered parameters.
  std::vector<ParameterFinding> findings() const;

  /// PARAM_REQUEST_READ for one name, addressed to the vehicle.
  static ParamRequestRead request(const std::string& name, std::uint8_t system,
                                  std::uint8_t component);

 private:
  std::uint8_t autopilot_;
  std::optional<ThrottleMapSettings> map_;
  std::vector<std::string> names_;
  std::vector<std::pair<std::string, double>> values_;
};

}  // namespace mavmpc::mavlink
