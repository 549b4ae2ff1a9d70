#!/usr/bin/env python3
"""Monte Carlo robustness sweep of mavmpc's controllers on dask.distributed.

Each sample draws a model error and a wind, and flies one scenario with every controller:

  * the mass, the attitude time constants tau and the attitude gains k that the controllers and
    the observer believe in, as a factor of the plant's (the scenario's `faults: model:` keys
    mass_scale, time_constant_scale, gain_scale; the plant keeps the vehicle file);
  * a mean wind of random speed and heading in the horizontal plane, with random turbulence;
  * the seed of the wind and sensor noise.

The runs go to a dask.distributed cluster: a LocalCluster on this machine by default (one
single-threaded worker process per core), or an existing cluster with --scheduler ADDRESS
(every worker needs `import mavmpc` to work: the package installed with pip, see the README).
Samples are drawn from numpy's generator seeded with (--seed, sample index), so a sweep is
reproducible whatever the cluster and the batch size.

  python examples/python/monte_carlo.py --samples 2000 --out out/monte_carlo
  python3 examples/python/monte_carlo.py --scheduler tcp://10.0.0.5:8786 --samples 5000

prints a table per controller (runs, crashes, RMSE and max-error percentiles) and, with --out,
writes samples.csv (one row per run: the sample's parameters and the run's figures) and
summary.json.
"""

import argparse
import csv
import json
import math
import os
import sys
import time
from typing import Any, Dict

import numpy as np

DEFAULT_SCENARIO = "scenarios/step_x.yaml"  # shipped with the package: mavmpc.data_path()

# Ranges of the uniform draws (the fault keys allow [0.5, 2]).
MASS_SCALE = (0.8, 1.2)
TIME_CONSTANT_SCALE = (0.7, 1.3)
GAIN_SCALE = (0.8, 1.2)
WIND_SPEED_MPS = (0.0, 12.0)
TURBULENCE_MPS = (0.0, 1.5)


def draw_sample(base_seed, index):
    """The parameters of sample `index` (independent of how samples are batched)."""
    rng = np.random.default_rng([base_seed, index])
    speed = rng.uniform(*WIND_SPEED_MPS)
    heading = rng.uniform(0.0, 2.0 * math.pi)
    return {
        "sample": index,
        "seed": int(rng.integers(1, 2**31)),
        "mass_scale": float(rng.uniform(*MASS_SCALE)),
        "time_constant_scale": float(rng.uniform(*TIME_CONSTANT_SCALE)),
        "gain_scale": float(rng.uniform(*GAIN_SCALE)),
        "wind_x_mps": float(speed * math.cos(heading)),
        "wind_y_mps": float(speed * math.sin(heading)),
        "turbulence_mps": float(rng.uniform(*TURBULENCE_MPS)),
    }


_BASE_SCENARIOS = {}  # per process (a plain dict: it travels to the workers with the functions)


def _base_scenario(path):
    if path not in _BASE_SCENARIOS:
        import mavmpc
        _BASE_SCENARIOS[path] = mavmpc.load_scenario(path)
    return _BASE_SCENARIOS[path]


def make_scenario(path, sample, duration_s=None):
    """The base scenario with the sample's model error, wind and seed (validated by run)."""
    s = _base_scenario(path).copy()
    s.seed = sample["seed"]
    s.faults.model_mass_scale = sample["mass_scale"]
    s.faults.model_time_constant_scale = sample["time_constant_scale"]
    s.faults.model_gain_scale = sample["gain_scale"]
    s.wind.mean_mps = np.array([sample["wind_x_mps"], sample["wind_y_mps"], 0.0])
    s.wind.turbulence_intensity_mps = sample["turbulence_mps"]
    if duration_s is not None:
        s.duration_s = duration_s
        s.metrics_start_s = min(s.metrics_start_s, 0.5 * duration_s)
    return s


def run_sample(path, sample, controllers, duration_s=None):
    """Flies one sample with every controller; one row per controller."""
    import mavmpc
    rows = []
    for name in controllers:
        results, _ = mavmpc.run(make_scenario(path, sample, duration_s), name)
        step = results["step"] or {}
        rows.append(dict(sample, controller=name,
                         rmse_m=results["rmse_m"]["xyz"],
                         max_error_m=results["max_error_m"],
                         max_altitude_error_m=results["max_altitude_error_m"],
                         rise_time_s=step.get("rise_time_s"),
                         overshoot_pct=step.get("overshoot_pct"),
                         saturation_fraction=results["saturation_fraction"],
                         solver_failures=results["solver_failures"],
                         crashed=results["crashed"],
                         crash_reason=results["crash_reason"]))
    return rows


def run_batch(path, samples, controllers, duration_s=None):
    rows = []
    for sample in samples:
        rows.extend(run_sample(path, sample, controllers, duration_s))
    return rows


