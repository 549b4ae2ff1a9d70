#!/usr/bin/python3
"""Horizon scaling of one MPC (docs/lmpc.md, docs/nmpc.md): the closed-loop tick and feedback
median against N for each QP path, on log-log axes with a line of slope 1 (time linear in N)
through the Riccati path's first point, from the CSV of scripts/bench_scaling.sh (CSV=file).

Usage: plot_scaling.py CSV CONTROLLER OUT.png
Exit codes: 0 success, 1 malformed input, 2 usage error, 3 matplotlib not importable.
"""
import csv
import sys

from plot_setup import pyplot

plt = pyplot("plot_scaling.py")


def main():
    if len(sys.argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    path, controller, out = sys.argv[1:]
    series = {}
    try:
        with open(path) as f:
            for row in csv.DictReader(f):
                if row["controller"] != controller:
                    continue
                series.setdefault(row["qp_path"], []).append(
                    (int(row["N"]), float(row["tick_p50"]), float(row["feedback_p50"])))
    except (OSError, KeyError, ValueError) as exc:
        sys.stderr.write("plot_scaling.py: %s: %s\n" % (path, exc))
        return 1
    if not series:
        sys.stderr.write("plot_scaling.py: %s: no rows for controller '%s'\n" % (path, controller))
        return 1
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    colours = {"condensed": "tab:red", "riccati": "tab:blue"}
    for method, pts in sorted(series.items()):
        pts.sort()
        n = [p[0] for p in pts]
        c = colours.get(method, None)
        ax.plot(n, [p[1] for p in pts], "o-", color=c, label="%s: tick (feedback + preparation)"
                % method)
        ax.plot(n, [p[2] for p in pts], "s--", color=c, alpha=0.7, label="%s: feedback" % method)
    ref = sorted(series.get("riccati", next(iter(series.values()))))
    n0, t0 = ref[0][0], ref[0][1]
    nmax = max(p[0] for pts in series.values() for p in pts)
    ax.plot([n0, nmax], [t0, t0 * nmax / n0], ":", color="grey", label="linear in N")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("horizon steps N (same 2 s horizon, dt = 2 s / N)")
    ax.set_ylabel("closed-loop median per tick [µs]")
    ax.set_title("%s: time per tick vs horizon (pinned core, medians over rounds)" % controller)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
