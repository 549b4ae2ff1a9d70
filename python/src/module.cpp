// The compiled part of the `mavmpc` Python package (mavmpc._mavmpc); python/mavmpc/__init__.py
// re-exports it with the loaders and the run helpers.

#include "bindings.hpp"

PYBIND11_MODULE(_mavmpc, m) {
  namespace py = pybind11;
  m.doc() =
      "mavmpc: model-predictive trajectory tracking for multirotors (C++17 core).\n\n"
      "Frames: world frame inertial, z up (gravity -9.81 e_z m/s^2), x and y horizontal; body "
      "frame x forward, y left, z up. Euler angles ZYX (yaw, pitch, roll). SI units: m, s, rad, "
      "N, kg.";
  // Same message as the C++ ConfigError; a ValueError so `except ValueError` catches it.
  py::register_exception<mavmpc::ConfigError>(m, "ConfigError", PyExc_ValueError);
  mavmpc::python::bind_core(m);
  mavmpc::python::bind_config(m);
  mavmpc::python::bind_control(m);
  mavmpc::python::bind_sim(m);
  mavmpc::python::bind_experiment(m);
}
