"""The C++ loops run with the GIL released: another Python thread runs meanwhile."""

import threading

import mavmpc
from conftest import VEHICLES


def test_simulator_advance_releases_the_gil():
    """While one thread is inside sim.advance(), this one sees the step count strictly between
    its start and end values: impossible if advance() held the GIL until it returned."""
    sim = mavmpc.MultirotorSim(mavmpc.load_vehicle(VEHICLES / "neo.yaml"))
    steps = 200000  # 200 s at 1 kHz
    t = threading.Thread(target=lambda: sim.advance(steps * sim.step_s))
    seen_between = 0
    t.start()
    while t.is_alive():
        if 0 < sim.step_count < steps:
            seen_between += 1
    t.join()
    assert sim.step_count == steps
    assert seen_between > 0
