#!/usr/bin/env python3
"""Per-call cost of controller update() from Python against the same calls in C++.

  PYTHONPATH=build/release/python python3 python/bench/update_overhead.py [--calls N]

For each built-in controller, the same warm update (NEO, at the reference, N = 20) is timed
call by call three ways: in a C++ loop (mavmpc._mavmpc._time_update_loop, steady_clock around each
call), from Python with time.perf_counter_ns around each call, and with timeit (mean over
batches, which leaves out the per-call clock reads). The difference of the medians is what the
binding adds per call (argument conversion, the GIL release, the output object).

Last, a Python controller that returns a constant command is flown by the C++ runner, and the
runner's own per-tick timing of update() (log["solve_time_us"]) gives what the adapter costs per
tick (GIL, a fresh ControllerInput with a copy of the horizon, the Python call, the conversion
of the command); the built-in PID in the same run is the baseline.
"""

import argparse
import os
import sys
import time
import timeit

import numpy as np

import mavmpc

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def stats(us):
    us = np.sort(np.asarray(us, dtype=float))
    rank = lambda p: us[max(0, int(np.ceil(p / 100.0 * len(us))) - 1)]  # nearest rank
    return rank(50), rank(99)


def at_reference(c):
    state = mavmpc.VehicleState(position_m=[0.0, 0.0, 1.0])
    h = c.make_horizon()
    h.fill(mavmpc.ReferencePoint(position_m=[0.0, 0.0, 1.0]))
    return state, h


def time_python(c, state, h, calls):
    clock = time.perf_counter_ns
    update = c.update
    out = np.empty(calls)
    for i in range(calls):
        t0 = clock()
        update(state, h)
        out[i] = clock() - t0
    return out / 1000.0


def clock_cost(calls):
    clock = time.perf_counter_ns
    out = np.empty(calls)
    for i in range(calls):
        t0 = clock()
        out[i] = clock() - t0
    return out / 1000.0


class Constant:
    """The cheapest Python controller: a level hover command."""

    name = "py_const"

    def __init__(self, thrust_n):
        self.command = mavmpc.AttitudeCommand(thrust_n=thrust_n)

    def update(self, input):
        return self.command


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--calls", type=int, default=20000, help="timed calls per case")
    a = p.parse_args(argv)
    neo = mavmpc.load_vehicle(os.path.join(REPO, "config", "vehicles", "neo.yaml"))
    cases = [("lmpc", mavmpc.LinearMpc(neo), a.calls),
             ("nmpc", mavmpc.NonlinearMpc(neo), max(a.calls // 5, 100)),
             ("pid", mavmpc.PidController(neo), a.calls)]
    print(f"perf_counter_ns pair alone: median {stats(clock_cost(a.calls))[0]:.3f} us")
    print(f"{'controller':10} {'C++ p50':>9} {'p99':>7} {'Python p50':>11} {'p99':>7} "
          f"{'timeit mean':>12} {'overhead p50':>13}   [us per call]")
    for name, c, calls in cases:
        state, h = at_reference(c)
        for _ in range(200):
            c.update(state, h)  # warm start
        cpp50, cpp99 = stats(mavmpc._mavmpc._time_update_loop(c, state, h, calls))
        py50, py99 = stats(time_python(c, state, h, calls))
        mean = min(timeit.repeat(lambda: c.update(state, h), number=calls // 10, repeat=5))
        mean_us = mean / (calls // 10) * 1e6
        print(f"{name:10} {cpp50:9.2f} {cpp99:7.2f} {py50:11.2f} {py99:7.2f} {mean_us:12.2f} "
              f"{py50 - cpp50:13.2f}")

    s = mavmpc.load_scenario(os.path.join(REPO, "config", "scenarios", "hover_no_wind.yaml"))
    _, log_pid = mavmpc.run(s, "pid", guarded=False)
    pid50, pid99 = stats(log_pid["solve_time_us"])
    print(f"runner, update() per tick over {len(log_pid['time_s'])} ticks [us]: built-in PID "
          f"p50 {pid50:.2f}, p99 {pid99:.2f}")
    for steps in (0, 20):
        c = Constant(neo.mass_kg * mavmpc.GRAVITY_MPS2)
        c.horizon_steps = steps
        _, log_py = mavmpc.run(s, c, guarded=False)
        py50, py99 = stats(log_py["solve_time_us"])
        print(f"  Python controller returning a constant, horizon of {steps + 1} points: "
              f"p50 {py50:.2f}, p99 {py99:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
