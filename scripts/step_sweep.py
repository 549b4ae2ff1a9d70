#!/usr/bin/env python3
"""Step rise time of the linear and the nonlinear MPC with identical weights, over step sizes and
weights (paper §7.4: 1.6 s linear vs 1.0 s nonlinear). Each row runs the shipped step scenario
with the amplitude and the MPC weights changed and prints a Markdown table.

Usage: scripts/step_sweep.py [--mavmpc build/release/bin/mavmpc] [--out DIR]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (step [m], q_position xy, q_velocity xy, r_command thrust): the shipped weights first, then a
# cheaper thrust, larger steps (8 m is the shipped step_x_large), a fast tuning on a large
# step, a stiffer and a less damped tuning.
CASES = [
    (2, 40, 20, 1.0),
    (2, 40, 20, 0.05),
    (5, 40, 20, 1.0),
    (8, 40, 20, 1.0),
    (5, 40, 2, 0.05),
    (2, 200, 20, 1.0),
    (2, 200, 20, 0.05),
    (2, 40, 5, 0.05),
]


def scenario_text(amplitude, q_pos, q_vel, r_thrust):
    with open(os.path.join(ROOT, "config", "scenarios", "step_x.yaml")) as f:
        text = f.read()
    text = text.replace("amplitude_m: [2, 0, 0]", f"amplitude_m: [{amplitude}, 0, 0]")
    text = text.replace("vehicle: ../vehicles/neo.yaml",
                        "vehicle: " + os.path.join(ROOT, "config", "vehicles", "neo.yaml"))
    return text + (
        "safety:\n  max_position_error_m: 50\n"
        # The governor would cut steps beyond 3 m into pieces: the sweep is about the MPCs.
        "controller:\n  reference_governor:\n    enabled: false\n  lmpc:\n"
        f"    q_position: [{q_pos}, {q_pos}, 60]\n"
        f"    q_velocity: [{q_vel}, {q_vel}, 25]\n"
        f"    r_command: [25, 25, {r_thrust}]\n")


def run(mavmpc, scenario, controller, out):
    subprocess.run([mavmpc, "run", "--scenario", scenario, "--controller", controller, "--out",
                    out, "--quiet"], check=True)
    with open(os.path.join(out, "results.json")) as f:
        result = json.load(f)
    with open(os.path.join(out, "log.csv")) as f:
        thrust = [float(r["cmd_thrust_n"]) for r in csv.DictReader(f)]
    result["thrust_range_n"] = (min(thrust), max(thrust))
    return result


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mavmpc", default=os.path.join(ROOT, "build", "release", "bin", "mavmpc"))
    p.add_argument("--out", default=None, help="keep the runs here (default: a temporary dir)")
    a = p.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="step_sweep_")
    print("| step [m] | q_pos | q_vel | r_T | LMPC rise [s] | NMPC rise [s] | LMPC / NMPC "
          "overshoot [%] | LMPC / NMPC thrust range [N] |")
    print("|---|---|---|---|---|---|---|---|")
    for case in CASES:
        name = "step_%g_q%g_v%g_r%g" % case
        path = os.path.join(out, name + ".yaml")
        with open(path, "w") as f:
            f.write(scenario_text(*case))
        res = {c: run(a.mavmpc, path, c, os.path.join(out, name + "_" + c))
               for c in ("lmpc", "nmpc")}
        step = {c: res[c].get("step") or {} for c in res}
        thrust = "%.1f … %.1f / %.1f … %.1f" % (*res["lmpc"]["thrust_range_n"],
                                                 *res["nmpc"]["thrust_range_n"])
        print("| %g | %g | %g | %g | %.3f | %.3f | %.2f / %.2f | %s |" % (
            *case, step["lmpc"].get("rise_time_s", float("nan")),
            step["nmpc"].get("rise_time_s", float("nan")),
            step["lmpc"].get("overshoot_pct", float("nan")),
            step["nmpc"].get("overshoot_pct", float("nan")), thrust))
    return 0


if __name__ == "__main__":
    sys.exit(main())
