// Vehicle, settings and scenario classes, and the file/text loaders behind mavmpc.load_vehicle and
// mavmpc.load_scenario (python/mavmpc/_loading.py adds the dict forms).

#include "bindings.hpp"
#include "mavmpc/control/lmpc.hpp"
#include "mavmpc/control/nmpc.hpp"
#include "mavmpc/control/pid_controller.hpp"
#include "mavmpc/control/reference_governor.hpp"
#include "mavmpc/control/stale_state_watchdog.hpp"
#include "mavmpc/estimation/disturbance_observer.hpp"
#include "mavmpc/experiment/scenario.hpp"
#include "mavmpc/model/vehicle_params.hpp"
#include "mavmpc/sim/odometry_sensor.hpp"
#include "mavmpc/sim/sim_settings.hpp"
#include "mavmpc/sim/wind.hpp"

namespace mavmpc::python {
namespace {

void bind_vehicle(py::module_& m) {
  auto layout = enum_class(m, "FrameLayout", "Rotor layout of the airframe.", kFrameLayoutNames);
  set_enum_str(layout);

  SettingsClass<AttitudeLoopModel>(m, "AttitudeLoopModel",
                                   "Identified first-order closed-loop attitude response (eq. 5, "
                                   "Table 2); the MPCs and the observer use it.",
                                   "attitude_model")
      .fields(AttitudeLoopModel::fields())
      .finish<false>();

  SettingsClass<CommandLimits>(m, "CommandLimits",
                               "Command limits: the input set U of eq. (7) and the yaw-rate limit.",
                               "limits")
      .fields(CommandLimits::fields())
      .finish<false>();

  SettingsClass<AttitudeControllerGains>(m, "AttitudeControllerGains",
                                         "Gains of the simulated vehicle's own attitude "
                                         "controller (docs/simulator.md).",
                                         "attitude_controller")
      .fields(AttitudeControllerGains::fields())
      .finish<false>();

  py::class_<VehicleParams> vehicle(
      m, "VehicleParams",
      "One airframe (a vehicle file under config/vehicles/); SI units. Load "
      "it with mavmpc.load_vehicle(); the layout and arm length are fixed "
      "there (the rotor positions are derived from them).");
  vehicle.def_readonly("layout", &VehicleParams::layout);
  // The top-level numbers from their table (one fixed after loading: the rotor positions
  // derive from it).
  for_each_field(VehicleParams::fields(), [&vehicle](const auto& f) {
    if (f.has(kSettingFixedAfterLoad)) {
      vehicle.def_readonly(f.attr, f.member, field_doc(f).c_str());
    } else {
      vehicle.def_readwrite(f.attr, f.member, field_doc(f).c_str());
    }
  });
  vehicle
      .def(py::init([]() { return neo_hexacopter(); }),
           "The paper's NEO hexacopter (Table 2), equal to config/vehicles/neo.yaml.")
      .def_readwrite("name", &VehicleParams::name)
      .def_readwrite("inertia_kgm2", &VehicleParams::inertia_kgm2,
                     "J about the centre of gravity, body frame [kg m^2], shape (3, 3)")
      .def_property_readonly(
          "rotor_positions_m",
          [](const VehicleParams& v) {
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> p(v.rotors.size(), 3);
            for (std::size_t i = 0; i < v.rotors.size(); ++i) p.row(i) = v.rotors[i].position_m;
            return p;
          },
          "rotor hubs in the body frame [m], shape (rotors, 3), counter-clockwise from the front")
      .def_readwrite("attitude_model", &VehicleParams::attitude_model)
      .def_readwrite("limits", &VehicleParams::limits)
      .def_readwrite("attitude_controller", &VehicleParams::attitude_controller)
      .def_property_readonly("hover_thrust_n", &VehicleParams::hover_thrust_n, "m g [N]")
      .def_property_readonly("max_rotor_thrust_n", &VehicleParams::max_rotor_thrust_n, "[N]")
      .def(
          "validate", [](const VehicleParams& v) { v.validate(v.name); },
          "Raises mavmpc.ConfigError naming the field, the value and the rule.")
      .def("__repr__", [](const VehicleParams& v) {
        return "VehicleParams(name='" + v.name + "', mass_kg=" + format_number(v.mass_kg) +
               ", layout=" + to_string(v.layout) + ")";
      });
}

void bind_plant_settings(py::module_& m) {
  SettingsClass<EstimatorErrorSettings>(
      m, "EstimatorErrorSettings",
      "Realism profile: coloured estimator error per world axis (docs/simulator.md).",
      "realism.estimator_error")
      .fields(EstimatorErrorSettings::fields())
      .finish<false>();
  SettingsClass<VibrationSettings>(m, "VibrationSettings",
                                   "Realism profile: rotor imbalance and its attitude error.",
                                   "realism.vibration")
      .fields(VibrationSettings::fields())
      .finish<false>();
  SettingsClass<MotorNoiseSettings>(m, "MotorNoiseSettings",
                                    "Realism profile: per-rotor multiplicative thrust noise.",
                                    "realism.motor_noise")
      .fields(MotorNoiseSettings::fields())
      .finish<false>();
  SettingsClass<RealismSettings>(
      m, "RealismSettings", "The realism profile (off by default; scenario `realism:`).", "sim")
      .fields(RealismSettings::fields())
      .field("estimator_error", &RealismSettings::estimator_error, "EstimatorErrorSettings")
      .field("vibration", &RealismSettings::vibration, "VibrationSettings")
      .field("motor_noise", &RealismSettings::motor_noise, "MotorNoiseSettings")
      .finish();

  SettingsClass<SimSettings>(m, "SimSettings", "Fixed-step plant integration.", "sim")
      .fields(SimSettings::fields())
      .field("realism", &SimSettings::realism, "RealismSettings (assign a whole one)")
      .finish()
      .def_property_readonly("step_s", &SimSettings::step_s, "1 / rate_hz [s]");

  SettingsClass<Gust>(m, "Gust", "A scripted 1-cos gust, world frame.", "gust")
      .fields(Gust::fields())
      .finish<false>();

  SettingsClass<WindSettings>(m, "WindSettings",
                              "Wind: constant mean, Gauss-Markov turbulence, gusts (world frame).",
                              "wind")
      .fields(WindSettings::fields())
      .field("gusts", &WindSettings::gusts, "list of Gust (assign a whole list)")
      .finish();
  enum_class(m, "TurbulenceModel", "The wind turbulence model (wind.hpp).", kTurbulenceModelNames);

  SettingsClass<OdometrySettings>(m, "OdometrySettings",
                                  "The odometry sensor: rate, latency, noise and bias (world "
                                  "frame for position and velocity, body for attitude and rate).",
                                  "sensor")
      .fields(OdometrySettings::fields())
      .finish();
}

void bind_controller_settings(py::module_& m) {
  enum_class(m, "InputReference", "The MPCs' input reference u_ref (mpc_cost.hpp).",
             kInputReferenceNames);
  enum_class(m, "TiltModel", "What the linear MPC's attitude rows stand for (lmpc.hpp).",
             kTiltModelNames);
  enum_class(m, "QpMethod", "The MPCs' QP path (qp_method.hpp).", kQpMethodNames);

  SettingsClass<LinearMpcSettings>(m, "LinearMpcSettings",
                                   "Settings of the linear MPC (paper §4); the scenario key "
                                   "`controller: lmpc:`. Weights are diagonals.",
                                   "lmpc")
      .fields(LinearMpcSettings::fields())
      .finish();

  enum_class(m, "IntegratorType", "Integration scheme of the NMPC's intervals.", kIntegratorNames);

  SettingsClass<NonlinearMpcSettings>(m, "NonlinearMpcSettings",
                                      "Settings of the nonlinear MPC (paper §5). In a scenario "
                                      "the horizon and weights are the linear MPC's; see "
                                      "nonlinear_mpc_settings_from().",
                                      "nmpc")
      .fields(NonlinearMpcSettings::fields())
      .finish();
  m.def("nonlinear_mpc_settings_from", &nonlinear_mpc_settings_from, py::arg("lmpc"),
        "NMPC settings with the linear MPC's horizon, weights, yaw gain and QP options.");

  SettingsClass<PidSettings>(m, "PidSettings", "Gains of the cascaded PID baseline (docs/pid.md).",
                             "pid")
      .fields(PidSettings::fields())
      .finish();

  SettingsClass<DisturbanceObserverSettings>(m, "DisturbanceObserverSettings",
                                             "Noise and limits of the disturbance observer (§6); "
                                             "standard deviations, forces in N (world frame).",
                                             "observer")
      .fields(DisturbanceObserverSettings::fields())
      .finish();

  SettingsClass<IntegralActionSettings>(m, "IntegralActionSettings",
                                        "Optional integral action on the position error.",
                                        "observer.integral")
      .fields(IntegralActionSettings::fields())
      .finish();

  SettingsClass<StaleStateWatchdogSettings>(m, "StaleStateWatchdogSettings",
                                            "The stale-state watchdog around every controller.",
                                            "watchdog")
      .fields(StaleStateWatchdogSettings::fields())
      .finish();

  SettingsClass<ReferenceGovernorSettings>(m, "ReferenceGovernorSettings",
                                           "The reference governor around every controller.",
                                           "reference_governor")
      .fields(ReferenceGovernorSettings::fields())
      .finish();
}

void bind_scenario(py::module_& m) {
  SettingsClass<SafetyLimits>(
      m, "SafetyLimits", "When a run counts as crashed (the scenario key `safety:`).", "safety")
      .fields(SafetyLimits::fields())
      .finish<false>();

  // The numbers of `faults.odometry` and `faults.model` (the lists and sub-sections are the
  // scenario file's); no keyword constructor: a scenario's faults are changed in place.
  SettingsClass<FaultSettings>(m, "FaultSettings",
                               "The scenario's `faults:` (docs/faults.md). The model scales make "
                               "the controllers and the observer believe a wrong vehicle; the "
                               "plant keeps the true one.",
                               "faults")
      .fields(FaultSettings::odometry_fields())
      .fields(FaultSettings::model_fields());

  py::class_<Scenario>(m, "Scenario",
                       "One closed-loop experiment (a file under config/scenarios/). Load with "
                       "mavmpc.load_scenario(); fields can be changed (copy() first to keep the "
                       "original) and are checked by validate() and by run().")
      .def(
          "copy", [](const Scenario& s) { return Scenario(s); }, "An independent copy.")
      .def_readwrite("name", &Scenario::name)
      .def_readwrite("description", &Scenario::description)
      .def_readonly("source", &Scenario::source, "the file it came from")
      .def_readonly("yaml_text", &Scenario::yaml_text,
                    "the YAML it was parsed from (a pickled Scenario is parsed from it again, "
                    "then the changed fields are set)")
      .def_readonly("base_dir", &Scenario::base_dir,
                    "the absolute folder its relative paths (vehicle, CSV) resolve against")
      .def_readwrite("vehicle", &Scenario::vehicle, "the airframe (plant and controllers)")
      .def_property_readonly(
          "trajectory",
          [](const Scenario& s) { return std::const_pointer_cast<Trajectory>(s.trajectory); },
          "the reference (world frame)")
      .def_readwrite("sim", &Scenario::sim)
      .def_readwrite("wind", &Scenario::wind)
      .def_readwrite("sensor", &Scenario::sensor)
      .def_readwrite("duration_s", &Scenario::duration_s, "simulated time [s]")
      .def_readwrite("seed", &Scenario::seed, "seeds wind, sensor noise and faults")
      .def_readwrite("control_rate_hz", &Scenario::control_rate_hz, "outer-loop rate [Hz]")
      .def_readwrite("metrics_start_s", &Scenario::metrics_start_s, "metrics window start [s]")
      .def_readwrite("reference_preview", &Scenario::reference_preview,
                     "controllers see the future reference (False: the set point held)")
      .def_readwrite("safety", &Scenario::safety)
      .def_readwrite("pid", &Scenario::pid)
      .def_readwrite("lmpc", &Scenario::lmpc)
      .def_readwrite("nmpc", &Scenario::nmpc)
      .def_readwrite("observer_enabled", &Scenario::observer_enabled)
      .def_readwrite("observer", &Scenario::observer)
      .def_readwrite("integral_action", &Scenario::integral_action)
      .def_readwrite("external_force_n", &Scenario::external_force_n,
                     "constant force on the plant, world frame [N]")
      .def_readwrite("watchdog", &Scenario::watchdog)
      .def_readwrite("reference_governor", &Scenario::reference_governor)
      .def_readwrite("faults", &Scenario::faults)
      .def("validate", &Scenario::validate,
           "Raises mavmpc.ConfigError naming the field, the value and the rule.")
      .def_property_readonly(
          "model_vehicle", [](const Scenario& s) { return model_vehicle(s.vehicle, s.faults); },
          "the vehicle the controllers believe in (the model faults applied)")
      .def("__repr__", [](const Scenario& s) {
        return "Scenario(name='" + s.name + "', duration_s=" + format_number(s.duration_s) +
               ", seed=" + std::to_string(s.seed) + ")";
      });

  m.def("_load_vehicle_file", &load_vehicle_file, py::arg("path"));
  m.def("_parse_vehicle_yaml", &parse_vehicle_yaml, py::arg("text"), py::arg("source"));
  m.def("_load_scenario_file", &load_scenario_file, py::arg("path"));
  m.def("_parse_scenario_yaml", &parse_scenario_yaml, py::arg("text"), py::arg("source"),
        py::arg("base_dir"));
}

}  // namespace

void bind_config(py::module_& m) {
  bind_vehicle(m);
  bind_plant_settings(m);
  bind_controller_settings(m);
  bind_scenario(m);
}

}  // namespace mavmpc::python
