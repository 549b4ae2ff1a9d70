#!/usr/bin/python3
"""Figures of the sweeps of `mavmpc compare` (docs/sweeps.md).

Usage: plot_sweeps.py DIR

Reads the "sweeps" object of DIR/results.json and writes PNG files to DIR/plots/, printing one
line per file written:

  sweep_acceleration.png     RMSE per controller and the NMPC/LMPC RMSE ratio against the
                             reference's peak acceleration, with the paper's figures as lines
  sweep_tilt.png             the same against the reference's peak tilt
  sweep_step.png             rise time, overshoot and largest altitude error against step size
  sweep_ablation_jitter.png  roll/pitch command jitter against RMSE for the ablation's weight sets

A point where a controller does not follow (a crash, or a mean largest error of
follow_max_error_m or more) is drawn hollow. Exit codes: 0 success (also when there is nothing
to plot), 1 malformed input, 2 usage error, 3 matplotlib not importable.
"""
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:  # pragma: no cover - depends on the installation
    sys.stderr.write("plot_sweeps.py: matplotlib is not importable (%s); no plots written.\n" % exc)
    sys.exit(3)

CONTROLLERS = ("pid", "lmpc", "nmpc")
COLORS = {"pid": "#7f7f7f", "lmpc": "#1f77b4", "nmpc": "#ff7f0e"}
LABELS = {"pid": "PID", "lmpc": "LMPC", "nmpc": "NMPC"}
DPI = 120


class InputError(Exception):
    pass


def value(d, *keys):
    """d[k0][k1]...; NaN for a missing key or null."""
    for k in keys:
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return float("nan")
        d = d[k]
    if isinstance(d, bool) or not isinstance(d, (int, float)):
        raise InputError("not a number at %s" % "/".join(keys))
    return float(d)


