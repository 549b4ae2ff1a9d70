#!/usr/bin/python3
"""Figures of `mavmpc compare`: the paper's Fig. 3-9 (Kamel, Burri & Siegwart, IFAC 2017, section 7).

Usage: plot_compare.py DIR

Reads DIR/runs/<scenario>/<controller>/seed<k>/log.csv (scenarios hover_no_wind, hover_wind,
step_x, step_x_large, aggressive_wind; controllers pid, lmpc, nmpc; whatever exists) and, if present,
DIR/plots_meta.json ({"thrust_min_n": ..., "thrust_max_n": ...}), and writes PNG files to
DIR/plots/, printing one line per file written:

  hover_no_wind_xy.png      Fig. 3  x-y position error while hovering, no wind (all seeds)
  hover_wind_xy.png         Fig. 4  the same in wind, with the mean wind direction as an arrow
  step_x.png                Fig. 5  x position vs time with the reference (seed 1)
  step_x_thrust.png         Fig. 6  thrust command vs time with the thrust limits (seed 1)
  step_x_large.png          the 8 m step at the limits: x and altitude error [m] vs time (seed 1)
  step_x_large_thrust.png   its thrust command vs time with the thrust limits (seed 1)
  aggressive_wind_3d.png    Fig. 8  3-D path of the reference and of each controller (seed 1)
  aggressive_wind_error.png Fig. 7  position error norm and per-axis error vs time (seed 1)
  solve_time.png            Fig. 9  solve time per tick vs time, aggressive trajectory (seed 1)

The hover figures use every seed: where `mavmpc compare` kept only seed 1's full log
(--keep-logs one, the default), the other seeds have seed<k>/xy.csv with the columns those
figures need (HOVER_REQUIRED), read instead.

Columns are read by name from the header row. Exit codes: 0 success (also when there is
nothing to plot), 1 malformed input (the message names the file), 2 usage error,
3 matplotlib/numpy not importable (plots skipped).
"""
import csv
import json
import math
import os
import re
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)
    import numpy as np
except ImportError as exc:  # pragma: no cover - depends on the installation
    sys.stderr.write(
        "plot_compare.py: matplotlib/numpy is not importable (%s); no plots written. "
        "Install python3-matplotlib and python3-numpy.\n" % exc
    )
    sys.exit(3)

SCENARIOS = ("hover_no_wind", "hover_wind", "step_x", "step_x_large", "aggressive_wind")
CONTROLLERS = ("pid", "lmpc", "nmpc")
COLORS = {"pid": "#7f7f7f", "lmpc": "#1f77b4", "nmpc": "#ff7f0e"}
LABELS = {"pid": "PID", "lmpc": "LMPC", "nmpc": "NMPC"}
REF_STYLE = dict(color="black", linestyle="--", linewidth=1.2, label="reference")
DPI = 120

# Every column the figures use; a log without one of them is malformed.
REQUIRED = (
    "time_s", "x_m", "y_m", "z_m", "ref_x_m", "ref_y_m", "ref_z_m",
    "cmd_thrust_n", "wind_x_mps", "wind_y_mps", "wind_z_mps", "status", "solve_time_us",
)
# The columns of the compact per-seed xy.csv the hover figures read when log.csv was not kept.
HOVER_REQUIRED = (
    "time_s", "x_m", "y_m", "ref_x_m", "ref_y_m", "wind_x_mps", "wind_y_mps", "wind_z_mps",
)
HOVER_SCENARIOS = ("hover_no_wind", "hover_wind")
TEXT_COLUMNS = ("status",)


class InputError(Exception):
    pass


def controller_order(name):
    return (CONTROLLERS.index(name), name) if name in CONTROLLERS else (len(CONTROLLERS), name)


def color_of(name):
    return COLORS.get(name, None)


def label_of(name):
    return LABELS.get(name, name)


# ----------------------------------------------------------------------------- input


