"""Settings objects: the C++ fields, defaults and validation, with the C++ messages."""

import numpy as np
import pytest

import mavmpc
from conftest import SCENARIOS, VEHICLES

SETTINGS = [mavmpc.LinearMpcSettings, mavmpc.NonlinearMpcSettings, mavmpc.PidSettings,
            mavmpc.DisturbanceObserverSettings, mavmpc.IntegralActionSettings,
            mavmpc.SimSettings, mavmpc.WindSettings, mavmpc.OdometrySettings,
            mavmpc.StaleStateWatchdogSettings, mavmpc.ReferenceGovernorSettings]


@pytest.mark.parametrize("cls", SETTINGS)
def test_defaults_are_valid_and_fields_are_listed(cls):
    s = cls()
    s.validate()
    assert len(cls.fields) >= 1
    for name in cls.fields:
        assert hasattr(s, name)
    assert repr(s).startswith(cls.__name__ + "(")


@pytest.mark.parametrize("cls", SETTINGS)
def test_unknown_keyword_lists_the_allowed_fields(cls):
    with pytest.raises(mavmpc.ConfigError) as e:
        cls(no_such_setting=1)
    assert f"unknown setting 'no_such_setting'; allowed: {cls.fields[0]}" in str(e.value)


def test_unknown_attribute_cannot_be_set():
    s = mavmpc.LinearMpcSettings()
    with pytest.raises(AttributeError):
        s.horizon_step = 30  # a typo must not pass silently


S = mavmpc


@pytest.mark.parametrize("cls,kwargs,message", [
    (S.LinearMpcSettings, {"horizon_steps": 0},
     "lmpc: 'horizon_steps' = 0: must be in [1, 200]"),
    (S.LinearMpcSettings, {"dt_s": 0.0}, "lmpc: 'dt_s' = 0"),
    (S.LinearMpcSettings, {"r_command": [25, 0, 1]}, "r_command"),
    (S.NonlinearMpcSettings, {"trust_region_angle_rad": 0.0},
     "nmpc: 'trust_region_angle_rad' = 0"),
    (S.NonlinearMpcSettings, {"sqp_iterations": 0}, "nmpc: 'sqp_iterations' = 0"),
    (S.PidSettings, {"tilt_max_rad": -0.1}, "pid: 'tilt_max_deg' = -5.7"),
    (S.DisturbanceObserverSettings, {"position_noise_m": -1.0},
     "observer: 'position_noise_m' = -1"),
    (S.SimSettings, {"rate_hz": 5.0}, "sim: 'rate_hz' = 5"),
    (S.WindSettings, {"turbulence_intensity_mps": -1.0}, "turbulence_intensity_mps"),
    (S.OdometrySettings, {"rate_hz": 0.0}, "sensor: 'rate_hz' = 0"),
])
def test_out_of_range_values_raise_the_cxx_message(cls, kwargs, message):
    with pytest.raises(mavmpc.ConfigError) as e:
        cls(**kwargs)
    assert message in str(e.value)


def test_values_given_are_kept():
    s = mavmpc.LinearMpcSettings(horizon_steps=30, q_position=np.array([1.0, 2.0, 3.0]),
                                 deadline_us=500.0)
    assert s.horizon_steps == 30 and s.deadline_us == 500.0
    np.testing.assert_array_equal(s.q_position, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError):
        s.q_position[0] = 7.0  # a read-only view: assign the whole vector
    s.q_position = [7.0, 2.0, 3.0]
    assert s.q_position[0] == 7.0
    n = mavmpc.nonlinear_mpc_settings_from(s)
    assert n.horizon_steps == 30 and n.q_position[0] == 7.0


def test_wrong_shape_or_type_is_rejected():
    s = mavmpc.LinearMpcSettings()
    with pytest.raises(TypeError):
        s.q_position = [1.0, 2.0]
    with pytest.raises(TypeError):
        s.horizon_steps = "twenty"


def test_controllers_validate_settings_changed_after_construction():
    v = mavmpc.load_vehicle(VEHICLES / "neo.yaml")
    s = mavmpc.LinearMpcSettings()
    s.horizon_steps = 500
    with pytest.raises(mavmpc.ConfigError, match="'horizon_steps' = 500"):
        mavmpc.LinearMpc(v, s)
    n = mavmpc.NonlinearMpcSettings()
    n.integrator_substeps = 0
    with pytest.raises(mavmpc.ConfigError, match="integrator_substeps"):
        mavmpc.NonlinearMpc(v, n)
    p = mavmpc.PidSettings()
    p.max_vertical_speed_mps = -1.0
    with pytest.raises(mavmpc.ConfigError, match="max_vertical_speed_mps"):
        mavmpc.PidController(v, p)
    o = mavmpc.DisturbanceObserverSettings()
    o.max_gap_s = 0.0
    with pytest.raises(mavmpc.ConfigError, match="max_gap_s"):
        mavmpc.DisturbanceObserver(v, o)


def test_vehicle_validation():
    v = mavmpc.load_vehicle(VEHICLES / "neo.yaml")
    v.validate()
    v.mass_kg = 100.0  # hover thrust beyond the thrust limit
    with pytest.raises(mavmpc.ConfigError, match="mass_kg|thrust"):
        v.validate()
    with pytest.raises(mavmpc.ConfigError):
        mavmpc.LinearMpc(v, mavmpc.LinearMpcSettings())


def test_scenario_settings_are_the_files():
    s = mavmpc.load_scenario(SCENARIOS / "hover_wind.yaml")
    np.testing.assert_array_equal(s.wind.mean_mps, [11.0, 0.0, 0.0])
    assert s.wind.turbulence_intensity_mps == 1.0
    assert s.metrics_start_s == 10.0
    assert s.lmpc.horizon_steps == 20 and s.lmpc.dt_s == 0.1
    s.lmpc.horizon_steps = 25  # nested settings are edited in place
    assert s.lmpc.horizon_steps == 25


def test_input_reference_is_bound_for_both_mpcs_with_the_papers_default():
    for cls in (mavmpc.LinearMpcSettings, mavmpc.NonlinearMpcSettings):
        assert cls().input_reference == mavmpc.InputReference.steady_state
        s = cls(input_reference=mavmpc.InputReference.trajectory)
        assert s.input_reference == mavmpc.InputReference.trajectory
        with pytest.raises(TypeError):
            cls(input_reference="dynamic")


@pytest.mark.parametrize("enum, value, text, printed", [
    (mavmpc.ControllerStatus, mavmpc.ControllerStatus.stale_state, "stale_state", "stale_state"),
    (mavmpc.ObserverStatus, mavmpc.ObserverStatus.rejected_outlier, "rejected_outlier",
     "rejected_outlier"),
    (mavmpc.FrameLayout, mavmpc.FrameLayout.hexa_x, "hexa_x", "hexa_x"),
    (mavmpc.InputReference, mavmpc.InputReference.steady_state, "steady_state",
     "InputReference.steady_state"),
])
def test_enum_name_is_a_string_and_str_is_the_files_spelling(enum, value, text, printed):
    # A value's name is a str property, as for every pybind11 enum (it was a method when
    # __str__ was added with py::prepend()); str() is the spelling in the YAML files.
    assert value.name == text
    assert enum.__members__[text] == value
    assert str(value) == printed
