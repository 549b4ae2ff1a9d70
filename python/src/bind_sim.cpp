// The full multirotor plant, stepped from Python.

#include "bindings.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"

namespace mavmpc::python {

void bind_sim(py::module_& m) {
  py::class_<MultirotorSim>(
      m, "MultirotorSim",
      "The full plant (eq. 1-4): rigid body, rotors with first-order motors, rotor drag with the "
      "air-relative velocity, wind, and the vehicle's own attitude controller; fixed-step RK4. "
      "Deterministic for a seed. Starts in hover at the origin.")
      .def(py::init<const VehicleParams&, const SimSettings&, const WindSettings&, std::uint64_t>(),
           py::arg("vehicle"), py::arg("settings") = SimSettings{},
           py::arg("wind") = WindSettings{}, py::arg("seed") = 0,
           "Raises mavmpc.ConfigError on invalid settings, wind or vehicle.")
      .def("set_command", &MultirotorSim::set_command, py::arg("command"),
           "AttitudeCommand (roll, pitch [rad], yaw rate [rad/s], thrust [N]) for the attitude "
           "controller, held until the next call.")
      .def(
          "step",
          [](MultirotorSim& s, int n) {
            py::gil_scoped_release release;
            for (int i = 0; i < n; ++i) s.step();
          },
          py::arg("n") = 1, "Advances n fixed steps of step_s (GIL released).")
      .def(
          "advance",
          [](MultirotorSim& s, double duration_s) {
            py::gil_scoped_release release;
            s.advance(duration_s);
          },
          py::arg("duration_s"), "Advances by duration_s [s], rounded to whole steps.")
      .def_property_readonly("step_s", &MultirotorSim::step_s, "integration step [s]")
      .def_property_readonly("time_s", &MultirotorSim::time_s, "simulated time [s]")
      .def_property_readonly("state", &MultirotorSim::state, "true VehicleState (a copy)")
      .def(
          "state_array",
          [](const MultirotorSim& s) {
            const VehicleState x = s.state();
            Eigen::Matrix<double, 13, 1> a;
            a << x.position_m, x.velocity_mps, x.attitude.w(), x.attitude.x(), x.attitude.y(),
                x.attitude.z(), x.body_rate_radps;
            return a;
          },
          "True state as VehicleState.to_array(), shape (13,): p (world), v (world), q (w, x, "
          "y, z) of R_IB, omega (body).")
      .def("reset", &MultirotorSim::reset, py::arg("initial"),
           "Restarts at `initial` (its time_s), rotors at hover, level hover command.")
      .def("set_external_force", &MultirotorSim::set_external_force, py::arg("force_n"),
           "Extra force on the body, world frame [N].")
      .def("set_rotor_speed_command", &MultirotorSim::set_rotor_speed_command,
           py::arg("rotor_speed_radps"),
           "Bypasses the attitude controller: rotor speeds [rad/s], one per rotor.")
      .def("fail_rotor", &MultirotorSim::fail_rotor, py::arg("rotor_index"),
           py::arg("detected") = true, "Loss of rotor i (0-based).")
      .def_property_readonly(
          "rotor_speeds_radps",
          [](const MultirotorSim& s) { return Eigen::VectorXd(s.rotor_speeds()); },
          "rotor speeds [rad/s], shape (rotors,)")
      .def_property_readonly(
          "hover_rotor_speeds_radps",
          [](const MultirotorSim& s) { return Eigen::VectorXd(s.hover_rotor_speeds()); })
      .def_property_readonly("wind_velocity_mps", &MultirotorSim::wind_velocity,
                             "wind at the vehicle, world frame [m/s]")
      .def_property_readonly("rotor_drag_force_n", &MultirotorSim::rotor_drag_force_n,
                             "rotor drag on the body, world frame [N] (eq. 3b)")
      .def_property_readonly("step_count", &MultirotorSim::step_count)
      .def_property_readonly("vehicle", &MultirotorSim::vehicle);
}

}  // namespace mavmpc::python