def read_log(path):
    """Return {column: numpy array (float) or list (text)} of one log.csv (or xy.csv)."""
    required = HOVER_REQUIRED if os.path.basename(path) == "xy.csv" else REQUIRED
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            try:
                header = [h.strip() for h in next(reader)]
            except StopIteration:
                raise InputError("%s: empty file (no header row)" % path)
            missing = [c for c in required if c not in header]
            if missing:
                raise InputError("%s: missing column(s) %s" % (path, ", ".join(missing)))
            if len(set(header)) != len(header):
                raise InputError("%s: duplicate column names in the header" % path)
            idx = {name: i for i, name in enumerate(header)}
            data = {name: [] for name in header}
            for lineno, row in enumerate(reader, start=2):
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue  # blank line
                if len(row) != len(header):
                    raise InputError(
                        "%s:%d: %d fields, header has %d" % (path, lineno, len(row), len(header))
                    )
                for name, i in idx.items():
                    cell = row[i].strip()
                    if name in TEXT_COLUMNS:
                        data[name].append(cell)
                        continue
                    if cell == "":
                        data[name].append(float("nan"))
                        continue
                    try:
                        data[name].append(float(cell))
                    except ValueError:
                        raise InputError(
                            "%s:%d: column %s: not a number: %r" % (path, lineno, name, cell)
                        )
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError("%s: cannot read: %s" % (path, exc))
    if not data["time_s"]:
        raise InputError("%s: no data rows" % path)
    return {k: (v if k in TEXT_COLUMNS else np.asarray(v, dtype=float)) for k, v in data.items()}


def discover(root):
    """{scenario: {controller: {seed: path}}} of the log.csv files that exist."""
    runs = {}
    base = os.path.join(root, "runs")
    for scen in SCENARIOS:
        sdir = os.path.join(base, scen)
        if not os.path.isdir(sdir):
            continue
        for ctrl in sorted(os.listdir(sdir), key=controller_order):
            cdir = os.path.join(sdir, ctrl)
            if not os.path.isdir(cdir):
                continue
            for entry in os.listdir(cdir):
                m = re.fullmatch(r"seed(\d+)", entry)
                path = os.path.join(cdir, entry, "log.csv")
                compact = os.path.join(cdir, entry, "xy.csv")
                if scen in HOVER_SCENARIOS and not os.path.isfile(path) and os.path.isfile(compact):
                    path = compact
                if m and os.path.isfile(path):
                    runs.setdefault(scen, {}).setdefault(ctrl, {})[int(m.group(1))] = path
    return runs


class Logs:
    """Lazily reads and caches logs."""

    def __init__(self, runs):
        self.runs = runs
        self.cache = {}

    def get(self, path):
        if path not in self.cache:
            self.cache[path] = read_log(path)
        return self.cache[path]

    def controllers(self, scen):
        return sorted(self.runs.get(scen, {}), key=controller_order)

    def first_seed(self, scen, ctrl):
        """(seed, log) of seed 1, or of the lowest seed if seed 1 is missing."""
        seeds = self.runs[scen][ctrl]
        k = 1 if 1 in seeds else min(seeds)
        return k, self.get(seeds[k])

    def all_seeds(self, scen, ctrl):
        seeds = self.runs[scen][ctrl]
        return [(k, self.get(seeds[k])) for k in sorted(seeds)]


def read_meta(root):
    path = os.path.join(root, "plots_meta.json")
    if not os.path.isfile(path):
        return {}
    try:
        with open(path) as f:
            meta = json.load(f)
        if not isinstance(meta, dict):
            raise ValueError("not a JSON object")
        return meta
    except (OSError, ValueError) as exc:
        sys.stderr.write("plot_compare.py: ignoring %s: %s\n" % (path, exc))
        return {}


def meta_float(meta, key):
    v = meta.get(key)
    if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
        return float(v)
    return None


# ----------------------------------------------------------------------------- helpers


def rms(a):
    a = np.asarray(a, dtype=float)
    a = a[np.isfinite(a)]
    return float(np.sqrt(np.mean(a * a))) if a.size else float("nan")


def seed_note(k):
    return "" if k == 1 else " (seed %d)" % k


def save(fig, outdir, name, written):
    path = os.path.join(outdir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)
    print(path)


# ----------------------------------------------------------------------------- figures


