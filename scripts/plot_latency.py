#!/usr/bin/python3
"""The latency experiment of `mavmpc compare`: RMSE vs odometry latency per controller, with the
state predictor on (solid) and off (dashed).

Usage: plot_latency.py DIR   (reads DIR/latency.json, writes DIR/plots/latency.png)
Exit codes: 0 success, 1 malformed input, 2 usage error, 3 matplotlib not importable.
"""
import json
import os
import sys

from plot_setup import pyplot

plt = pyplot("plot_latency.py")


def main():
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    path = os.path.join(sys.argv[1], "latency.json")
    try:
        with open(path) as f:
            rows = json.load(f)
        series = {}
        for r in rows:
            key = (r["controller"], bool(r["compensated"]))
            rmse = r["rmse_m"]
            series.setdefault(key, []).append(
                (r["latency_ms"], float("nan") if rmse is None else 100.0 * rmse))
    except (OSError, ValueError, KeyError, TypeError) as exc:
        sys.stderr.write("plot_latency.py: %s: %s\n" % (path, exc))
        return 1
    os.makedirs(os.path.join(sys.argv[1], "plots"), exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    colours = {}
    for (controller, on), pts in sorted(series.items()):
        pts.sort()
        colour = colours.setdefault(controller, "C%d" % len(colours))
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-o" if on else "--x", color=colour,
                label="%s, predictor %s" % (controller, "on" if on else "off"))
    ax.set_xlabel("odometry latency [ms]")
    ax.set_ylabel("position RMSE [cm]")
    ax.set_title("2 m/s circle, radius 2 m (NEO)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    out = os.path.join(sys.argv[1], "plots", "latency.png")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
