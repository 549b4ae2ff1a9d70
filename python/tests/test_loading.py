"""Loading vehicles and scenarios from files and dicts: the C++ validation, ConfigError."""

import re

import pytest

import mavmpc
from conftest import SCENARIOS, VEHICLES

STEP_X = {  # config/scenarios/step_x.yaml as a dict
    "description": "2 m step in x at t = 2 s (paper Fig. 5-6)",
    "vehicle": "../vehicles/neo.yaml",
    "duration_s": 12,
    "seed": 1,
    "control_rate_hz": 100,
    "reference_preview": False,
    "trajectory": {"type": "step", "position_m": [0, 0, 1], "yaw_deg": 0,
                   "amplitude_m": [2, 0, 0], "step_time_s": 2},
    "sensor": {"rate_hz": 100, "latency_s": 0.005, "position_noise_m": 0.002,
               "velocity_noise_mps": 0.01},
}


def without_source(message):
    """The message after its '<source>:<line>: ' prefix."""
    return re.sub(r"^[^:]*:\d+: ", "", message)


def test_config_error_is_a_value_error():
    assert issubclass(mavmpc.ConfigError, ValueError)


def test_file_error_names_file_line_and_key(tmp_path):
    path = tmp_path / "typo.yaml"
    text = (SCENARIOS / "step_x.yaml").read_text().replace("vehicle: ../vehicles/neo.yaml",
                                                             f"vehicle: {VEHICLES / 'neo.yaml'}")
    lines = text.splitlines()
    line = next(i for i, l in enumerate(lines) if l.startswith("duration_s:")) + 1
    path.write_text(text.replace("duration_s:", "durration_s:"))
    with pytest.raises(mavmpc.ConfigError) as e:
        mavmpc.load_scenario(path)
    assert str(e.value).startswith(f"{path}:")
    assert str(e.value).endswith(f"missing required key 'duration_s'; found unknown key "
                                 f"'durration_s' on line {line}: a typo?")
    # An optional key misspelt: the line and the allowed keys.
    path.write_text(text.replace("control_rate_hz:", "control_rate:"))
    line = next(i for i, l in enumerate(lines) if l.startswith("control_rate_hz:")) + 1
    with pytest.raises(mavmpc.ConfigError) as e:
        mavmpc.load_scenario(path)
    assert str(e.value).startswith(f"{path}:{line}: unknown key 'control_rate'; allowed here: ")
    assert "control_rate_hz" in str(e.value)


def test_vehicle_value_out_of_range_names_line_value_and_rule(tmp_path):
    text = (VEHICLES / "neo.yaml").read_text()
    lines = text.splitlines()
    line = next(i for i, l in enumerate(lines) if l.startswith("mass_kg:")) + 1
    path = tmp_path / "neo_bad.yaml"
    path.write_text(re.sub(r"(?m)^mass_kg:.*$", "mass_kg: -3", text))
    with pytest.raises(ValueError) as e:
        mavmpc.load_vehicle(path)
    msg = str(e.value)
    assert msg.startswith(f"{path}:{line}: "), msg
    assert "mass_kg" in msg and "-3" in msg and "must be in (0, 1000]" in msg


def test_missing_file():
    with pytest.raises(mavmpc.ConfigError, match="no_such.yaml: cannot open"):
        mavmpc.load_vehicle("no_such.yaml")


def test_dict_gives_the_same_scenario_as_the_file():
    from_file = mavmpc.load_scenario(SCENARIOS / "step_x.yaml")
    from_dict = mavmpc.load_scenario(STEP_X, base_dir=SCENARIOS)
    assert from_dict.source == "<dict>"
    for field in ("duration_s", "seed", "control_rate_hz", "reference_preview",
                  "metrics_start_s"):
        assert getattr(from_dict, field) == getattr(from_file, field)
    assert from_dict.vehicle.mass_kg == from_file.vehicle.mass_kg
    for t in (0.0, 1.99, 2.0, 5.0):
        assert (from_dict.trajectory.sample(t).position_m
                == from_file.trajectory.sample(t).position_m).all()
    a, _ = mavmpc.run(from_file, "lmpc")
    b, _ = mavmpc.run(from_dict, "lmpc")
    assert a["rmse_m"] == b["rmse_m"] and a["step"] == b["step"]


@pytest.mark.parametrize("change,key", [
    ({"durration_s": 12}, "durration_s"),
    ({"trajectory": dict(STEP_X["trajectory"], amplitude=[1, 0, 0])}, "amplitude"),
])
def test_dict_errors_have_the_file_errors_message(tmp_path, change, key):
    bad = dict(STEP_X, vehicle=str(VEHICLES / "neo.yaml"), **change)
    with pytest.raises(mavmpc.ConfigError) as from_dict:
        mavmpc.load_scenario(bad)
    assert str(from_dict.value).startswith("<dict>:")
    # The same scenario as a file (JSON is YAML) fails with the same message after the source.
    path = tmp_path / "bad.yaml"
    path.write_text(mavmpc.dict_to_yaml(bad))
    with pytest.raises(mavmpc.ConfigError) as from_file:
        mavmpc.load_scenario(path)
    assert str(from_file.value).startswith(f"{path}:")
    assert without_source(str(from_dict.value)) == without_source(str(from_file.value))
    assert f"'{key}" in str(from_dict.value) or f".{key}'" in str(from_dict.value)


def test_dict_value_error_names_key_value_and_rule():
    with pytest.raises(mavmpc.ConfigError) as e:
        mavmpc.load_scenario(dict(STEP_X, control_rate_hz=-5), base_dir=SCENARIOS)
    assert "control_rate_hz" in str(e.value) and "-5" in str(e.value)


def test_vehicle_from_dict_with_numpy_values():
    import numpy as np
    v = mavmpc.load_vehicle(VEHICLES / "quad_x.yaml")
    d = {"name": "q", "mass_kg": np.float64(1.5)}
    with pytest.raises(mavmpc.ConfigError) as e:
        mavmpc.load_vehicle(d)  # incomplete: the loader says which key is missing
    assert "<dict>" in str(e.value) and "missing" in str(e.value)
    assert v.mass_kg > 0


def test_scenario_fields_are_checked_by_validate_and_run():
    s = mavmpc.load_scenario(SCENARIOS / "step_x.yaml")
    s.duration_s = -1
    with pytest.raises(mavmpc.ConfigError, match="duration_s"):
        s.validate()
    with pytest.raises(mavmpc.ConfigError, match="duration_s"):
        mavmpc.run(s, "lmpc")