def plot_hover_xy(logs, scen, outdir, written, fig_no, title, start_s=0.0):
    """start_s: the scenario's metrics window start; earlier samples (take-off transient, wind
    offset being taken up) are left out so the plot matches results.json."""
    ctrls = logs.controllers(scen)
    if not ctrls:
        return
    fig, ax = plt.subplots(figsize=(6.4, 6.0))
    lim = 0.0
    wind = []
    for ctrl in ctrls:
        runs = logs.all_seeds(scen, ctrl)
        keep = [d["time_s"] >= start_s for _, d in runs]
        ex = np.concatenate([((d["x_m"] - d["ref_x_m"]) * 100.0)[k] for (_, d), k in zip(runs, keep)])
        ey = np.concatenate([((d["y_m"] - d["ref_y_m"]) * 100.0)[k] for (_, d), k in zip(runs, keep)])
        for _, d in runs:
            wind.append(np.column_stack([d["wind_x_mps"], d["wind_y_mps"], d["wind_z_mps"]]))
        rmse_xy = rms(np.hypot(ex, ey))
        label = "%s  (RMSE$_{xy}$ %.2f cm, %d seed%s)" % (
            label_of(ctrl), rmse_xy, len(runs), "" if len(runs) == 1 else "s")
        ax.plot(ex, ey, ".", markersize=2.0, alpha=0.35, color=color_of(ctrl), zorder=2)
        ax.plot([], [], "o", markersize=5, color=color_of(ctrl), label=label)  # legend proxy
        fin = np.isfinite(ex) & np.isfinite(ey)
        if fin.any():
            lim = max(lim, float(np.max(np.abs(ex[fin]))), float(np.max(np.abs(ey[fin]))))
    lim = 1.1 * lim if lim > 0 else 1.0
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal", adjustable="box")
    ax.axhline(0.0, color="0.6", linewidth=0.6, zorder=1)
    ax.axvline(0.0, color="0.6", linewidth=0.6, zorder=1)
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("x error [cm]")
    ax.set_ylabel("y error [cm]")

    if wind:
        w = np.concatenate(wind)
        wx, wy = np.nanmean(w[:, 0]), np.nanmean(w[:, 1])
        speed = float(np.nanmean(np.linalg.norm(w, axis=1)))
        horiz = math.hypot(wx, wy)
        if horiz > 0.5:  # a meaningful mean horizontal wind: draw its direction
            ux, uy = wx / horiz, wy / horiz
            c = np.array([0.80, 0.80]) - 0.12 * np.array([ux, uy])  # arrow centred near top right
            tail, head = c - 0.1 * np.array([ux, uy]), c + 0.1 * np.array([ux, uy])
            ax.annotate("", xy=head, xytext=tail, xycoords="axes fraction",
                        arrowprops=dict(arrowstyle="simple,head_width=1.2,head_length=1.2",
                                        facecolor="gold", edgecolor="darkgoldenrod"), zorder=5)
            ax.text(c[0], c[1] - 0.17, "wind %.1f m/s" % speed, transform=ax.transAxes,
                    ha="center", va="center", fontsize=9, color="darkgoldenrod", zorder=5,
                    bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="none",
                              alpha=0.8))
            title += " (mean wind %.1f m/s)" % speed
    ax.set_title("Fig. %d: %s" % (fig_no, title))
    ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    save(fig, outdir, scen + "_xy.png", written)


def rise_time(t, x, x0, x1):
    """10-90 % rise time of x from x0 to x1 (nan if not reached)."""
    if abs(x1 - x0) < 1e-9:
        return float("nan")
    s = (x - x0) / (x1 - x0)
    i10 = np.argmax(s >= 0.1) if np.any(s >= 0.1) else None
    i90 = np.argmax(s >= 0.9) if np.any(s >= 0.9) else None
    if i10 is None or i90 is None:
        return float("nan")
    return float(t[i90] - t[i10])


