"""States, references and predictions through numpy: shapes, frames and round trips."""

import math

import numpy as np
import pytest

import mavmpc
from conftest import SCENARIOS, VEHICLES

G = mavmpc.GRAVITY_MPS2


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@pytest.fixture(scope="module")
def neo():
    return mavmpc.load_vehicle(VEHICLES / "neo.yaml")


def test_state_round_trip_and_euler_convention():
    s = mavmpc.VehicleState()
    s.position_m = [1.0, 2.0, 3.0]
    s.velocity_mps = np.array([0.1, -0.2, 0.3])
    s.euler_rad = [0.1, 0.2, 0.3]
    s.body_rate_radps = [0.01, 0.02, 0.03]
    s.time_s = 4.5
    x = s.to_array()
    assert x.shape == (13,) and x.dtype == np.float64
    np.testing.assert_array_equal(x[0:3], [1.0, 2.0, 3.0])
    np.testing.assert_allclose(np.linalg.norm(x[6:10]), 1.0, atol=1e-15)
    back = mavmpc.VehicleState.from_array(x, time_s=4.5)
    np.testing.assert_array_equal(back.to_array(), x)
    np.testing.assert_allclose(back.euler_rad, [0.1, 0.2, 0.3], atol=1e-14)
    # ZYX: R_IB = Rz(yaw) Ry(pitch) Rx(roll), body to world.
    np.testing.assert_allclose(s.rotation_matrix, rot_z(0.3) @ rot_y(0.2) @ rot_x(0.1),
                               atol=1e-15)
    np.testing.assert_allclose(mavmpc.quaternion_from_euler(0.1, 0.2, 0.3), x[6:10], atol=1e-15)


def test_positive_pitch_tilts_thrust_to_plus_x_and_roll_to_minus_y():
    s = mavmpc.VehicleState()
    s.euler_rad = [0.0, 0.2, 0.0]
    assert s.rotation_matrix[:, 2][0] > 0.19
    s.euler_rad = [0.2, 0.0, 0.0]
    assert s.rotation_matrix[:, 2][1] < -0.19


def test_vector_fields_are_views_and_quaternions_must_be_unit():
    s = mavmpc.VehicleState()
    p = s.position_m  # a read-only view of the C++ member, no copy
    s.position_m = [0.0, 0.0, 5.0]
    assert p[2] == 5.0
    with pytest.raises(ValueError):
        p[2] = 1.0
    with pytest.raises(mavmpc.ConfigError, match="unit quaternion"):
        s.attitude_wxyz = [1.0, 0.1, 0.0, 0.0]
    with pytest.raises(TypeError):
        s.position_m = [1.0, 2.0]
    with pytest.raises(mavmpc.ConfigError):
        mavmpc.VehicleState.from_array(np.zeros(13))


def test_simulator_frames(neo):
    sim = mavmpc.MultirotorSim(neo)
    start = mavmpc.VehicleState(position_m=[1.0, 2.0, 3.0])
    sim.reset(start)
    hover = neo.mass_kg * G
    sim.set_command(mavmpc.AttitudeCommand(thrust_n=hover))
    sim.advance(1.0)
    assert sim.time_s == pytest.approx(1.0)
    x = sim.state_array()
    assert x.shape == (13,)
    np.testing.assert_array_equal(x, sim.state.to_array())
    np.testing.assert_allclose(x[0:3], [1.0, 2.0, 3.0], atol=1e-3)  # hover holds
    assert sim.rotor_speeds_radps.shape == (6,)
    # Positive pitch accelerates towards +x, positive roll towards -y (world frame).
    for roll, pitch, axis, sign in ((0.0, 0.1, 0, 1.0), (0.1, 0.0, 1, -1.0)):
        sim.reset(start)
        sim.set_command(mavmpc.AttitudeCommand(roll_rad=roll, pitch_rad=pitch,
                                               thrust_n=hover / math.cos(0.1)))
        sim.step(1000)
        v = sim.state.velocity_mps
        assert sign * v[axis] > 0.4, v
        assert abs(v[1 - axis]) < 0.05 and abs(v[2]) < 0.1, v


