#!/usr/bin/env python3
"""End-to-end software-in-the-loop flights: `mavmpc sim` (the simulator as a MAVLink vehicle) and
`mavmpc fly` (the on-board side) as two processes on loopback UDP, in real time. Each case is
bounded in time (a hung process is killed and the case fails) and checks what the issue asks:

  SCENARIO:CONTROLLER   the flight matches `mavmpc run` on the same scenario: no crash, position
                        RMSE within 20 % (the link adds latency; the figures are printed; 50 %
                        for a sanitizer build, --sanitized, whose controller is slower)
  link_loss:CTRL        a 0.5 s outage: fly reports the stale state and recovers; a 3 s outage:
                        fly stops commanding (exit 3), the simulated autopilot levels and holds
  fallback_messages:CTRL  the vehicle refuses ODOMETRY: fly flies on LOCAL_POSITION_NED +
                        ATTITUDE_QUATERNION
  sigint:CTRL           SIGINT mid-flight: hover set-points, outputs written, exit 130
  sigint_on_ground:CTRL SIGINT while waiting on the ground: idle set-points, a disarm, exit 130
"""
import argparse
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time


def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    print(("ok:   " if cond else "FAIL: ") + msg)
    if not cond:
        sys.exit(1)


def run_reference(args, scenario, controller, out):
    cmd = [args.mavmpc, "run", "--scenario", scenario, "--controller", controller, "--out", out,
           "--quiet"]
    r = subprocess.run(cmd, timeout=300)
    check(r.returncode == 0, f"mavmpc run {os.path.basename(scenario)} {controller}")
    with open(os.path.join(out, "results.json")) as f:
        return json.load(f)


def fly_with_sim(args, scenario, controller, out, fly_extra=(), sim_extra=(), timeout_s=None,
                 interrupt_after_s=None):
    """Starts fly (listening) and then sim (sending to it); returns (fly rc, sim rc)."""
    port = free_udp_port()
    os.makedirs(out, exist_ok=True)
    fly_cmd = [args.mavmpc, "fly", "--scenario", scenario, "--controller", controller,
               "--mavlink", f"udpin://127.0.0.1:{port}", "--out", os.path.join(out, "fly"),
               "--offboard", "--arm", *fly_extra]
    sim_cmd = [args.mavmpc, "sim", "--scenario", scenario, "--mavlink",
               f"udpout://127.0.0.1:{port}", "--out", os.path.join(out, "sim"), *sim_extra]
    with open(os.path.join(out, "fly.txt"), "w") as fly_log, \
         open(os.path.join(out, "sim.txt"), "w") as sim_log:
        fly = subprocess.Popen(fly_cmd, stdout=fly_log, stderr=subprocess.STDOUT)
        time.sleep(0.3)  # fly listens before the vehicle talks, as with a real autopilot
        sim = subprocess.Popen(sim_cmd, stdout=sim_log, stderr=subprocess.STDOUT)
        deadline = time.time() + (timeout_s or 120)
        if interrupt_after_s is not None:
            time.sleep(interrupt_after_s)
            fly.send_signal(signal.SIGINT)
        rcs = []
        for p, name in ((fly, "fly"), (sim, "sim")):
            try:
                rcs.append(p.wait(timeout=max(1.0, deadline - time.time())))
            except subprocess.TimeoutExpired:
                fly.kill()
                sim.kill()
                fail(f"{name} did not exit by itself in time (see {out})")
    for name in ("fly.txt", "sim.txt"):
        with open(os.path.join(out, name)) as f:
            print(f"--- {name}\n" + f.read().rstrip())
    return rcs[0], rcs[1]


def load(out, *parts):
    with open(os.path.join(out, *parts)) as f:
        return json.load(f)


def sim_log(out):
    rows = []
    with open(os.path.join(out, "sim", "sim_log.csv")) as f:
        header = f.readline().strip().split(",")
        for line in f:
            rows.append(dict(zip(header, map(float, line.strip().split(",")))))
    return rows


