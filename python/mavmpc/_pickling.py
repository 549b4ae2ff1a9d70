"""Copying and pickling of Scenario (copy, pickle, multiprocessing, dask).

copy.copy and copy.deepcopy are Scenario.copy(): the C++ object copied whole.

A pickle has to be rebuilt in another process, where only bytes arrive. A Scenario holds its
reference as a C++ trajectory object, which has no serialised form of its own, and settings the
Python API does not show (the initial state, the predictor, the ground, attitude_model.delay_s...).
Both are fixed by the YAML it was loaded from, which the Scenario keeps (yaml_text, base_dir).
So a pickle is that text plus the value of every field the Python API can change; unpickling
parses the text again (reading the vehicle and CSV files it names, by absolute path) and then
sets each of those fields, recursively into the settings objects, to the pickled value.

What that cannot carry is a field the API does not show that differs from the YAML's, which
happens when a whole settings object is assigned (s.vehicle = load_vehicle(...)). Pickling
rebuilds the scenario at once and compares everything the API shows, read-only properties (a
vehicle's layout, arm length and rotors) included; a difference raises pickle.PicklingError
naming the field, instead of sending a scenario that is not the one the user has.
"""

import copyreg
import math
import pickle

import numpy

from . import _mavmpc

# Properties that are not state: the reference (rebuilt from the text, which Python cannot change)
# and the vehicle the controllers believe in (derived from vehicle and faults, compared there).
_DERIVED = {"trajectory", "model_vehicle"}


def _is_enum(value):
    return hasattr(type(value), "__members__")


def _is_bound_object(value):
    """An instance of one of the extension's settings classes (not an enum)."""
    return type(value).__module__ == _mavmpc.__name__ and not _is_enum(value)


def _properties(cls, writable_only):
    names = []
    for klass in cls.__mro__:
        for name, attr in vars(klass).items():
            if (isinstance(attr, property) and name not in names and name not in _DERIVED
                    and not name.startswith("_") and (attr.fset is not None or not writable_only)):
                names.append(name)
    return names


def _capture(value):
    if _is_enum(value):
        return ("enum", type(value), int(value))
    if _is_bound_object(value):
        return ("object", type(value), _fields_state(value))
    if isinstance(value, list):
        return ("list", [_capture(item) for item in value])
    if isinstance(value, numpy.ndarray):
        return ("value", value.copy())
    return ("value", value)


def _fields_state(obj):
    return {name: _capture(getattr(obj, name)) for name in _properties(type(obj), True)}


def _rebuild(captured):
    kind = captured[0]
    if kind == "enum":
        return captured[1](captured[2])
    if kind == "object":  # an element of a list (a Gust): every field of it is writable
        obj = captured[1]()
        _apply(obj, captured[2])
        return obj
    if kind == "list":
        return [_rebuild(item) for item in captured[1]]
    return captured[1]


def _apply(obj, state):
    for name, captured in state.items():
        if captured[0] == "object":
            # In place: the parsed object's fields the API does not show stay as parsed.
            _apply(getattr(obj, name), captured[2])
        else:
            setattr(obj, name, _rebuild(captured))


def _first_difference(a, b, path):
    """The path of the first value the API shows that differs between a and b, else None."""
    if _is_bound_object(a) and not _is_enum(a):
        if type(a) is not type(b):
            return path
        for name in _properties(type(a), False):
            found = _first_difference(getattr(a, name), getattr(b, name), f"{path}.{name}")
            if found:
                return found
        return None
    if isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            return path
        for i, (x, y) in enumerate(zip(a, b)):
            found = _first_difference(x, y, f"{path}[{i}]")
            if found:
                return found
        return None
    if isinstance(a, numpy.ndarray):
        same = isinstance(b, numpy.ndarray) and numpy.array_equal(a, b, equal_nan=True)
        return None if same else path
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return None
    return None if a == b else path


def _rebuild_scenario(yaml_text, source, base_dir, state):
    scenario = _mavmpc._parse_scenario_yaml(yaml_text, source, base_dir)
    _apply(scenario, state)
    return scenario


def _reduce_scenario(scenario):
    if not scenario.yaml_text:
        raise pickle.PicklingError(
            f"Scenario '{scenario.name}' cannot be pickled: it keeps no YAML text to parse again "
            f"(load it with mavmpc.load_scenario())")
    args = (scenario.yaml_text, scenario.source, scenario.base_dir, _fields_state(scenario))
    rebuilt = _rebuild_scenario(*args)
    differs = _first_difference(scenario, rebuilt, "scenario")
    if differs:
        raise pickle.PicklingError(
            f"Scenario '{scenario.name}' cannot be pickled as it is: {differs} would come back "
            f"as the YAML it was loaded from ({scenario.source}) gives it, not as it is now. A "
            f"pickle keeps the YAML and the fields Python can set, and a whole settings object "
            f"was assigned (e.g. scenario.vehicle = ...), which brings fields Python cannot set. "
            f"Change fields in place, or load a scenario file or dict that names what you want")
    return (_rebuild_scenario, args)


copyreg.pickle(_mavmpc.Scenario, _reduce_scenario)
setattr(_mavmpc.Scenario, "__copy__", lambda self: self.copy())
setattr(_mavmpc.Scenario, "__deepcopy__", lambda self, memo: self.copy())