def summarise(rows, controllers):
    """Per controller: runs, crashes and percentiles of the figures over the runs that flew."""
    out = {}
    for name in controllers:
        mine = [r for r in rows if r["controller"] == name]
        flown = [r for r in mine if not r["crashed"]]
        entry: Dict[str, Any] = {"runs": len(mine), "crashed": len(mine) - len(flown)}
        for key in ("rmse_m", "max_error_m", "max_altitude_error_m", "rise_time_s",
                    "overshoot_pct"):
            values = np.array([r[key] for r in flown if r[key] is not None], dtype=float)
            entry[key] = ({"p50": float(np.percentile(values, 50)),
                           "p95": float(np.percentile(values, 95)),
                           "max": float(values.max())} if values.size else None)
        out[name] = entry
    return out


def print_summary(summary):
    print(f"{'controller':10} {'runs':>5} {'crashed':>7} {'rmse p50':>9} {'p95':>7} "
          f"{'max err p50':>11} {'p95':>7} {'alt err p95':>11}  [cm]"
          f"{'rise p50':>10} {'p95':>5} [s] {'overshoot p95 [%]':>17}")
    for name, e in summary.items():
        r, m, z = e["rmse_m"], e["max_error_m"], e["max_altitude_error_m"]
        line = f"{name:10} {e['runs']:5d} {e['crashed']:7d}"
        if r is not None:
            line += (f" {100 * r['p50']:9.2f} {100 * r['p95']:7.2f} {100 * m['p50']:11.2f} "
                     f"{100 * m['p95']:7.2f} {100 * z['p95']:11.2f}      ")
        if e["rise_time_s"] is not None:  # step scenarios
            line += (f"{e['rise_time_s']['p50']:10.2f} {e['rise_time_s']['p95']:5.2f}    "
                     f"{e['overshoot_pct']['p95']:17.2f}")
        print(line)


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default=None,
                   help=f"base scenario file (default: the package's {DEFAULT_SCENARIO})")
    p.add_argument("--controllers", default="pid,lmpc,nmpc", help="comma-separated names")
    p.add_argument("--samples", type=int, default=1000, help="number of samples (default 1000)")
    p.add_argument("--seed", type=int, default=2026, help="seed of the sample draws")
    p.add_argument("--duration", type=float, default=None,
                   help="override the scenario's duration [s]")
    p.add_argument("--batch", type=int, default=10, help="samples per dask task")
    p.add_argument("--scheduler", default=None,
                   help="address of a running dask scheduler (default: start a LocalCluster)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--out", default=None, help="folder for samples.csv and summary.json")
    a = p.parse_args(argv)
    if a.samples < 1 or a.batch < 1 or a.workers < 1:
        p.error("--samples, --batch and --workers must be >= 1")
    a.controllers = [c for c in a.controllers.split(",") if c]
    return a


def sweep(args, client):
    """Submits the batches to the client and gathers every row, sorted by sample."""
    samples = [draw_sample(args.seed, i) for i in range(args.samples)]
    batches = [samples[i:i + args.batch] for i in range(0, len(samples), args.batch)]
    path = os.path.abspath(args.scenario)
    futures = client.map(run_batch, [path] * len(batches), batches,
                         [args.controllers] * len(batches), [args.duration] * len(batches),
                         pure=False)
    rows = [row for batch in client.gather(futures) for row in batch]
    order = {c: i for i, c in enumerate(args.controllers)}
    rows.sort(key=lambda r: (r["sample"], order[r["controller"]]))
    return rows


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    import mavmpc  # fail here, not on a worker, when the module is missing
    if args.scenario is None:
        args.scenario = str(mavmpc.data_path(DEFAULT_SCENARIO))
    unknown = set(args.controllers) - set(mavmpc.controller_names())
    if unknown:
        raise SystemExit(f"unknown controller(s) {sorted(unknown)}; "
                         f"allowed: {mavmpc.controller_names()}")
    mavmpc.load_scenario(args.scenario).validate()

    from dask.distributed import Client, LocalCluster
    if __name__ != "__main__":
        # Imported (e.g. by the test): ship this module's functions to the workers by value.
        import cloudpickle
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    started = time.monotonic()
    try:
        rows = sweep(args, client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    elapsed = time.monotonic() - started

    summary = summarise(rows, args.controllers)
    where = (f"scheduler {args.scheduler}" if args.scheduler
             else f"a LocalCluster of {args.workers} workers")
    print(f"{len(rows)} runs ({args.samples} samples x {len(args.controllers)} controllers) "
          f"in {elapsed:.1f} s on {where}")
    print_summary(summary)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, "samples.csv"), "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        with open(os.path.join(args.out, "summary.json"), "w") as f:
            json.dump({"scenario": os.path.abspath(args.scenario), "samples": args.samples,
                       "seed": args.seed, "duration_s": args.duration,
                       "ranges": {"mass_scale": MASS_SCALE,
                                  "time_constant_scale": TIME_CONSTANT_SCALE,
                                  "gain_scale": GAIN_SCALE, "wind_speed_mps": WIND_SPEED_MPS,
                                  "turbulence_mps": TURBULENCE_MPS},
                       "controllers": summary}, f, indent=2)
        print(f"wrote {os.path.join(args.out, 'samples.csv')} and summary.json")
    return rows, summary


if __name__ == "__main__":
    main()