def plot_step(logs, outdir, written, meta, scen="step_x", title="Fig. 5: step response in x",
              thrust_title="Fig. 6: thrust command during the x step", altitude=False):
    ctrls = logs.controllers(scen)
    if not ctrls:
        return
    # Fig. 5: x position vs time (and, for the large step, the altitude below it)
    if altitude:
        fig, (ax, az) = plt.subplots(2, 1, figsize=(8.0, 6.5), sharex=True,
                                     gridspec_kw={"height_ratios": [2, 1]})
    else:
        fig, ax = plt.subplots(figsize=(8.0, 4.5))
        az = None
    ref_drawn = False
    for ctrl in ctrls:
        k, d = logs.first_seed(scen, ctrl)
        t = d["time_s"]
        if not ref_drawn:
            ax.plot(t, d["ref_x_m"], zorder=3, **REF_STYLE)
            ref_drawn = True
        label = label_of(ctrl) + seed_note(k)
        ref = d["ref_x_m"]
        jumps = np.nonzero(np.abs(np.diff(ref)) > 1e-6)[0]
        if jumps.size:
            j = jumps[0] + 1
            x0, x1 = ref[j - 1], ref[-1]
            tr = rise_time(t[j:], d["x_m"][j:], x0, x1)
            overshoot = (np.max((d["x_m"][j:] - x0) / (x1 - x0)) - 1.0) * 100.0 if x1 != x0 else 0
            if math.isfinite(tr):
                label += "  (rise 10–90 %% %.2f s, overshoot %.1f %%)" % (tr, max(overshoot, 0.0))
        ax.plot(t, d["x_m"], color=color_of(ctrl), linewidth=1.5, label=label, zorder=2)
        if az is not None:
            az.plot(t, d["z_m"] - d["ref_z_m"], color=color_of(ctrl), linewidth=1.2,
                    label=label_of(ctrl))
    (az if az is not None else ax).set_xlabel("time [s]")
    ax.set_ylabel("x position [m]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    if az is not None:
        az.axhline(0.0, color="black", linewidth=0.8)
        az.set_ylabel("altitude error z - z_ref [m]")
        az.grid(True, alpha=0.3)
        az.legend(loc="lower right", fontsize=8)
    save(fig, outdir, scen + ".png", written)

    # Fig. 6: thrust command vs time
    fig, ax = plt.subplots(figsize=(8.0, 4.5))
    for ctrl in ctrls:
        k, d = logs.first_seed(scen, ctrl)
        ax.plot(d["time_s"], d["cmd_thrust_n"], color=color_of(ctrl), linewidth=1.2,
                label=label_of(ctrl) + seed_note(k))
    tmin, tmax = meta_float(meta, "thrust_min_n"), meta_float(meta, "thrust_max_n")
    if tmax is not None:
        ax.axhline(tmax, color="red", linestyle="--", linewidth=1.0,
                   label="$T_{cmd,max}$ = %.1f N" % tmax)
    if tmin is not None:
        ax.axhline(tmin, color="darkred", linestyle="--", linewidth=1.0,
                   label="$T_{cmd,min}$ = %.1f N" % tmin)
    if tmin is not None or tmax is not None:
        lo, hi = ax.get_ylim()
        span = [v for v in (tmin, tmax, lo, hi) if v is not None]
        pad = 0.05 * (max(span) - min(span))
        ax.set_ylim(min(span) - pad, max(span) + pad)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("thrust command [N]")
    ax.set_title(thrust_title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="center right", fontsize=8, framealpha=0.9)
    save(fig, outdir, scen + "_thrust.png", written)


def plot_aggressive(logs, outdir, written):
    scen = "aggressive_wind"
    ctrls = logs.controllers(scen)
    if not ctrls:
        return
    # Fig. 8: 3-D path, with a top view (x-y) beside it because the paths overlap closely
    fig = plt.figure(figsize=(12.5, 5.6))
    top = fig.add_subplot(1, 2, 1)
    ax = fig.add_subplot(1, 2, 2, projection="3d")
    ref_drawn = False
    pts = []
    for ctrl in ctrls:
        k, d = logs.first_seed(scen, ctrl)
        if not ref_drawn:
            ax.plot(d["ref_x_m"], d["ref_y_m"], d["ref_z_m"], zorder=5, **REF_STYLE)
            top.plot(d["ref_x_m"], d["ref_y_m"], zorder=5, **REF_STYLE)
            pts.append(np.column_stack([d["ref_x_m"], d["ref_y_m"], d["ref_z_m"]]))
            ref_drawn = True
        label = label_of(ctrl) + seed_note(k)
        ax.plot(d["x_m"], d["y_m"], d["z_m"], color=color_of(ctrl), linewidth=1.4, label=label)
        top.plot(d["x_m"], d["y_m"], color=color_of(ctrl), linewidth=1.4, label=label)
        pts.append(np.column_stack([d["x_m"], d["y_m"], d["z_m"]]))
    p = np.concatenate(pts)
    p = p[np.all(np.isfinite(p), axis=1)]
    if p.size:  # the same metres-per-unit on all three axes; z box not flatter than 1/4
        lo, hi = p.min(axis=0), p.max(axis=0)
        span = np.maximum(hi - lo, 0.05) * 1.05
        mid = 0.5 * (lo + hi)
        span[2] = max(span[2], 0.25 * max(span[0], span[1]))
        for setlim, i in ((ax.set_xlim, 0), (ax.set_ylim, 1), (ax.set_zlim, 2)):
            setlim(mid[i] - 0.5 * span[i], mid[i] + 0.5 * span[i])
        try:
            ax.set_box_aspect(tuple(span))
        except AttributeError:  # matplotlib < 3.3
            pass
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.locator_params(nbins=5)
    ax.set_title("3-D path")
    ax.legend(loc="upper left", fontsize=8)
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title("top view")
    top.grid(True, alpha=0.3)
    top.legend(loc="best", fontsize=8)
    fig.suptitle("Fig. 8: aggressive trajectory tracking in wind")
    save(fig, outdir, "aggressive_wind_3d.png", written)

    # Fig. 7: error norm and per-axis error
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8.0, 8.0))
    names = ("‖e‖", "$e_x$", "$e_y$", "$e_z$")
    for ctrl in ctrls:
        k, d = logs.first_seed(scen, ctrl)
        t = d["time_s"]
        e = np.column_stack([d["x_m"] - d["ref_x_m"], d["y_m"] - d["ref_y_m"],
                             d["z_m"] - d["ref_z_m"]]) * 100.0
        norm = np.linalg.norm(e, axis=1)
        c = color_of(ctrl)
        axes[0].plot(t, norm, color=c, linewidth=1.2,
                     label="%s%s  (RMSE %.1f cm)" % (label_of(ctrl), seed_note(k), rms(norm)))
        for i in range(3):
            axes[i + 1].plot(t, e[:, i], color=c, linewidth=1.0)
    for ax, n in zip(axes, names):
        ax.set_ylabel("%s [cm]" % n)
        ax.grid(True, alpha=0.3)
    for ax in axes[1:]:
        ax.axhline(0.0, color="0.5", linewidth=0.6)
    axes[0].set_ylim(bottom=0.0)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title("Fig. 7: aggressive trajectory position error in wind")
    save(fig, outdir, "aggressive_wind_error.png", written)


