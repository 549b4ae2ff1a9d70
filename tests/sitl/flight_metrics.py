"""Figures of one `mavmpc fly` log (log.csv: the vehicle's own estimate against the reference, on
the reference clock), per phase of the ArduPilot test flights (config/ardupilot/*.yaml): the
hover before the step, the step, the take-off, the circle at full speed. Each window is found
from the reference columns, so the same code measures our controllers and the autopilot's own
position controller."""
import csv
import math


def read_log(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items() if _is_number(v)} for r in rows]


def _is_number(v):
    try:
        float(v)
        return True
    except ValueError:
        return False


def _rmse(rows, keys=("x", "y", "z")):
    if not rows:
        return float("nan")
    s = sum(sum((r[f"{k}_m"] - r[f"ref_{k}_m"]) ** 2 for k in keys) for r in rows)
    return math.sqrt(s / len(rows))


def mission_top(rows):
    """The height of the mission (the highest reference) and when the reference first got there."""
    top = max(r["ref_z_m"] for r in rows)
    t = next(r["time_s"] for r in rows if r["ref_z_m"] >= top - 1e-3)
    return top, t


def descent_start(rows, top):
    """When the reference starts down for the landing (or the end)."""
    after = [r for r in rows if r["ref_z_m"] >= top - 1e-3]
    last = after[-1]["time_s"]
    return last


def step_metrics(rows, hold_s=2.0):
    """Hover RMSE before the step, and the step's rise time (10-90 %) and overshoot in x."""
    top, t_top = mission_top(rows)
    x0 = next(r["ref_x_m"] for r in rows if r["time_s"] >= t_top)
    t_step = next(r["time_s"] for r in rows if r["time_s"] > t_top and abs(r["ref_x_m"] - x0) > 0.01)
    x1 = next(r["ref_x_m"] for r in rows if r["time_s"] >= t_step + 0.05)
    t_end = descent_start(rows, top)
    hover = [r for r in rows if t_top + hold_s <= r["time_s"] < t_step]
    step = [r for r in rows if t_step <= r["time_s"] < t_end]
    amp = x1 - x0
    frac = [((r["x_m"] - x0) / amp, r["time_s"]) for r in step]
    t10 = next((t for f, t in frac if f >= 0.1), float("nan"))
    t90 = next((t for f, t in frac if f >= 0.9), float("nan"))
    overshoot = max(0.0, max(f for f, _ in frac) - 1.0) * 100.0 if frac else float("nan")
    climb = [r for r in rows if r["time_s"] < t_step]
    takeoff_overshoot = max(r["z_m"] for r in climb) - top
    return {
        "hover_rmse_m": _rmse(hover),
        "hover_s": hover[-1]["time_s"] - hover[0]["time_s"] if hover else 0.0,
        "step_rise_time_s": t90 - t10,
        "step_overshoot_pct": overshoot,
        "takeoff_overshoot_m": takeoff_overshoot,
    }


def circle_metrics(rows, speed_fraction=0.98):
    """RMSE over the part of the circle flown at full speed."""
    speeds = [math.hypot(r["ref_vx_mps"], r["ref_vy_mps"]) for r in rows]
    top_speed = max(speeds)
    full = [r for r, v in zip(rows, speeds) if v >= speed_fraction * top_speed]
    top, t_top = mission_top(rows)
    climb = [r for r in rows if r["time_s"] < (full[0]["time_s"] if full else t_top)]
    return {
        "circle_rmse_m": _rmse(full),
        "circle_s": full[-1]["time_s"] - full[0]["time_s"] if full else 0.0,
        "takeoff_overshoot_m": max(r["z_m"] for r in climb) - top if climb else float("nan"),
    }