def case_tracking(args, scenario_name, controller, work):
    scenario = os.path.join(args.source, "config", "scenarios", scenario_name + ".yaml")
    ref = run_reference(args, scenario, controller, os.path.join(work, "run"))
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, work)
    check(fly_rc == 0, f"fly exits 0 (got {fly_rc})")
    check(sim_rc == 0, f"sim exits 0 (got {sim_rc})")
    res = load(work, "fly", "results.json")
    sim = load(work, "sim", "sim_results.json")
    check(not res["crashed"] and not sim["crashed"], "no crash")
    check(res["end"] == "duration", f"flew the whole duration (end: {res['end']})")
    ratio = res["rmse_m"]["xyz"] / ref["rmse_m"]["xyz"]
    link = res["link"]
    print(f"RMSE over MAVLink {res['rmse_m']['xyz'] * 100:.2f} cm, mavmpc run "
          f"{ref['rmse_m']['xyz'] * 100:.2f} cm (ratio {ratio:.3f}); odometry age p50 "
          f"{link['odometry_age_ms']['p50']:.2f} ms p99 {link['odometry_age_ms']['p99']:.2f} ms; "
          f"odometry -> set-point p50 {link['odometry_to_setpoint_us']['p50']:.0f} us p99 "
          f"{link['odometry_to_setpoint_us']['p99']:.0f} us; sim overruns "
          f"{sim['realtime_overruns']}")
    # The link adds latency; so does a sanitizer build's slower controller (odometry -> set-point
    # p50 4 ms for the NMPC under ASan, against about 1 ms), which `mavmpc run` does not see.
    bound = 1.5 if args.sanitized else 1.2
    check(0.8 <= ratio <= bound,
          f"RMSE within {round((bound - 1) * 100)} % of mavmpc run"
          + (" (a sanitizer build: its controller is several times slower)" if args.sanitized
             else ""))
    check(link["crc_errors"] == 0 and link["sequence_gaps"] == 0, "no CRC errors, no lost frames")
    check(link["clock_synchronised"], "clock synchronised by TIMESYNC")
    check(sim["setpoints_received"] > 0.9 * res["duration_s"] * 100,
          f"the vehicle received the set-points ({sim['setpoints_received']})")
    check(sim["setpoints_rejected"] == 0, "no set-point rejected by the vehicle")


def case_link_loss(args, controller, work):
    scenario = os.path.join(args.source, "config", "scenarios", "hover_no_wind.yaml")
    # A 0.35 s outage mid-flight (shorter than the vehicle's 0.5 s offboard-loss timeout): the
    # watchdog holds hover, then tracking resumes.
    short = os.path.join(work, "short")
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, short, fly_extra=["--duration", "7"],
                                  sim_extra=["--outage", "4:0.35"])
    res = load(short, "fly", "results.json")
    check(fly_rc == 0 and sim_rc == 0, f"0.35 s outage: both exit 0 (fly {fly_rc}, sim {sim_rc})")
    check(res["end"] == "duration", "0.35 s outage: fly recovers and flies the whole duration")
    check(res["stale_state_ticks"] > 5, f"0.35 s outage: reported as stale ({res['stale_state_ticks']} ticks)")
    check(res["link"]["odometry_gaps"] >= 1, "0.35 s outage: state fresh again afterwards")
    check(any("state fresh again" in e for e in res["events"]), "0.35 s outage: the event is logged")
    check(res["max_error_m"] < 0.3, f"0.35 s outage: stays within 0.3 m ({res['max_error_m']:.3f} m)")
    # A 0.8 s outage: the vehicle's offboard-loss failsafe (0.5 s) puts it back in its own hold
    # mode; fly sees the mode change in the next heartbeat, stops commanding and says so (exit 6),
    # where it used to fly on, report tracking and exit 0.
    mid = os.path.join(work, "mid")
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, mid, fly_extra=["--duration", "9"],
                                  sim_extra=["--outage", "4:0.8"])
    res = load(mid, "fly", "results.json")
    check(fly_rc == 6, f"0.8 s outage: fly exits 6 (the vehicle took over), got {fly_rc}")
    check(res["end"] == "vehicle_took_over" and "left OFFBOARD for POSCTL" in res["end_detail"],
          f"0.8 s outage: the end names the mode change ({res['end']}: {res['end_detail']})")
    # A 3 s outage: fly stops commanding, the vehicle's failsafe levels it and holds.
    long = os.path.join(work, "long")
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, long, fly_extra=["--duration", "20"],
                                  sim_extra=["--outage", "4:3", "--exit-after-silence", "6"])
    res = load(long, "fly", "results.json")
    sim = load(long, "sim", "sim_results.json")
    check(fly_rc == 3, f"3 s outage: fly exits 3 (link lost), got {fly_rc}")
    check(res["end"] == "link_lost", f"3 s outage: end is link_lost ({res['end']})")
    check(sim_rc == 0 and not sim["crashed"], "3 s outage: the simulated vehicle does not crash")
    rows = sim_log(long)
    after = [r for r in rows if r["failsafe"] > 0.5]
    check(len(after) > 100, f"3 s outage: the vehicle's failsafe engaged ({len(after)} samples)")
    tilt = max(math.degrees(math.acos(max(-1, min(1, math.cos(r["roll"]) * math.cos(r["pitch"])))))
               for r in after[50:])
    z0 = after[0]["z"]
    dz = max(abs(r["z"] - z0) for r in after)
    check(tilt < 3.0, f"3 s outage: level after the failsafe (max tilt {tilt:.2f} deg)")
    check(dz < 0.5, f"3 s outage: holds altitude within 0.5 m ({dz:.3f} m)")


