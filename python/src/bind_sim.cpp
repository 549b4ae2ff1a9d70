// The full multirotor plant, stepped from Python.

#include <cmath>
#include <string>

#include "bindings.hpp"
#include "mavmpc/sim/multirotor_sim.hpp"

namespace mavmpc::python {
namespace {

constexpr double kMaxAdvance_s = 1e6;  // the longest scenario (kMaxScenarioControlTicks)

// Steps done inline (a few milliseconds at most): a Python loop of step() needs no thread each.
constexpr long long kInlineSteps = 10000;

// n steps with the GIL released; a long run on a worker thread, so that Ctrl-C is seen.
void steps_interruptibly(MultirotorSim& s, long long n) {
  if (n <= kInlineSteps) {
    py::gil_scoped_release release;
    for (long long i = 0; i < n; ++i) s.step();
    return;
  }
  std::atomic<bool> stop{false};
  run_interruptibly(
      [&] {
        for (long long i = 0; i < n && !stop.load(std::memory_order_relaxed); ++i) s.step();
      },
      &stop);
}

}  // namespace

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
      .def(
          "set_command",
          [](MultirotorSim& s, const AttitudeCommand& c) {
            if (!(std::isfinite(c.roll_rad) && std::isfinite(c.pitch_rad) &&
                  std::isfinite(c.yaw_rate_radps) && std::isfinite(c.thrust_n))) {
              throw ConfigError("MultirotorSim.set_command: the command must be finite, got roll " +
                                std::to_string(c.roll_rad) + ", pitch " +
                                std::to_string(c.pitch_rad) + ", yaw rate " +
                                std::to_string(c.yaw_rate_radps) + ", thrust " +
                                std::to_string(c.thrust_n));
            }
            s.set_command(c);
          },
          py::arg("command"),
          "AttitudeCommand (roll, pitch [rad], yaw rate [rad/s], thrust [N]) for the attitude "
          "controller, held until the next call. A NaN or infinite field raises ConfigError.")
      .def(
          "step",
          [](MultirotorSim& s, long long n) {
            if (n < 0)
              throw ConfigError("MultirotorSim.step: n = " + std::to_string(n) + ": must be >= 0");
            steps_interruptibly(s, n);
          },
          py::arg("n") = 1,
          "Advances n fixed steps of step_s (GIL released; Ctrl-C raises KeyboardInterrupt).")
      .def(
          "advance",
          [](MultirotorSim& s, double duration_s) {
            if (!(duration_s >= 0.0 && duration_s <= kMaxAdvance_s)) {
              throw ConfigError("MultirotorSim.advance: duration_s = " +
                                std::to_string(duration_s) + ": must be in [0, 1000000] s");
            }
            steps_interruptibly(s, std::llround(duration_s / s.step_s()));
          },
          py::arg("duration_s"),
          "Advances by duration_s [s] in [0, 1e6], rounded to whole steps (GIL released; Ctrl-C "
          "raises KeyboardInterrupt).")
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
      .def(
          "set_rotor_speed_command",
          [](MultirotorSim& s, const Eigen::VectorXd& speeds) {
            const auto rotors = static_cast<Eigen::Index>(s.vehicle().rotors.size());
            if (speeds.size() != rotors || !speeds.allFinite()) {
              throw ConfigError("MultirotorSim.set_rotor_speed_command: needs " +
                                std::to_string(rotors) + " finite rotor speeds, got " +
                                std::to_string(speeds.size()) +
                                (speeds.allFinite() ? "" : " with a NaN or infinite one"));
            }
            s.set_rotor_speed_command(RotorVector(speeds));
          },
          py::arg("rotor_speed_radps"),
          "Bypasses the attitude controller: rotor speeds [rad/s], one per rotor (another count "
          "or a NaN raises ConfigError).")
      .def(
          "fail_rotor",
          [](MultirotorSim& s, int rotor_index, bool detected) {
            const int rotors = static_cast<int>(s.vehicle().rotors.size());
            if (rotor_index < 0 || rotor_index >= rotors) {
              throw ConfigError(
                  "MultirotorSim.fail_rotor: rotor_index = " + std::to_string(rotor_index) +
                  ": must be in [0, " + std::to_string(rotors - 1) + "] (vehicle '" +
                  s.vehicle().name + "' has " + std::to_string(rotors) + " rotors)");
            }
            return s.fail_rotor(rotor_index, detected);
          },
          py::arg("rotor_index"), py::arg("detected") = true,
          "Loss of rotor i (0-based); an index outside the vehicle's rotors raises ConfigError.")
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
