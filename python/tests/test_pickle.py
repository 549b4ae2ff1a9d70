"""A Scenario survives pickle, copy.deepcopy and a trip to another process, with every field changed
from Python kept and the reference (a C++ trajectory) rebuilt from the YAML it came from."""

import copy
import multiprocessing
import os
import pickle

import numpy as np
import pytest

import mavmpc
from conftest import SCENARIOS, VEHICLES


def changed_scenario():
    """A shipped scenario with a field changed at each level the Python API reaches."""
    s = mavmpc.load_scenario(SCENARIOS / "aggressive_wind.yaml")
    s.duration_s = 3.0
    s.seed = 11
    s.vehicle.mass_kg *= 1.1
    s.vehicle.attitude_model.roll_time_constant_s = 0.21
    s.wind.mean_mps = np.array([2.0, -1.0, 0.0])
    gust = mavmpc.Gust()
    gust.start_s, gust.duration_s, gust.velocity_mps = 1.0, 0.5, np.array([0.0, 3.0, 0.0])
    s.wind.gusts = list(s.wind.gusts) + [gust]
    s.lmpc.q_position = np.array([70.0, 70.0, 90.0])
    s.safety.max_tilt_rad = 1.0
    s.faults.model_mass_scale = 0.95
    s.external_force_n = np.array([0.3, 0.0, 0.0])
    s.name = "changed"
    return s


def assert_same_run(a, b):
    results_a, log_a = mavmpc.run(a, "lmpc")
    results_b, log_b = mavmpc.run(b, "lmpc")
    assert results_a["rmse_m"] == results_b["rmse_m"]
    for key in ("x_m", "y_m", "z_m", "cmd_roll_rad", "cmd_thrust_n"):
        np.testing.assert_array_equal(log_a[key], log_b[key])


def test_pickle_keeps_every_changed_field_and_flies_the_same():
    s = changed_scenario()
    back = pickle.loads(pickle.dumps(s))
    assert back.name == "changed" and back.seed == 11 and back.duration_s == 3.0
    assert back.vehicle.mass_kg == s.vehicle.mass_kg
    assert back.vehicle.attitude_model.roll_time_constant_s == 0.21
    np.testing.assert_array_equal(back.wind.mean_mps, [2.0, -1.0, 0.0])
    assert len(back.wind.gusts) == len(s.wind.gusts)
    np.testing.assert_array_equal(back.wind.gusts[-1].velocity_mps, [0.0, 3.0, 0.0])
    np.testing.assert_array_equal(back.lmpc.q_position, [70.0, 70.0, 90.0])
    assert back.faults.model_mass_scale == 0.95
    assert back.source == s.source
    assert_same_run(s, back)
    # The changes mattered: the file as it is flies differently.
    fresh = mavmpc.load_scenario(SCENARIOS / "aggressive_wind.yaml")
    fresh.duration_s = 3.0
    assert mavmpc.run(fresh, "lmpc")[0]["rmse_m"] != mavmpc.run(back, "lmpc")[0]["rmse_m"]


def test_the_reference_is_rebuilt_from_the_yaml():
    s = mavmpc.load_scenario(SCENARIOS / "takeoff_mission_land.yaml")
    back = copy.deepcopy(s)
    for t in np.linspace(0.0, s.duration_s, 37):
        a, b = s.trajectory.sample(t), back.trajectory.sample(t)
        np.testing.assert_array_equal(a.position_m, b.position_m)
        np.testing.assert_array_equal(a.velocity_mps, b.velocity_mps)
    s.duration_s = back.duration_s = 4.0
    assert_same_run(s, back)


def test_a_dict_scenario_pickles_and_finds_its_files_from_another_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(VEHICLES)
    s = mavmpc.load_scenario({"vehicle": "neo.yaml", "duration_s": 2.0,
                              "trajectory": {"type": "hover", "position_m": [0, 0, 1]}})
    assert os.path.isabs(s.base_dir)
    data = pickle.dumps(s)
    monkeypatch.chdir(tmp_path)  # "neo.yaml" is not here: the absolute base_dir finds it
    back = pickle.loads(data)
    assert back.source == mavmpc.DICT_SOURCE
    assert_same_run(s, back)


def test_enums_and_optional_fields_survive():
    s = mavmpc.load_scenario(SCENARIOS / "hover_wind.yaml")
    s.lmpc.input_reference = mavmpc.InputReference.trajectory
    s.safety.min_altitude_m = None
    back = pickle.loads(pickle.dumps(s))
    assert back.lmpc.input_reference == mavmpc.InputReference.trajectory
    assert back.safety.min_altitude_m is None
    back.safety.min_altitude_m = 0.25
    assert pickle.loads(pickle.dumps(back)).safety.min_altitude_m == 0.25


def test_a_whole_vehicle_assigned_is_refused_by_name_and_deepcopy_keeps_it():
    s = mavmpc.load_scenario(SCENARIOS / "hover_wind.yaml")  # the hexacopter NEO
    s.vehicle = mavmpc.load_vehicle(VEHICLES / "quad_x.yaml")
    # Its layout and rotors are no field Python sets: a pickle would bring the NEO's back.
    with pytest.raises(pickle.PicklingError, match="scenario.vehicle.layout"):
        pickle.dumps(s)
    # A copy in this process is the C++ object copied whole.
    same = copy.deepcopy(s)
    assert str(same.vehicle.layout) == "quad_x"
    np.testing.assert_array_equal(same.vehicle.rotor_positions_m, s.vehicle.rotor_positions_m)


def run_in_child(scenario):
    results, _ = mavmpc.run(scenario, "nmpc")
    return results["rmse_m"]


def test_a_scenario_goes_to_another_process():
    s = changed_scenario()
    s.duration_s = 1.5
    context = multiprocessing.get_context("spawn")  # a fresh interpreter: only the pickle travels
    with context.Pool(1) as pool:
        remote = pool.map(run_in_child, [s])[0]
    assert remote == run_in_child(s)


