"""mavmpc: model-predictive trajectory tracking for multirotors, from Python.

The C++ library underneath (mavmpc._mavmpc) does the work; this package adds the loaders that
take a path or a dict. Frames and units everywhere: world frame inertial with z up (gravity
-9.81 e_z m/s^2), body frame x forward, y left, z up, Euler angles ZYX (yaw, pitch, roll), SI
units (m, s, rad, N, kg); thrust commands in newtons.

    import mavmpc
    scenario = mavmpc.load_scenario("config/scenarios/step_x.yaml")
    results, log = mavmpc.run(scenario, "lmpc")      # the CLI's results.json and log.csv
    print(results["step"]["rise_time_s"], log["x_m"][-1])
"""

import json as _json
import os as _os
from collections.abc import Mapping as _Mapping

from ._mavmpc import *  # noqa: F401,F403  (the bound classes and functions)
from ._mavmpc import (ConfigError, _load_scenario_file, _load_vehicle_file,
                      _parse_scenario_yaml, _parse_vehicle_yaml)

DICT_SOURCE = "<dict>"


def _plain(value):
    """JSON-ready copy of a dict of settings: numpy arrays and scalars become lists and numbers."""
    if isinstance(value, _Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):  # numpy array or scalar
        return _plain(value.tolist())
    if isinstance(value, _os.PathLike):
        return _os.fspath(value)
    return value


def dict_to_yaml(data):
    """The YAML text a dict is validated as (JSON, which is YAML), one key per line.

    Errors about a dict name the source "<dict>" and the line of this text, and the key."""
    return _json.dumps(_plain(data), indent=1, allow_nan=False) + "\n"


def load_vehicle(source):
    """A VehicleParams from a vehicle file (path) or from a dict with the file's keys.

    Both are validated by the same C++ loader: an unknown key, a missing key, a wrong type or a
    value out of range raises mavmpc.ConfigError (a ValueError) whose message names the source
    (the file and line, or "<dict>" and the key), the key, the value and the rule."""
    if isinstance(source, _Mapping):
        return _parse_vehicle_yaml(dict_to_yaml(source), DICT_SOURCE)
    return _load_vehicle_file(_os.fspath(source))


def load_scenario(source, base_dir=None):
    """A Scenario from a scenario file (path) or from a dict with the file's keys.

    Relative paths inside it (the vehicle file, a CSV trajectory) are relative to the file's
    folder, or for a dict to base_dir (default: the current folder). Validated as
    load_vehicle() is; errors raise mavmpc.ConfigError with the C++ message."""
    if isinstance(source, _Mapping):
        base = _os.fspath(base_dir) if base_dir is not None else _os.getcwd()
        return _parse_scenario_yaml(dict_to_yaml(source), DICT_SOURCE, base)
    if base_dir is not None:
        raise TypeError("load_scenario: base_dir is only for a dict (a file's own folder is used)")
    return _load_scenario_file(_os.fspath(source))


def horizon_for(controller, trajectory, t0_s):
    """A ReferenceHorizon sized for `controller`, filled from `trajectory` at t0_s [s]."""
    h = controller.make_horizon()
    trajectory.sample_horizon(t0_s, h)
    return h
