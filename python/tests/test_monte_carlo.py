"""examples/python/monte_carlo.py on a LocalCluster of 2 workers, small (about 15-30 s, most of
it starting the cluster)."""

import importlib.util
import json
import math
import sys

import pytest

import mavmpc
from conftest import SCENARIOS, SOURCE_DIR

pytest.importorskip("dask.distributed")


def load_example():
    spec = importlib.util.spec_from_file_location(
        "monte_carlo", SOURCE_DIR / "examples" / "python" / "monte_carlo.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["monte_carlo"] = module  # so that cloudpickle can ship it to the workers
    spec.loader.exec_module(module)
    return module


def test_sweep_on_a_local_cluster_of_two_workers(tmp_path):
    mc = load_example()
    out = tmp_path / "mc"
    rows, summary = mc.main(["--samples", "6", "--batch", "2", "--workers", "2",
                             "--duration", "4", "--controllers", "lmpc,pid",
                             "--scenario", str(SCENARIOS / "hover_wind.yaml"),
                             "--out", str(out)])
    assert len(rows) == 12
    assert [(r["sample"], r["controller"]) for r in rows[:4]] == \
        [(0, "lmpc"), (0, "pid"), (1, "lmpc"), (1, "pid")]
    for r in rows:
        assert mc.MASS_SCALE[0] <= r["mass_scale"] <= mc.MASS_SCALE[1]
        assert mc.TIME_CONSTANT_SCALE[0] <= r["time_constant_scale"] <= mc.TIME_CONSTANT_SCALE[1]
        assert math.hypot(r["wind_x_mps"], r["wind_y_mps"]) <= mc.WIND_SPEED_MPS[1]
        assert r["rmse_m"] is not None and r["rmse_m"] >= 0
    assert len({r["seed"] for r in rows}) == 6  # one seed per sample
    # What a worker computed is what this process computes for the same sample.
    r = rows[3]
    here = mc.run_sample(str(SCENARIOS / "hover_wind.yaml"), mc.draw_sample(2026, 1), ["pid"],
                         4.0)[0]
    assert here["rmse_m"] == r["rmse_m"] and here["max_error_m"] == r["max_error_m"]
    # The samples differ, so the runs differ.
    assert len({r["rmse_m"] for r in rows}) == 12
    with open(out / "summary.json") as f:
        s = json.load(f)
    assert s["controllers"]["lmpc"]["runs"] == 6
    assert (out / "samples.csv").read_text().count("\n") == 13


def test_draws_do_not_depend_on_batching():
    mc = load_example()
    assert mc.draw_sample(5, 3) == mc.draw_sample(5, 3)
    assert mc.draw_sample(5, 3) != mc.draw_sample(5, 4)
    scenario = mc.make_scenario(str(SCENARIOS / "step_x.yaml"), mc.draw_sample(5, 3), 2.0)
    scenario.validate()
    assert scenario.faults.model_mass_scale == mc.draw_sample(5, 3)["mass_scale"]
    assert mc._base_scenario(str(SCENARIOS / "step_x.yaml")).faults.model_mass_scale == 1.0