def case_fallback(args, controller, work):
    scenario = os.path.join(args.source, "config", "scenarios", "hover_no_wind.yaml")
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, work, fly_extra=["--duration", "5"],
                                  sim_extra=["--no-odometry"])
    res = load(work, "fly", "results.json")
    check(fly_rc == 0 and sim_rc == 0, f"both exit 0 (fly {fly_rc}, sim {sim_rc})")
    check(any("LOCAL_POSITION_NED + ATTITUDE_QUATERNION" in e for e in res["events"]),
          "flies on LOCAL_POSITION_NED + ATTITUDE_QUATERNION")
    check(res["link"]["messages_in"]["ODOMETRY"] == 0, "no ODOMETRY was sent")
    check(res["rmse_m"]["xyz"] < 0.05, f"hovers (RMSE {res['rmse_m']['xyz'] * 100:.2f} cm)")


def short_scenario(args, name, duration_s, work):
    """A copy of a shipped scenario lasting duration_s (so the simulated vehicle, which flies the
    scenario's duration, does not outlive a flight that is refused)."""
    with open(os.path.join(args.source, "config", "scenarios", name)) as f:
        text = f.read()
    vehicles = os.path.join(args.source, "config", "vehicles") + "/"
    lines = []
    for line in text.splitlines():
        if line.startswith("duration_s:"):
            line = f"duration_s: {duration_s}"
        if line.strip().startswith("start_s:"):  # metrics.start_s: from the start
            line = line.split("start_s:")[0] + "start_s: 0"
        lines.append(line.replace("../vehicles/", vehicles))
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def case_reference_origin(args, controller, work):
    # The vehicle starts 3 m from the scenario's first point (its EKF origin elsewhere).
    scenario = short_scenario(args, "hover_no_wind.yaml", 4, work)
    start = os.path.join(work, "start")
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, start, fly_extra=["--duration", "4"],
                                  sim_extra=["--start-offset", "3,-1,0.5"])
    res = load(start, "fly", "results.json")
    check(fly_rc == 0, f"--reference start (the default): flies where the vehicle is (exit {fly_rc})")
    off = res["reference_offset_m"]
    check(abs(off[0] - 3) < 0.05 and abs(off[1] + 1) < 0.05 and abs(off[2] - 0.5) < 0.05,
          f"the reference moved by the vehicle's offset ({off})")
    check(res["rmse_m"]["xyz"] < 0.05, f"and hovers there (RMSE {res['rmse_m']['xyz'] * 100:.2f} cm)")
    absolute = os.path.join(work, "absolute")
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, absolute,
                                  fly_extra=["--duration", "4", "--reference", "absolute"],
                                  sim_extra=["--start-offset", "3,-1,0.5", "--exit-after-silence", "2"])
    res = load(absolute, "fly", "results.json")
    check(fly_rc == 1 and "from the reference's start" in res["end_detail"],
          f"--reference absolute 3.2 m away: refused before commanding (exit {fly_rc}: "
          f"{res['end_detail']})")
    check(res["link"]["messages_out"]["SET_ATTITUDE_TARGET"] == 0, "no set-point was sent")