def save(fig, outdir, name):
    path = os.path.join(outdir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    print(path)


def controller_series(points, ctrl, x_of, y_keys, scale):
    xs, ys, es, ok = [], [], [], []
    for p in points:
        c = p.get("controllers", {}).get(ctrl)
        if c is None:
            continue
        xs.append(x_of(p))
        ys.append(value(c, *y_keys, "mean") * scale)
        es.append(value(c, *y_keys, "std") * scale)
        ok.append(bool(c.get("follows", True)))
    return xs, ys, es, ok


def draw_series(ax, xs, ys, es, ok, ctrl, label=None):
    color = COLORS.get(ctrl)
    ax.errorbar(xs, ys, yerr=[0 if math.isnan(e) else e for e in es], color=color, linewidth=1.4,
                capsize=3, label=label or LABELS.get(ctrl, ctrl), zorder=3)
    for x, y, good in zip(xs, ys, ok):
        ax.plot([x], [y], "o", markersize=6, zorder=4, color=color,
                markerfacecolor=color if good else "white")


def plot_aggressiveness(sweeps, outdir, by_tilt):
    points = sweeps.get("aggressiveness", [])
    if not points:
        return
    paper = sweeps.get("paper", {})
    if by_tilt:
        x_of = lambda p: value(p, "reference", "peak_tilt_deg")  # noqa: E731
        xlabel, name = "reference peak tilt [°] (without wind)", "sweep_tilt.png"
    else:
        x_of = lambda p: value(p, "value")  # noqa: E731
        xlabel, name = "reference peak acceleration [m/s²]", "sweep_acceleration.png"
    fig, (ax, ar) = plt.subplots(2, 1, figsize=(8.0, 8.0), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    for ctrl in CONTROLLERS:
        xs, ys, es, ok = controller_series(points, ctrl, x_of, ("rmse_m",), 100.0)
        if xs:
            draw_series(ax, xs, ys, es, ok, ctrl)
    for ctrl, style in (("lmpc", "--"), ("nmpc", ":")):
        v = value(paper, "aggressive_rmse_cm", ctrl)
        if math.isfinite(v):
            ax.axhline(v, color=COLORS[ctrl], linestyle=style, linewidth=1.2,
                       label="paper %s %.1f cm (its peak acceleration not published)"
                       % (LABELS[ctrl], v))
    shipped = [x_of(p) for p in points if abs(value(p, "speed") - 1.0) < 1e-9]
    for x in shipped:
        ax.axvline(x, color="0.5", linewidth=0.8, linestyle="-.")
        ar.axvline(x, color="0.5", linewidth=0.8, linestyle="-.", label="shipped trajectory")
    ax.set_yscale("log")
    ax.set_ylabel("position RMSE [cm]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("Aggressiveness sweep: the shipped trajectory time-scaled, 11 m/s wind\n"
                 "(hollow: the controller does not follow)")

    xs, ys, es = [], [], []
    for p in points:
        xs.append(x_of(p))
        ys.append(value(p, "nmpc_lmpc_rmse_ratio", "mean"))
        es.append(value(p, "nmpc_lmpc_rmse_ratio", "std"))
    if any(math.isfinite(y) for y in ys):
        ar.errorbar(xs, ys, yerr=[0 if math.isnan(e) else e for e in es], color="black",
                    marker="o", capsize=3, linewidth=1.4, label="NMPC / LMPC (paired seeds)")
    v = value(paper, "aggressive_nmpc_lmpc_ratio")
    if math.isfinite(v):
        ar.axhline(v, color="red", linestyle="--", linewidth=1.2, label="paper %.2f" % v)
    better = value(sweeps, "clearly_better_ratio")
    if math.isfinite(better):
        ar.axhline(better, color="green", linestyle=":", linewidth=1.2,
                   label="NMPC %.0f %% better" % (100 * (1 - better)))
    ar.axhline(1.0, color="0.4", linewidth=0.8)
    ar.set_ylabel("NMPC / LMPC RMSE")
    ar.set_xlabel(xlabel)
    ar.grid(True, alpha=0.3)
    ar.legend(loc="lower left", fontsize=8)
    save(fig, outdir, name)


def plot_steps(sweeps, outdir):
    points = sweeps.get("step", [])
    if not points:
        return
    paper = sweeps.get("paper", {})
    fig, axes = plt.subplots(3, 1, figsize=(8.0, 9.0), sharex=True)
    x_of = lambda p: value(p, "value")  # noqa: E731
    for ax, keys, scale, ylabel in (
            (axes[0], ("rise_time_s",), 1.0, "rise time 10–90 % [s]"),
            (axes[1], ("overshoot_pct",), 1.0, "overshoot [%]"),
            (axes[2], ("max_altitude_error_m",), 100.0, "max altitude error [cm]")):
        for ctrl in CONTROLLERS:
            xs, ys, es, ok = controller_series(points, ctrl, x_of, keys, scale)
            if xs:
                draw_series(ax, xs, ys, es, ok, ctrl)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    for ctrl, style in (("lmpc", "--"), ("nmpc", ":")):
        v = value(paper, "step_rise_time_s", ctrl)
        if math.isfinite(v):
            axes[0].axhline(v, color=COLORS[ctrl], linestyle=style, linewidth=1.2,
                            label="paper %s %.1f s (its step size not published)"
                            % (LABELS[ctrl], v))
    axes[0].legend(loc="best", fontsize=8)
    axes[0].set_title("Step sweep: set-point step in x, reference governor off")
    axes[-1].set_xlabel("step size [m]")
    save(fig, outdir, "sweep_step.png")


def plot_ablation(sweeps, outdir):
    points = sweeps.get("ablation", [])
    if not points:
        return
    bases = []
    for p in points:
        if p.get("base") not in bases and p.get("base") != "step_x":
            bases.append(p.get("base"))
    if not bases:
        return
    markers = ["o", "s", "^", "v", "D", "P", "X", "*"]
    variants = []
    for p in points:
        if p.get("variant") not in variants:
            variants.append(p.get("variant"))
    fig, axes = plt.subplots(1, len(bases), figsize=(6.0 * len(bases), 5.2), squeeze=False)
    for ax, base in zip(axes[0], bases):
        for p in points:
            if p.get("base") != base:
                continue
            m = markers[variants.index(p.get("variant")) % len(markers)]
            for ctrl, c in p.get("controllers", {}).items():
                x = value(c, "command_smoothness", "roll_pitch_rad", "mean") * 180.0 / math.pi
                y = value(c, "rmse_m", "mean") * 100.0
                ax.plot([x], [y], m, color=COLORS.get(ctrl), markersize=8,
                        label="%s %s" % (LABELS.get(ctrl, ctrl), p.get("variant")))
        ax.set_xlabel("roll/pitch command jitter [°/tick] (RMS change per 10 ms)")
        ax.set_ylabel("position RMSE [cm]")
        ax.set_title(base)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=7)
    fig.suptitle("Ablation: command jitter against tracking error per weight set")
    save(fig, outdir, "sweep_ablation_jitter.png")


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        sys.stderr.write(__doc__)
        return 0 if len(argv) == 2 else 2
    root = argv[1]
    path = os.path.join(root, "results.json")
    try:
        with open(path) as f:
            results = json.load(f)
    except (OSError, ValueError) as exc:
        sys.stderr.write("plot_sweeps.py: %s: cannot read: %s\n" % (path, exc))
        return 1
    sweeps = results.get("sweeps") if isinstance(results, dict) else None
    if not isinstance(sweeps, dict):
        sys.stderr.write("plot_sweeps.py: %s has no sweeps; nothing to plot\n" % path)
        return 0
    outdir = os.path.join(root, "plots")
    os.makedirs(outdir, exist_ok=True)
    try:
        plot_aggressiveness(sweeps, outdir, by_tilt=False)
        plot_aggressiveness(sweeps, outdir, by_tilt=True)
        plot_steps(sweeps, outdir)
        plot_ablation(sweeps, outdir)
    except (InputError, TypeError, AttributeError) as exc:
        sys.stderr.write("plot_sweeps.py: %s: malformed sweeps: %s\n" % (path, exc))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
