"""A controller written in Python, run by the C++ closed-loop runner."""

import math

import numpy as np
import pytest

import mavmpc
from conftest import SCENARIOS

G = mavmpc.GRAVITY_MPS2


class PdController:
    """Position PD with gravity and F_ext compensation, written from the frames in the README:
    thrust direction R e_z = (cos(roll) sin(pitch), -sin(roll), cos(roll) cos(pitch)) at yaw 0."""

    name = "py_pd"

    def __init__(self, vehicle, kp=4.0, kd=3.0):
        self.vehicle, self.kp, self.kd = vehicle, kp, kd
        self.inputs, self.commands = [], []

    def update(self, input):
        s, ref = input.state, input.reference[0]
        m, lim = self.vehicle.mass_kg, self.vehicle.limits
        a = (self.kp * (ref.position_m - s.position_m)
             + self.kd * (ref.velocity_mps - s.velocity_mps)
             + np.array([0.0, 0.0, G]) - input.external_force_n / m)
        thrust = float(np.clip(m * np.linalg.norm(a), lim.thrust_min_n, lim.thrust_max_n))
        pitch = math.atan2(a[0], a[2])
        roll = math.asin(-a[1] / np.linalg.norm(a))
        gains = self.vehicle.attitude_model  # the attitude loop settles at k * command (eq. 5)
        cmd = mavmpc.AttitudeCommand(
            roll_rad=float(np.clip(roll / gains.roll_gain, -lim.roll_max_rad, lim.roll_max_rad)),
            pitch_rad=float(np.clip(pitch / gains.pitch_gain, -lim.pitch_max_rad,
                                    lim.pitch_max_rad)),
            yaw_rate_radps=float(-1.5 * s.euler_rad[2]), thrust_n=thrust)
        self.inputs.append(input)
        self.commands.append(cmd.to_array())
        return cmd


def hover_with_push(force_x_n=3.0, duration_s=10.0):
    s = mavmpc.load_scenario(SCENARIOS / "hover_no_wind.yaml")
    s.duration_s = duration_s
    s.metrics_start_s = min(5.0, 0.5 * duration_s)
    s.external_force_n = [force_x_n, 0.0, 0.0]  # a constant push: without feedback it drifts off
    return s


def test_python_pd_flies_a_hover_against_a_push():
    s = hover_with_push()
    pd = PdController(s.model_vehicle)
    results, log = mavmpc.run(s, pd)
    assert results["controller"] == "py_pd"
    assert not results["crashed"], results["crash_reason"]
    assert results["rmse_m"]["xyz"] < 0.02  # the observer's F_ext lets a PD hold it
    assert results["max_error_m"] < 0.05
    # The runner sent exactly what the Python controller returned, and gave it the logged state.
    assert len(pd.commands) == len(log["time_s"])
    np.testing.assert_array_equal(np.array(pd.commands)[:, 0], log["cmd_roll_rad"])
    np.testing.assert_array_equal(np.array(pd.commands)[:, 3], log["cmd_thrust_n"])
    np.testing.assert_array_equal([i.state.position_m[0] for i in pd.inputs], log["est_x_m"])
    np.testing.assert_array_equal([i.external_force_n[0] for i in pd.inputs], log["fext_est_x_n"])
    assert pd.inputs[-1].reference.steps == 0  # no horizon_steps: only the current point


def test_the_push_is_real():
    class Hover:  # level hover thrust, no feedback
        def update(self, input):
            return mavmpc.AttitudeCommand(thrust_n=3.42 * G)

    results, _ = mavmpc.run(hover_with_push(duration_s=10.0), Hover())
    assert results["crashed"] or results["max_error_m"] > 1.0


def test_python_wrapper_of_lmpc_equals_the_builtin():
    """A Python controller that delegates to LinearMpc flies exactly the built-in's run."""
    s = mavmpc.load_scenario(SCENARIOS / "step_x.yaml")

    class Wrapped:
        def __init__(self):
            self.inner = mavmpc.LinearMpc(s.model_vehicle, s.lmpc)
            self.horizon_steps = self.inner.horizon_steps
            self.horizon_dt_s = self.inner.horizon_dt_s
            self.resets = 0

        def reset(self):
            self.resets += 1
            self.inner.reset()

        def update(self, input):
            return self.inner.update(input)  # a ControllerOutput, passed through whole

    w = Wrapped()
    ours, log = mavmpc.run(s, w)
    builtin, blog = mavmpc.run(s, "lmpc")
    assert w.resets >= 1
    for key in ("rmse_m", "max_error_m", "step", "saturation_fraction", "crashed"):
        assert ours[key] == builtin[key], key
    np.testing.assert_array_equal(log["cmd_pitch_rad"], blog["cmd_pitch_rad"])
    assert list(log["status"]) == list(blog["status"])


def test_exception_in_update_stops_the_run_and_is_raised():
    class Broken:
        calls = 0

        def update(self, input):
            Broken.calls += 1
            if Broken.calls == 5:
                raise ZeroDivisionError("boom at tick 5")
            return mavmpc.AttitudeCommand(thrust_n=3.42 * G)

    with pytest.raises(ZeroDivisionError, match="boom at tick 5"):
        mavmpc.run(hover_with_push(0.0, 5.0), Broken())
    assert Broken.calls == 5  # the run stopped at the failing tick


def test_wrong_return_type_and_missing_update():
    class Wrong:
        def update(self, input):
            return [0.0, 0.0, 0.0, 33.0]

    with pytest.raises(TypeError, match="must return a mavmpc.AttitudeCommand"):
        mavmpc.run(hover_with_push(0.0, 1.0), Wrong())
    with pytest.raises(mavmpc.ConfigError, match="needs an update"):
        mavmpc.run(hover_with_push(0.0, 1.0), object())

    class BadHorizon:
        horizon_steps = -2

        def update(self, input):
            return mavmpc.AttitudeCommand()

    with pytest.raises(mavmpc.ConfigError, match="horizon_steps"):
        mavmpc.run(hover_with_push(0.0, 1.0), BadHorizon())


def test_out_of_limit_command_ends_the_run_as_crashed():
    class TooStrong:
        def update(self, input):
            return mavmpc.AttitudeCommand(thrust_n=1000.0)

    results, log = mavmpc.run(hover_with_push(0.0, 2.0), TooStrong())
    assert results["crashed"] and "out-of-limit" in results["crash_reason"]
    assert len(log["time_s"]) == 1