def case_sigint(args, controller, work):
    scenario = os.path.join(args.source, "config", "scenarios", "step_x.yaml")
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, work, interrupt_after_s=4.0)
    res = load(work, "fly", "results.json")
    sim = load(work, "sim", "sim_results.json")
    check(fly_rc == 130, f"fly exits 130 after SIGINT (got {fly_rc})")
    check(res["end"] == "interrupted", "results.json says interrupted")
    check(sim_rc == 0 and not sim["crashed"], "the vehicle does not crash")
    check(res["duration_s"] < 5.0, f"stopped early ({res['duration_s']:.2f} s flown)")
    # The shutdown hover (1 s) goes out at the control rate (100 Hz), not at the rate of whatever
    # comes in (it used to follow the incoming traffic: 310-342 set-points a second).
    with open(os.path.join(work, "fly", "log.csv")) as f:
        ticks = sum(1 for _ in f) - 1
    extra = res["link"]["messages_out"]["SET_ATTITUDE_TARGET"] - ticks
    check(80 <= extra <= 110, f"shutdown hover at the control rate ({extra} set-points in 1 s)")


def case_sigint_on_ground(args, controller, work):
    # Interrupted while it waits on the ground for the spool-up: a hover thrust would lift it off.
    scenario = short_scenario(args, "takeoff_mission_land.yaml", 12, work)
    fly_rc, sim_rc = fly_with_sim(args, scenario, controller, work,
                                  fly_extra=["--spool-up", "8"], interrupt_after_s=3.0)
    res = load(work, "fly", "results.json")
    check(fly_rc == 130, f"fly exits 130 after SIGINT (got {fly_rc})")
    check(res["end"] == "interrupted", "results.json says interrupted")
    check(any("interrupted on the ground" in e for e in res["events"]),
          "it says it was interrupted on the ground")
    rows = sim_log(work)
    check(rows and max(r["z"] for r in rows) < 0.02,
          f"the vehicle never left the ground (max z {max(r['z'] for r in rows):.3f} m)")
    offboard = [r for r in rows if r["offboard"] > 0.5]
    check(offboard and max(r["cmd_thrust"] for r in offboard) < 1e-9,
          f"fly commanded no thrust ({len(offboard)} samples in offboard)")
    check(rows[0]["armed"] > 0.5 and rows[-1]["armed"] < 0.5, "fly disarmed the vehicle")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mavmpc", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--sanitized", action="store_true",
                    help="mavmpc is a sanitizer build: the tracking bound allows its slower "
                         "controller")
    args = ap.parse_args()
    name, controller = args.case.split(":")
    work = os.path.join(args.work, args.case.replace(":", "."))
    os.makedirs(work, exist_ok=True)
    if name == "link_loss":
        case_link_loss(args, controller, work)
    elif name == "fallback_messages":
        case_fallback(args, controller, work)
    elif name == "sigint":
        case_sigint(args, controller, work)
    elif name == "sigint_on_ground":
        case_sigint_on_ground(args, controller, work)
    elif name == "reference_origin":
        case_reference_origin(args, controller, work)
    else:
        case_tracking(args, name, controller, work)
    print("PASS " + args.case)


if __name__ == "__main__":
    main()
