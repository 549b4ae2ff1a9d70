#!/usr/bin/python3
"""Plot of `mavmpc sysid`: measured against identified first-order model response (eq. 5).

Usage: plot_sysid.py RESPONSE_CSV OUT_PNG
RESPONSE_CSV has the columns t, roll_cmd, roll, roll_model, pitch_cmd, pitch, pitch_model [rad].
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    cols = {}
    with open(argv[1], newline="") as f:
        reader = csv.DictReader(f)
        for row in reader:
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v))
    deg = 180.0 / math.pi
    t = cols["t"]
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(10, 6))
    for ax, name in zip(axes, ("roll", "pitch")):
        ax.plot(t, [v * deg for v in cols[name + "_cmd"]], color="0.6", lw=1, label="command")
        ax.plot(t, [v * deg for v in cols[name]], lw=1, label="measured")
        ax.plot(t, [v * deg for v in cols[name + "_model"]], "--", lw=1, label="model (eq. 5)")
        ax.set_ylabel(name + " [deg]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("mavmpc sysid: measured vs identified first-order attitude response")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
