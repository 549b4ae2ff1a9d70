#include "python_controller.hpp"

#include <cmath>
#include <limits>

namespace mavmpc::python {

PythonController::PythonController(py::object target) : target_(std::move(target)) {
  if (!py::hasattr(target_, "update") || !PyCallable_Check(target_.attr("update").ptr())) {
    throw ConfigError("controller: a Python controller needs an update(input) method; got " +
                      py::cast<std::string>(py::repr(target_)));
  }
  update_ = target_.attr("update");
  name_ = py::hasattr(target_, "name") && py::isinstance<py::str>(target_.attr("name"))
              ? py::cast<std::string>(target_.attr("name"))
              : py::cast<std::string>(py::type::of(target_).attr("__name__"));
  if (py::hasattr(target_, "horizon_steps")) {
    const double n = py::cast<double>(target_.attr("horizon_steps"));
    if (!(n >= 0 && n <= 1000) || n != std::floor(n)) {
      throw ConfigError("controller " + name_ + ": 'horizon_steps' = " + format_number(n) +
                        ": must be an integer in [0, 1000]");
    }
    horizon_steps_ = static_cast<int>(n);
  }
  if (py::hasattr(target_, "horizon_dt_s")) {
    horizon_dt_s_ = py::cast<double>(target_.attr("horizon_dt_s"));
    require_in_range("controller " + name_, "horizon_dt_s", horizon_dt_s_,
                     Range::open_closed(0.0, 10.0));
  }
}

PythonController::~PythonController() {
  // The Python references and a kept Python error are released under the GIL.
  py::gil_scoped_acquire gil;
  error_ = nullptr;
  update_ = py::object();
  target_ = py::object();
}

ControllerOutput PythonController::stop_output() const noexcept {
  ControllerOutput out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.command = AttitudeCommand{nan, nan, nan, nan};
  out.status = ControllerStatus::kSolverFailed;
  return out;
}

ControllerOutput PythonController::update(const ControllerInput& input) noexcept {
  py::gil_scoped_acquire gil;
  if (error_) return stop_output();
  ++calls_;
  try {
    InputRecord record;
    record.state = input.state;
    if (input.reference != nullptr) record.reference = *input.reference;
    record.external_force_n = input.external_force_n;
    record.state_age_s = input.state_age_s;
    const py::object result = update_(py::cast(std::move(record)));
    if (py::isinstance<AttitudeCommand>(result)) {
      ControllerOutput out;
      out.command = py::cast<AttitudeCommand>(result);
      return out;
    }
    if (py::isinstance<ControllerOutput>(result)) return py::cast<ControllerOutput>(result);
    throw py::type_error("controller " + name_ +
                         ": update() must return a mavmpc.AttitudeCommand or "
                         "mavmpc.ControllerOutput, returned " +
                         py::cast<std::string>(py::repr(result)));
  } catch (...) {
    error_ = std::current_exception();
  }
  return stop_output();
}

void PythonController::reset() noexcept {
  py::gil_scoped_acquire gil;
  if (error_ || !py::hasattr(target_, "reset")) return;
  try {
    target_.attr("reset")();
  } catch (...) {
    error_ = std::current_exception();
  }
}

void PythonController::rethrow_if_failed() {
  if (!error_) return;
  std::exception_ptr e = error_;
  error_ = nullptr;
  std::rethrow_exception(e);
}

}  // namespace mavmpc::python
