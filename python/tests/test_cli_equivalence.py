"""mavmpc.run from Python against `mavmpc run` of the same build on the same scenario and seed:
every figure of results.json equal to the last digit (solve times are wall times and differ),
every log.csv column equal to its printed precision."""

import csv
import json
import subprocess

import numpy as np
import pytest

import mavmpc
from conftest import SCENARIOS

TIMING_KEYS = {"solve_time_us"}


def cli_run(cli, tmp_path, scenario, controller, extra=()):
    out = tmp_path / f"cli_{controller}"
    subprocess.run([cli, "run", "--scenario", str(scenario), "--controller", controller,
                    "--out", str(out), "--quiet", *extra], check=True, timeout=300)
    with open(out / "results.json") as f:
        results = json.load(f)
    with open(out / "log.csv") as f:
        rows = list(csv.reader(f))
    return results, rows[0], rows[1:]


def assert_same_results(py, cli):
    assert set(py) == set(cli)
    for key in cli:
        if key in TIMING_KEYS:
            assert set(py[key]) == set(cli[key])
            continue
        assert py[key] == cli[key], key  # exact: both are the shortest round-trip doubles


def decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


def assert_log_matches_csv(log, header, rows):
    assert list(log) == header  # same columns, same order
    assert all(len(log[c]) == len(rows) for c in header)
    for j, name in enumerate(header):
        column = [r[j] for r in rows]
        if name == "status":
            assert list(log[name]) == column
        elif name == "solve_time_us":
            assert log[name].dtype == np.float64 and (log[name] >= 0).all()
        else:
            printed = np.array(column, dtype=float)
            tol = 0.5 * 10.0 ** -decimals(column[0]) + 1e-12
            err = np.abs(log[name] - printed)
            assert err.max() <= tol, (name, err.max(), tol)


@pytest.mark.parametrize("controller", ["lmpc", "nmpc", "pid"])
def test_step_by_name_equals_cli(cli, tmp_path, controller):
    path = SCENARIOS / "step_x.yaml"
    cli_results, header, rows = cli_run(cli, tmp_path, path, controller)
    results, log = mavmpc.run(mavmpc.load_scenario(path), controller)
    assert_same_results(results, cli_results)
    assert_log_matches_csv(log, header, rows)
    assert results["step"]["rise_time_s"] > 1.0  # a real step was flown
    assert not results["crashed"]


@pytest.mark.parametrize("controller", ["lmpc", "nmpc"])
def test_step_with_controller_object_equals_cli(cli, tmp_path, controller):
    path = SCENARIOS / "step_x.yaml"
    cli_results, _, _ = cli_run(cli, tmp_path, path, controller)
    s = mavmpc.load_scenario(path)
    c = (mavmpc.LinearMpc(s.model_vehicle, s.lmpc) if controller == "lmpc"
         else mavmpc.NonlinearMpc(s.model_vehicle, s.nmpc))
    results, _ = mavmpc.run(s, c)
    assert_same_results(results, cli_results)


def test_seed_and_duration_overrides_equal_cli(cli, tmp_path):
    path = SCENARIOS / "hover_wind.yaml"
    cli_results, _, _ = cli_run(cli, tmp_path, path, "lmpc", ["--seed", "7", "--duration", "6"])
    s = mavmpc.load_scenario(path)
    s.seed = 7
    s.duration_s = 6.0
    s.metrics_start_s = min(s.metrics_start_s, 0.5 * 6.0)  # what the CLI's --duration does
    results, _ = mavmpc.run(s, "lmpc")
    assert results["seed"] == 7
    assert_same_results(results, cli_results)
    other, _ = mavmpc.run(mavmpc.load_scenario(path).copy(), "lmpc")
    assert other["rmse_m"] != results["rmse_m"]  # the seed and duration did change the run


def test_run_writes_files_only_when_asked(cli, tmp_path):
    s = mavmpc.load_scenario(SCENARIOS / "step_x.yaml")
    s.duration_s = 3.0
    before = set(tmp_path.iterdir())
    mavmpc.run(s, "pid")
    assert set(tmp_path.iterdir()) == before
    out = tmp_path / "py_out"
    results, _ = mavmpc.run(s, "pid", out=str(out))
    with open(out / "results.json") as f:
        written = json.load(f)
    assert_same_results(written, results)
    assert (out / "log.csv").read_text().startswith("time_s,x_m,")


def test_compare_returns_the_comparison_json(tmp_path):
    scenarios = [mavmpc.load_scenario(SCENARIOS / "step_x.yaml")]
    scenarios[0].duration_s = 4.0
    results, logs = mavmpc.compare(scenarios, ["pid", "lmpc"], seeds=2, threads=2)
    assert set(results) == {"runs", "aggregates"}
    assert [(r["controller"], r["seed"]) for r in results["runs"]] == \
        [("pid", 1), ("pid", 2), ("lmpc", 1), ("lmpc", 2)]
    assert len(logs) == 4 and all(len(l["time_s"]) == 400 for l in logs)
    # Each compared run is the single run with that seed.
    s = scenarios[0].copy()
    s.seed = 2
    single, _ = mavmpc.run(s, "lmpc")
    assert results["runs"][3]["rmse_m"] == single["rmse_m"]
    agg = {a["controller"]: a for a in results["aggregates"]}
    assert agg["lmpc"]["runs"] == 2
    assert not any(tmp_path.iterdir())
    with pytest.raises(mavmpc.ConfigError, match="unknown controller 'mpc'"):
        mavmpc.compare(scenarios, ["mpc"])