def test_reference_horizon_arrays(neo):
    c = mavmpc.LinearMpc(neo)
    h = c.make_horizon()
    assert len(h) == 21 and h.steps == 20 and h.dt_s == 0.1
    p = np.column_stack([np.linspace(0, 2, 21), np.zeros(21), np.ones(21)])
    h.set_arrays(p, yaw_rad=np.full(21, 0.5), t0_s=3.0)
    assert h.position_m.shape == (21, 3) and h.yaw_rad.shape == (21,)
    np.testing.assert_array_equal(h.position_m, p)
    assert h[20].time_s == pytest.approx(5.0) and h[-1].position_m[0] == 2.0
    with pytest.raises(mavmpc.ConfigError, match="has 20 rows"):
        h.set_arrays(p[:20])
    traj = mavmpc.load_scenario(SCENARIOS / "step_x.yaml").trajectory
    traj.sample_horizon(1.5, h)
    assert h[0].position_m[0] == 0.0 and h[10].position_m[0] == 2.0  # the step at t = 2 s


def hover_tick(neo, c, t, dx):
    s = mavmpc.VehicleState(position_m=[dx, 0.0, 1.0], time_s=t)
    h = c.make_horizon()
    h.fill(mavmpc.ReferencePoint(position_m=[0.0, 0.0, 1.0], time_s=t))
    return s, h


def test_nmpc_prepare_feedback_equals_update_and_exposes_the_prediction(neo):
    a, b = mavmpc.NonlinearMpc(neo), mavmpc.NonlinearMpc(neo)
    n = a.horizon_steps
    for k in range(5):
        s, h = hover_tick(neo, a, 0.01 * k, 0.5 - 0.05 * k)
        ua = a.update(s, h)
        ub = b.feedback(s, h)
        x, u = np.array(b.planned_states), np.array(b.planned_inputs)  # after the feedback
        assert b.prepare()  # the last observed interval, as update() does
        assert ua.command.to_array().tolist() == ub.command.to_array().tolist()
        assert str(ua.status) == "ok"
    assert x.shape == (n + 1, 9) and u.shape == (n, 3)
    np.testing.assert_allclose(x[0, 0:3], [0.3, 0.0, 1.0], atol=1e-9)  # x_0: the embedded state
    assert x[-1, 0] < x[0, 0]  # predicted to move back towards the reference (-x)
    assert u[0, 1] < 0  # by pitching backwards
    assert abs(u[0, 2] - G) < 3.0  # mass-normalised thrust near g
    with pytest.raises(ValueError):
        b.planned_states[0, 0] = 1.0  # a read-only view
    before = np.array(b.planned_states)
    s, h = hover_tick(neo, b, 0.05, 0.0)
    b.feedback(s, h)
    assert not np.array_equal(before, b.planned_states)  # the view is live


def test_update_with_bad_input_returns_a_status(neo):
    c = mavmpc.LinearMpc(neo)
    s, h = hover_tick(neo, c, 0.0, 0.0)
    s.position_m = [float("nan"), 0.0, 1.0]
    out = c.update(s, h)
    assert str(out.status) == "invalid_input"
    assert np.isfinite(out.command.to_array()).all()
    out = c.update(mavmpc.VehicleState(position_m=[0, 0, 1]), mavmpc.ReferenceHorizon(3, 0.1))
    assert out.status == mavmpc.ControllerStatus.invalid_input  # horizon too short


def test_lmpc_prediction_views(neo):
    c = mavmpc.LinearMpc(neo)
    s, h = hover_tick(neo, c, 0.0, 1.0)
    out = c.update(s, h, external_force_n=[0.0, 0.0, 0.0])
    assert c.planned_inputs.shape == (20, 3) and c.state_reference.shape == (21, 8)
    assert c.planned_inputs[0, 1] < 0  # pitch back towards the reference at x = 0
    assert out.command.pitch_rad < 0 and out.info.iterations >= 0
    assert c.condensed_hessian.shape == (60, 60)
    np.testing.assert_allclose(c.condensed_hessian, c.condensed_hessian.T, atol=1e-9)


def test_observer_state_and_covariance(neo):
    o = mavmpc.DisturbanceObserver(neo)
    s = mavmpc.VehicleState(position_m=[1.0, 2.0, 3.0], time_s=0.0)
    assert str(o.update(s)) == "initialised"
    assert o.state.shape == (15,) and o.covariance.shape == (15, 15)
    np.testing.assert_array_equal(o.velocity_bias_mps, o.state[12:15])
    np.testing.assert_array_equal(o.state[0:3], [1.0, 2.0, 3.0])
    np.testing.assert_allclose(o.covariance, o.covariance.T)
    o.set_command(mavmpc.AttitudeCommand(thrust_n=neo.mass_kg * G))
    s.time_s = 0.01
    assert str(o.update(s)) == "ok"
    s.time_s = 0.005
    assert o.update(s) == mavmpc.ObserverStatus.rejected_out_of_order
    assert o.external_force_n.shape == (3,)
