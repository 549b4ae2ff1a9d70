#pragma once
/// \file Controllers seen from Python: the input object a Python controller receives, a
/// non-owning forwarder (so a controller owned by Python can run behind the runner's guards), and
/// the adapter that runs a Python object with an update(input) method as a mavmpc::Controller.

#include <exception>
#include <string>

#include "bindings.hpp"
#include "mavmpc/control/controller.hpp"

namespace mavmpc::python {

/// ControllerInput with the reference held by value, so Python may keep it beyond the tick.
struct InputRecord {
  VehicleState state;
  ReferenceHorizon reference;
  Vec3 external_force_n = Vec3::Zero();
  double state_age_s = 0.0;

  ControllerInput view() const {
    ControllerInput in;
    in.state = state;
    in.reference = &reference;
    in.external_force_n = external_force_n;
    in.state_age_s = state_age_s;
    return in;
  }
};

/// Forwards every call to a controller it does not own (one owned by a Python object).
class ForwardingController final : public Controller {
 public:
  explicit ForwardingController(Controller& target) : target_(target) {}
  std::string name() const override { return target_.name(); }
  int horizon_steps() const override { return target_.horizon_steps(); }
  double horizon_dt_s() const override { return target_.horizon_dt_s(); }
  ControllerOutput update(const ControllerInput& input) noexcept override {
    return target_.update(input);
  }
  void reset() noexcept override { target_.reset(); }

 private:
  Controller& target_;
};

/// Runs a Python object as a Controller: update(input) takes the GIL, hands the object a fresh
/// mavmpc.ControllerInput (copies of the state and reference horizon) and converts what it
/// returns (an AttitudeCommand or a ControllerOutput). The object may define `name` (str),
/// `horizon_steps` (int >= 0, default 0: only the current point), `horizon_dt_s` (float > 0,
/// default 0.1) and reset(). Slower than a C++ controller by the Python call (measured in
/// python/bench/update_overhead.py).
///
/// update() is noexcept, so a Python exception (or a return value of another type) is kept and
/// the run is stopped: from then on the adapter returns a non-finite command, which the runner
/// treats as a crash and ends the run with; rethrow_if_failed() raises it afterwards.
class PythonController final : public Controller {
 public:
  /// Reads and checks name, horizon_steps and horizon_dt_s (throws ConfigError); needs the GIL.
  explicit PythonController(py::object target);
  ~PythonController() override;

  std::string name() const override { return name_; }
  int horizon_steps() const override { return horizon_steps_; }
  double horizon_dt_s() const override { return horizon_dt_s_; }
  ControllerOutput update(const ControllerInput& input) noexcept override;
  void reset() noexcept override;

  /// Re-raises the first Python error of update() or reset(), if any; needs the GIL.
  void rethrow_if_failed();
  int calls() const { return calls_; }

 private:
  ControllerOutput stop_output() const noexcept;

  py::object target_;
  py::object update_;
  std::string name_;
  int horizon_steps_ = 0;
  double horizon_dt_s_ = 0.1;
  std::exception_ptr error_;
  int calls_ = 0;
};

}  // namespace mavmpc::python