def plot_solve_time(logs, outdir, written):
    scen = "aggressive_wind"
    ctrls = logs.controllers(scen)
    if not ctrls:
        return
    fig, ax = plt.subplots(figsize=(8.0, 4.5))
    drawn = 0
    for ctrl in ctrls:
        k, d = logs.first_seed(scen, ctrl)
        t, st = d["time_s"], d["solve_time_us"]
        ok = np.isfinite(st) & (st > 0)
        if not ok.any():
            continue  # e.g. PID: no solver, nothing to show on a log axis
        failed = np.array([s != "ok" for s in d["status"]])
        label = "%s%s  (mean %.3g µs, median %.3g µs)" % (
            label_of(ctrl), seed_note(k), float(np.mean(st[ok])), float(np.median(st[ok])))
        ax.plot(t[ok], st[ok], color=color_of(ctrl), linewidth=0.8, label=label)
        bad = failed & ok
        if bad.any():
            ax.plot(t[bad], st[bad], "x", color=color_of(ctrl), markersize=5,
                    label="%s: %d tick(s) status ≠ ok" % (label_of(ctrl), int(bad.sum())))
        drawn += 1
    if drawn == 0:
        plt.close(fig)
        return
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * 10.0)  # head room for the legend above the spikes
    ax.set_xlabel("time [s]")
    ax.set_ylabel("solve time per tick [µs]")
    ax.set_title("Fig. 9: solve time during the aggressive trajectory")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    save(fig, outdir, "solve_time.png", written)


# ----------------------------------------------------------------------------- main


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        sys.stderr.write(__doc__)
        return 0 if len(argv) == 2 else 2
    root = argv[1]
    if not os.path.isdir(root):
        sys.stderr.write("plot_compare.py: %s is not a directory\n" % root)
        return 2
    runs = discover(root)
    if not runs:
        sys.stderr.write("plot_compare.py: no run logs under %s; nothing to plot\n"
                         % os.path.join(root, "runs"))
        return 0
    logs = Logs(runs)
    try:  # read (and so validate) every log first: a malformed one leaves no partial output
        for scen in runs:
            for ctrl in runs[scen]:
                logs.all_seeds(scen, ctrl)
    except InputError as exc:
        sys.stderr.write("plot_compare.py: malformed log: %s\n" % exc)
        return 1
    outdir = os.path.join(root, "plots")
    os.makedirs(outdir, exist_ok=True)
    meta = read_meta(root)
    written = []
    try:
        starts = meta.get("metrics_start_s", {}) if isinstance(meta.get("metrics_start_s"), dict) else {}
        plot_hover_xy(logs, "hover_no_wind", outdir, written, 3, "x–y error while hovering, no wind",
                      float(starts.get("hover_no_wind", 0.0)))
        plot_hover_xy(logs, "hover_wind", outdir, written, 4, "x–y error while hovering in wind",
                      float(starts.get("hover_wind", 0.0)))
        plot_step(logs, outdir, written, meta)
        plot_step(logs, outdir, written, meta, "step_x_large", "8 m step in x at the limits",
                  "Thrust command during the 8 m step", altitude=True)
        plot_aggressive(logs, outdir, written)
        plot_solve_time(logs, outdir, written)
    except InputError as exc:
        sys.stderr.write("plot_compare.py: malformed log: %s\n" % exc)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
