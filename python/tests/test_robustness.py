"""Bad input from Python names what is wrong, and Ctrl-C stops long calls promptly."""

import math
import os
import signal
import subprocess
import sys
import time

import pytest

import mavmpc
from conftest import SCENARIOS, VEHICLES


def test_a_nan_in_a_settings_dict_names_its_key():
    scenario = {"vehicle": str(VEHICLES / "neo.yaml"), "duration_s": 5,
                "trajectory": {"type": "hover", "position_m": [0, 0, math.nan]}}
    with pytest.raises(mavmpc.ConfigError, match=r"<dict>: 'trajectory.position_m\[2\]' = nan: "
                                                 r"must be a finite number"):
        mavmpc.load_scenario(scenario)
    with pytest.raises(mavmpc.ConfigError, match=r"'mass_kg' = inf"):
        mavmpc.load_vehicle({"mass_kg": math.inf})


def test_the_simulator_refuses_nan_commands_and_rotors_it_does_not_have():
    sim = mavmpc.MultirotorSim(mavmpc.load_vehicle(VEHICLES / "neo.yaml"))
    bad = mavmpc.AttitudeCommand()
    bad.thrust_n = math.nan
    with pytest.raises(mavmpc.ConfigError, match="the command must be finite"):
        sim.set_command(bad)
    rotors = len(sim.rotor_speeds_radps)
    for index in (-1, rotors, 99):
        with pytest.raises(mavmpc.ConfigError, match=rf"rotor_index = {index}: must be in "
                                                     rf"\[0, {rotors - 1}\]"):
            sim.fail_rotor(index)
    with pytest.raises(mavmpc.ConfigError, match=f"needs {rotors} finite rotor speeds, got 2"):
        sim.set_rotor_speed_command([1.0, 2.0])
    with pytest.raises(mavmpc.ConfigError, match="NaN"):
        sim.set_rotor_speed_command([math.nan] * rotors)
    assert sim.fail_rotor(0) in (True, False)  # a rotor it has is still accepted
    # A duration that would run for ages is refused, not run.
    with pytest.raises(mavmpc.ConfigError, match=r"duration_s = .*: must be in \[0, 1000000\]"):
        sim.advance(1e12)
    with pytest.raises(mavmpc.ConfigError, match="duration_s"):
        sim.advance(math.nan)


def interrupted(code):
    """Runs `code` in a fresh Python, sends SIGINT once it prints 'started', and returns its
    stderr and the seconds from the signal to its exit (None if it had to be killed)."""
    env = dict(os.environ)
    # As at a terminal: a shell that starts a job in the background (a CI runner may) leaves
    # SIGINT ignored, and Python then never installs its KeyboardInterrupt handler.
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)  # inside the long call
    child.send_signal(signal.SIGINT)
    sent = time.monotonic()
    try:
        _, err = child.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        child.kill()
        child.communicate()
        return "", None
    return err, time.monotonic() - sent


def test_ctrl_c_stops_a_run_with_keyboard_interrupt():
    code = (
        "import mavmpc\n"
        f"s = mavmpc.load_scenario({str(SCENARIOS / 'hover_wind.yaml')!r})\n"
        "s.duration_s = 9000\n"
        "print('started', flush=True)\n"
        "mavmpc.run(s, 'lmpc')\n"
        "print('finished')\n")
    err, after_s = interrupted(code)
    assert after_s is not None, "Ctrl-C did not stop mavmpc.run"
    assert "KeyboardInterrupt" in err


def test_ctrl_c_stops_a_long_advance_with_keyboard_interrupt():
    code = (
        "import mavmpc\n"
        f"sim = mavmpc.MultirotorSim(mavmpc.load_vehicle({str(VEHICLES / 'neo.yaml')!r}))\n"
        "print('started', flush=True)\n"
        "sim.advance(1e6)\n")
    err, after_s = interrupted(code)
    assert after_s is not None, "Ctrl-C did not stop advance()"
    assert "KeyboardInterrupt" in err
