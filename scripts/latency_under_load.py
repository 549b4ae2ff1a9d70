#!/usr/bin/env python3
"""`mavmpc fly` against `mavmpc sim` on loopback UDP with CPU hogs beside them, with and without
fly's real-time options: odometry -> set-point latency (results.json link.odometry_to_setpoint_us),
per-tick and time-weighted RMSE, for docs/mavlink.md's table.

The simulated vehicle stands for an autopilot on its own hardware: it gets its own CPU and a
SCHED_FIFO priority in every run (--sim-realtime), so only fly feels the load. The hogs are
ordinary processes (`sh -c 'while :; do :; done'`, nice 0), killed by their pids at the end.

Usage: latency_under_load.py --mavmpc build/ci/bin/mavmpc [--scenario F] [--controller nmpc]
         [--runs 3] [--hogs 4] [--fly-realtime "--lock-memory --realtime-priority 50 --cpu 1"]
         [--sim-realtime "--realtime-priority 60 --cpu 0"] --work DIR
Needs the privileges of the options (root, or CAP_SYS_NICE and CAP_IPC_LOCK).
"""
import argparse
import contextlib
import io
import os
import shlex
import signal
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests",
                                "mavlink"))
from e2e_flight import fly_with_sim, load  # noqa: E402  (the same two-process set-up as CI's)


def start_hogs(n):
    return [subprocess.Popen(["sh", "-c", "while :; do :; done"], start_new_session=True)
            for _ in range(n)]


def stop_hogs(hogs):
    for h in hogs:
        os.killpg(h.pid, signal.SIGKILL)
    for h in hogs:
        h.wait()


def one_flight(args, label, run, fly_extra, hogs):
    out = os.path.join(args.work, f"{label}_{run}")
    started = start_hogs(hogs)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            fly_rc, sim_rc = fly_with_sim(args, args.scenario, args.controller, out,
                                          fly_extra=fly_extra,
                                          sim_extra=shlex.split(args.sim_realtime))
    finally:
        stop_hogs(started)
    res = load(out, "fly", "results.json")
    sim = load(out, "sim", "sim_results.json")
    if res["end"] != "duration":
        return {"label": label, "run": run, "failed": f"fly ended: {res['end']} ({out})"}
    lat = res["link"]["odometry_to_setpoint_us"]
    age = res["link"]["odometry_age_ms"]
    return {"label": label, "run": run, "fly_rc": fly_rc, "sim_rc": sim_rc,
            "age_p50_ms": age["p50"], "age_p99_ms": age["p99"],
            "p50_us": lat["p50"], "p99_us": lat["p99"], "max_us": lat["max"],
            "rmse_cm": 100 * res["rmse_m"]["xyz"],
            "rmse_tw_cm": 100 * res["rmse_time_weighted_m"]["xyz"],
            "deadline_misses": res["deadline_misses"], "sim_overruns": sim["realtime_overruns"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mavmpc", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--scenario", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "config", "scenarios",
        "aggressive_wind.yaml"))
    ap.add_argument("--controller", default="nmpc")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--hogs", type=int, default=4)
    ap.add_argument("--fly-realtime", default="--lock-memory --realtime-priority 50 --cpu 1")
    ap.add_argument("--sim-realtime", default="--realtime-priority 60 --cpu 0")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    cases = [("quiet", [], 0), ("load", [], args.hogs),
             ("load+options", shlex.split(args.fly_realtime), args.hogs)]
    print("| case | run | odometry -> set-point p50 / p99 / max [us] | RMSE per tick | "
          "RMSE time-weighted | odometry age p50 / p99 [ms] | deadline misses | sim overruns | "
          "exit fly/sim |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in range(1, args.runs + 1):
        for label, extra, hogs in cases:
            r = one_flight(args, label, run, extra, hogs)
            if "failed" in r:  # e.g. another program took the loopback port: say so, fly again
                print(f"| {label} | {run} | {r['failed']}; flown again |", flush=True)
                r = one_flight(args, label, run, extra, hogs)
            if "failed" in r:
                print(f"| {label} | {run} | {r['failed']} |", flush=True)
                continue
            print(f"| {r['label']} | {r['run']} | {r['p50_us']:.0f} / {r['p99_us']:.0f} / "
                  f"{r['max_us']:.0f} | {r['rmse_cm']:.2f} cm | {r['rmse_tw_cm']:.2f} cm | "
                  f"{r['age_p50_ms']:.1f} / {r['age_p99_ms']:.1f} | "
                  f"{r['deadline_misses']} | {r['sim_overruns']} | {r['fly_rc']}/{r['sim_rc']} |",
                  flush=True)


if __name__ == "__main__":
    main()
