"""Type stubs of the compiled part of the package (mavmpc._mavmpc), kept by hand (first drafted
with mypy's stubgen): python/tests/test_stubs.py checks them against the module (the same names
at module level and in every class, of the same kind, with the parameter names of the pybind11
signatures). Arrays are numpy float64 arrays; where the module takes one, any array-like of the
right shape is converted (lists included). run() and compare() are the package's (__init__.py),
which take paths as well."""

from typing import Any, ClassVar, Dict, List, Optional, Tuple, overload

import numpy
import numpy.typing

_Array = numpy.typing.NDArray[numpy.float64]
_ArrayIn = numpy.typing.ArrayLike

# What pybind11 gives every enum class (each has its own copy at run time).
class _Enum:
    def __init__(self, value: int) -> None: ...
    def __eq__(self, other: object) -> bool: ...
    def __getstate__(self) -> int: ...
    def __hash__(self) -> int: ...
    def __index__(self) -> int: ...
    def __int__(self) -> int: ...
    def __ne__(self, other: object) -> bool: ...
    def __setstate__(self, state: int) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...

GRAVITY_MPS2: float

class AttitudeCommand:
    pitch_rad: float
    roll_rad: float
    thrust_n: float
    yaw_rate_radps: float
    def __init__(self, roll_rad: float = ..., pitch_rad: float = ..., yaw_rate_radps: float = ..., thrust_n: float = ...) -> None: ...
    @staticmethod
    def from_array(u: _ArrayIn) -> AttitudeCommand: ...
    def to_array(self) -> _Array: ...

class AttitudeControllerGains:
    fields: ClassVar[List[str]] = ...  # read-only
    pitch_command_scale: float
    pitch_p: float
    rate_d: float
    rate_hz: float
    rate_p_pitch: float
    rate_p_roll: float
    rate_p_yaw: float
    roll_command_scale: float
    roll_p: float
    def __init__(self, *, rate_hz: float = ..., roll_p: float = ..., pitch_p: float = ..., roll_command_scale: float = ..., pitch_command_scale: float = ..., rate_p_roll: float = ..., rate_p_pitch: float = ..., rate_p_yaw: float = ..., rate_d: float = ...) -> None: ...

class AttitudeLoopModel:
    fields: ClassVar[List[str]] = ...  # read-only
    delay_s: float
    pitch_gain: float
    pitch_time_constant_s: float
    roll_gain: float
    roll_time_constant_s: float
    def __init__(self, *, roll_time_constant_s: float = ..., pitch_time_constant_s: float = ..., roll_gain: float = ..., pitch_gain: float = ..., delay_s: float = ...) -> None: ...

class CommandLimits:
    fields: ClassVar[List[str]] = ...  # read-only
    pitch_max_rad: float
    roll_max_rad: float
    thrust_max_n: float
    thrust_min_n: float
    yaw_rate_max_radps: float
    def __init__(self, *, roll_max_rad: float = ..., pitch_max_rad: float = ..., yaw_rate_max_radps: float = ..., thrust_min_n: float = ..., thrust_max_n: float = ...) -> None: ...

class ConfigError(ValueError): ...

class Controller:
    def make_horizon(self) -> ReferenceHorizon: ...
    def reset(self) -> None: ...
    @overload
    def update(self, state: VehicleState, reference: ReferenceHorizon, external_force_n: Optional[_ArrayIn] = ..., state_age_s: float = ...) -> ControllerOutput: ...
    @overload
    def update(self, input: ControllerInput) -> ControllerOutput: ...
    @property
    def horizon_dt_s(self) -> float: ...
    @property
    def horizon_steps(self) -> int: ...
    @property
    def name(self) -> str: ...

class ControllerInput:
    external_force_n: _Array
    reference: ReferenceHorizon
    state: VehicleState
    state_age_s: float
    def __init__(self, state: VehicleState, reference: ReferenceHorizon, external_force_n: _ArrayIn = ..., state_age_s: float = ...) -> None: ...

class ControllerOutput:
    command: AttitudeCommand
    info: SolverInfo
    saturated: bool
    status: ControllerStatus
    def __init__(self, command: AttitudeCommand, status: ControllerStatus = ..., info: SolverInfo = ..., saturated: bool = ...) -> None: ...

class ControllerStatus(_Enum):
    __members__: ClassVar[Dict[str, ControllerStatus]]  # read-only
    deadline: ClassVar[ControllerStatus]
    invalid_input: ClassVar[ControllerStatus]
    iteration_limit: ClassVar[ControllerStatus]
    ok: ClassVar[ControllerStatus]
    reference_limited: ClassVar[ControllerStatus]
    solver_failed: ClassVar[ControllerStatus]
    stale_state: ClassVar[ControllerStatus]

class DisturbanceObserver:
    def __init__(self, vehicle: VehicleParams, settings: DisturbanceObserverSettings = ...) -> None: ...
    def reset(self) -> None: ...
    def set_command(self, command: AttitudeCommand) -> None: ...
    def update(self, odometry: VehicleState) -> ObserverStatus: ...
    @property
    def covariance(self) -> _Array: ...
    @property
    def external_force_n(self) -> _Array: ...
    @property
    def initialised(self) -> bool: ...
    @property
    def outliers_rejected(self) -> int: ...
    @property
    def raw_force_n(self) -> _Array: ...
    @property
    def repairs(self) -> int: ...
    @property
    def state(self) -> _Array: ...
    @property
    def time_s(self) -> float: ...
    @property
    def velocity_bias_mps(self) -> _Array: ...

class DisturbanceObserverSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    attitude_noise_rad: float
    attitude_process_noise: float
    calibration_duration_s: float
    estimate_velocity_bias: bool
    force_offset_n: _Array
    force_random_walk_n: float
    initial_force_std_n: float
    initial_velocity_bias_std_mps: float
    max_force_n: float
    max_gap_s: float
    max_velocity_bias_mps: float
    outlier_gate_sigma: float
    outlier_max_consecutive: int
    position_noise_m: float
    position_process_noise: float
    velocity_bias_random_walk_mps: float
    velocity_noise_mps: float
    velocity_process_noise: float
    def __init__(self, *, position_noise_m: float = ..., velocity_noise_mps: float = ..., attitude_noise_rad: float = ..., position_process_noise: float = ..., velocity_process_noise: float = ..., attitude_process_noise: float = ..., force_random_walk_n: float = ..., initial_force_std_n: float = ..., max_force_n: float = ..., max_gap_s: float = ..., outlier_gate_sigma: float = ..., outlier_max_consecutive: int = ..., calibration_duration_s: float = ..., force_offset_n: _ArrayIn = ..., estimate_velocity_bias: bool = ..., velocity_bias_random_walk_mps: float = ..., initial_velocity_bias_std_mps: float = ..., max_velocity_bias_mps: float = ...) -> None: ...
    def validate(self) -> None: ...

class EstimatorErrorSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    correlation_time_s: float
    drift_m_per_sqrt_s: float
    position_std_m: float
    def __init__(self, *, position_std_m: float = ..., correlation_time_s: float = ..., drift_m_per_sqrt_s: float = ...) -> None: ...

class FaultSettings:
    drop_probability: float
    extra_latency_s: float
    latency_jitter_s: float
    model_gain_scale: float
    model_mass_scale: float
    model_time_constant_scale: float

class FrameLayout(_Enum):
    __members__: ClassVar[Dict[str, FrameLayout]]  # read-only
    hexa_plus: ClassVar[FrameLayout]
    hexa_x: ClassVar[FrameLayout]
    quad_plus: ClassVar[FrameLayout]
    quad_x: ClassVar[FrameLayout]

class Gust:
    fields: ClassVar[List[str]] = ...  # read-only
    duration_s: float
    start_s: float
    velocity_mps: _Array
    def __init__(self, *, start_s: float = ..., duration_s: float = ..., velocity_mps: _ArrayIn = ...) -> None: ...

class InputReference(_Enum):
    __members__: ClassVar[Dict[str, InputReference]]  # read-only
    steady_state: ClassVar[InputReference]
    trajectory: ClassVar[InputReference]

class IntegralActionSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    ball_radius_m: float
    enabled: bool
    gain_per_s2: float
    limit_n: float
    def __init__(self, *, enabled: bool = ..., gain_per_s2: float = ..., ball_radius_m: float = ..., limit_n: float = ...) -> None: ...
    def validate(self) -> None: ...

class IntegratorType(_Enum):
    __members__: ClassVar[Dict[str, IntegratorType]]  # read-only
    gauss_legendre4: ClassVar[IntegratorType]
    rk4: ClassVar[IntegratorType]

class LinearMpc(Controller):
    def __init__(self, vehicle: VehicleParams, settings: LinearMpcSettings = ...) -> None: ...
    @property
    def condensed_hessian(self) -> _Array: ...
    @property
    def planned_inputs(self) -> _Array: ...
    @property
    def settings(self) -> LinearMpcSettings: ...
    @property
    def state_reference(self) -> _Array: ...

class LinearMpcSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    deadline_us: Optional[float]
    dt_s: float
    horizon_steps: int
    input_reference: InputReference
    q_attitude: _Array
    q_position: _Array
    q_velocity: _Array
    qp_max_iterations: int
    qp_method: QpMethod
    qp_tolerance: float
    r_command: _Array
    r_delta_command: _Array
    tilt_model: TiltModel
    yaw_gain_per_s: float
    def __init__(self, *, horizon_steps: int = ..., dt_s: float = ..., q_position: _ArrayIn = ..., q_velocity: _ArrayIn = ..., q_attitude: _ArrayIn = ..., r_command: _ArrayIn = ..., r_delta_command: _ArrayIn = ..., yaw_gain_per_s: float = ..., input_reference: InputReference = ..., qp_max_iterations: int = ..., qp_tolerance: float = ..., qp_method: QpMethod = ..., deadline_us: Optional[float] = ..., tilt_model: TiltModel = ...) -> None: ...
    def validate(self) -> None: ...

class MotorNoiseSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    correlation_time_s: float
    thrust_std_fraction: float
    def __init__(self, *, thrust_std_fraction: float = ..., correlation_time_s: float = ...) -> None: ...

class MultirotorSim:
    def __init__(self, vehicle: VehicleParams, settings: SimSettings = ..., wind: WindSettings = ..., seed: int = ...) -> None: ...
    def advance(self, duration_s: float) -> None: ...
    def fail_rotor(self, rotor_index: int, detected: bool = ...) -> bool: ...
    def reset(self, initial: VehicleState) -> None: ...
    def set_command(self, command: AttitudeCommand) -> None: ...
    def set_external_force(self, force_n: _ArrayIn) -> None: ...
    def set_rotor_speed_command(self, rotor_speed_radps: _ArrayIn) -> None: ...
    def state_array(self) -> _Array: ...
    def step(self, n: int = ...) -> None: ...
    @property
    def hover_rotor_speeds_radps(self) -> _Array: ...
    @property
    def rotor_drag_force_n(self) -> _Array: ...
    @property
    def rotor_speeds_radps(self) -> _Array: ...
    @property
    def state(self) -> VehicleState: ...
    @property
    def step_count(self) -> int: ...
    @property
    def step_s(self) -> float: ...
    @property
    def time_s(self) -> float: ...
    @property
    def vehicle(self) -> VehicleParams: ...
    @property
    def wind_velocity_mps(self) -> _Array: ...

class NonlinearMpc(Controller):
    def __init__(self, vehicle: VehicleParams, settings: NonlinearMpcSettings = ...) -> None: ...
    def feedback(self, state: VehicleState, reference: ReferenceHorizon, external_force_n: Optional[_ArrayIn] = ..., state_age_s: float = ...) -> ControllerOutput: ...
    def prepare(self, expected_elapsed_s: Optional[float] = ...) -> bool: ...
    @property
    def last_preparation_time_us(self) -> float: ...
    @property
    def last_sqp_iterations(self) -> int: ...
    @property
    def last_step_norm(self) -> float: ...
    @property
    def planned_inputs(self) -> _Array: ...
    @property
    def planned_states(self) -> _Array: ...
    @property
    def settings(self) -> NonlinearMpcSettings: ...
    @property
    def state_reference(self) -> _Array: ...

class NonlinearMpcSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    deadline_us: Optional[float]
    dt_s: float
    horizon_steps: int
    input_reference: InputReference
    integrator: IntegratorType
    integrator_substeps: int
    q_attitude: _Array
    q_position: _Array
    q_velocity: _Array
    qp_max_iterations: int
    qp_method: QpMethod
    qp_tolerance: float
    r_command: _Array
    r_delta_command: _Array
    sqp_converge: bool
    sqp_iterations: int
    sqp_step_tolerance: float
    trust_region_angle_rad: float
    yaw_gain_per_s: float
    def __init__(self, *, horizon_steps: int = ..., dt_s: float = ..., q_position: _ArrayIn = ..., q_velocity: _ArrayIn = ..., q_attitude: _ArrayIn = ..., r_command: _ArrayIn = ..., r_delta_command: _ArrayIn = ..., yaw_gain_per_s: float = ..., input_reference: InputReference = ..., integrator: IntegratorType = ..., integrator_substeps: int = ..., sqp_iterations: int = ..., sqp_converge: bool = ..., sqp_step_tolerance: float = ..., qp_max_iterations: int = ..., qp_tolerance: float = ..., trust_region_angle_rad: float = ..., qp_method: QpMethod = ..., deadline_us: Optional[float] = ...) -> None: ...
    def validate(self) -> None: ...

class ObserverStatus(_Enum):
    __members__: ClassVar[Dict[str, ObserverStatus]]  # read-only
    covariance_repaired: ClassVar[ObserverStatus]
    initialised: ClassVar[ObserverStatus]
    ok: ClassVar[ObserverStatus]
    rejected_non_finite: ClassVar[ObserverStatus]
    rejected_out_of_order: ClassVar[ObserverStatus]
    rejected_outlier: ClassVar[ObserverStatus]
    restarted_after_gap: ClassVar[ObserverStatus]

class OdometrySettings:
    fields: ClassVar[List[str]] = ...  # read-only
    attitude_bias_rad: _Array
    attitude_noise_rad: float
    body_rate_bias_radps: _Array
    body_rate_noise_radps: float
    latency_jitter_s: float
    latency_s: float
    position_bias_m: _Array
    position_noise_m: float
    rate_hz: float
    velocity_bias_mps: _Array
    velocity_noise_mps: float
    def __init__(self, *, rate_hz: float = ..., latency_s: float = ..., latency_jitter_s: float = ..., position_noise_m: float = ..., velocity_noise_mps: float = ..., attitude_noise_rad: float = ..., body_rate_noise_radps: float = ..., position_bias_m: _ArrayIn = ..., velocity_bias_mps: _ArrayIn = ..., attitude_bias_rad: _ArrayIn = ..., body_rate_bias_radps: _ArrayIn = ...) -> None: ...
    def validate(self) -> None: ...

class PidController(Controller):
    def __init__(self, vehicle: VehicleParams, settings: PidSettings = ...) -> None: ...
    @property
    def integral(self) -> _Array: ...

class PidSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    integral_limit_mps2: _Array
    max_horizontal_speed_mps: float
    max_vertical_speed_mps: float
    position_p: _Array
    tilt_max_rad: float
    use_feedforward: bool
    velocity_d: _Array
    velocity_i: _Array
    velocity_p: _Array
    yaw_gain_per_s: float
    def __init__(self, *, position_p: _ArrayIn = ..., velocity_p: _ArrayIn = ..., velocity_i: _ArrayIn = ..., velocity_d: _ArrayIn = ..., integral_limit_mps2: _ArrayIn = ..., max_horizontal_speed_mps: float = ..., max_vertical_speed_mps: float = ..., tilt_max_rad: float = ..., yaw_gain_per_s: float = ..., use_feedforward: bool = ...) -> None: ...
    def validate(self) -> None: ...

class QpMethod(_Enum):
    __members__: ClassVar[Dict[str, QpMethod]]  # read-only
    auto: ClassVar[QpMethod]
    condensed: ClassVar[QpMethod]
    riccati: ClassVar[QpMethod]

class RealismSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    enabled: bool
    estimator_error: EstimatorErrorSettings
    motor_noise: MotorNoiseSettings
    vibration: VibrationSettings
    def __init__(self, *, enabled: bool = ..., estimator_error: EstimatorErrorSettings = ..., vibration: VibrationSettings = ..., motor_noise: MotorNoiseSettings = ...) -> None: ...
    def validate(self) -> None: ...

class ReferenceGovernorSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    enabled: bool
    infeasible_thrust_ratio: float
    max_position_error_m: float
    def __init__(self, *, enabled: bool = ..., max_position_error_m: float = ..., infeasible_thrust_ratio: float = ...) -> None: ...
    def validate(self) -> None: ...

class ReferenceHorizon:
    dt_s: float
    def __init__(self, steps: int, dt_s: float) -> None: ...
    def fill(self, point: ReferencePoint) -> None: ...
    def set_arrays(self, position_m: _ArrayIn, velocity_mps: Optional[_ArrayIn] = ..., acceleration_mps2: Optional[_ArrayIn] = ..., yaw_rad: Optional[_ArrayIn] = ..., yaw_rate_radps: Optional[_ArrayIn] = ..., t0_s: float = ...) -> None: ...
    def __getitem__(self, arg0: int) -> ReferencePoint: ...
    def __len__(self) -> int: ...
    @property
    def acceleration_mps2(self) -> _Array: ...
    @property
    def position_m(self) -> _Array: ...
    @property
    def steps(self) -> int: ...
    @property
    def velocity_mps(self) -> _Array: ...
    @property
    def yaw_rad(self) -> _Array: ...

class ReferencePoint:
    acceleration_mps2: _Array
    position_m: _Array
    time_s: float
    velocity_mps: _Array
    yaw_rad: float
    yaw_rate_radps: float
    def __init__(self, position_m: _ArrayIn = ..., velocity_mps: _ArrayIn = ..., acceleration_mps2: _ArrayIn = ..., yaw_rad: float = ..., yaw_rate_radps: float = ..., time_s: float = ...) -> None: ...

class SafetyLimits:
    fields: ClassVar[List[str]] = ...  # read-only
    max_altitude_loss_m: float
    max_position_error_m: float
    max_sink_m: float
    max_tilt_rad: float
    min_altitude_m: Optional[float]
    def __init__(self, *, max_position_error_m: float = ..., max_tilt_rad: float = ..., min_altitude_m: Optional[float] = ..., max_altitude_loss_m: float = ..., max_sink_m: float = ...) -> None: ...

class Scenario:
    control_rate_hz: float
    description: str
    duration_s: float
    external_force_n: _Array
    faults: FaultSettings
    integral_action: IntegralActionSettings
    lmpc: LinearMpcSettings
    metrics_start_s: float
    name: str
    nmpc: NonlinearMpcSettings
    observer: DisturbanceObserverSettings
    observer_enabled: bool
    pid: PidSettings
    reference_governor: ReferenceGovernorSettings
    reference_preview: bool
    safety: SafetyLimits
    seed: int
    sensor: OdometrySettings
    sim: SimSettings
    vehicle: VehicleParams
    watchdog: StaleStateWatchdogSettings
    wind: WindSettings
    def copy(self) -> Scenario: ...
    def validate(self) -> None: ...
    @property
    def base_dir(self) -> str: ...
    @property
    def model_vehicle(self) -> VehicleParams: ...
    @property
    def source(self) -> str: ...
    @property
    def trajectory(self) -> Trajectory: ...
    @property
    def yaml_text(self) -> str: ...

class SimSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    command_delay_s: float
    rate_hz: float
    realism: RealismSettings
    def __init__(self, *, rate_hz: float = ..., command_delay_s: float = ..., realism: RealismSettings = ...) -> None: ...
    def validate(self) -> None: ...
    @property
    def step_s(self) -> float: ...

class SolverInfo:
    feedback_time_us: float
    iterations: int
    kkt_residual: float
    solve_time_us: float
    def __init__(self) -> None: ...

class StaleStateWatchdogSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    timeout_s: float
    def __init__(self, *, timeout_s: float = ...) -> None: ...
    def validate(self) -> None: ...

class TiltModel(_Enum):
    __members__: ClassVar[Dict[str, TiltModel]]  # read-only
    small_angle: ClassVar[TiltModel]
    tangent: ClassVar[TiltModel]

class Trajectory:
    def sample(self, t_s: float) -> ReferencePoint: ...
    def sample_horizon(self, t0_s: float, horizon: ReferenceHorizon) -> None: ...
    @property
    def duration_s(self) -> float: ...

class TurbulenceModel(_Enum):
    __members__: ClassVar[Dict[str, TurbulenceModel]]  # read-only
    dryden: ClassVar[TurbulenceModel]
    gauss_markov: ClassVar[TurbulenceModel]

class VehicleParams:
    attitude_controller: AttitudeControllerGains
    attitude_model: AttitudeLoopModel
    body_drag_coefficient: float
    inertia_kgm2: _Array
    limits: CommandLimits
    mass_kg: float
    moment_constant_m: float
    motor_time_constant_s: float
    name: str
    rotor_drag_coefficient: float
    rotor_speed_max_radps: float
    rotor_speed_min_radps: float
    thrust_constant: float
    def __init__(self) -> None: ...
    def validate(self) -> None: ...
    @property
    def arm_length_m(self) -> float: ...
    @property
    def hover_thrust_n(self) -> float: ...
    @property
    def layout(self) -> FrameLayout: ...
    @property
    def max_rotor_thrust_n(self) -> float: ...
    @property
    def rotor_positions_m(self) -> _Array: ...

class VehicleState:
    attitude_wxyz: _Array
    body_rate_radps: _Array
    euler_rad: _Array
    position_m: _Array
    time_s: float
    velocity_mps: _Array
    @overload
    def __init__(self) -> None: ...
    @overload
    def __init__(self, position_m: _ArrayIn, velocity_mps: _ArrayIn = ..., attitude_wxyz: _ArrayIn = ..., body_rate_radps: _ArrayIn = ..., time_s: float = ...) -> None: ...
    @staticmethod
    def from_array(x: _ArrayIn, time_s: float = ...) -> VehicleState: ...
    def is_finite(self) -> bool: ...
    def to_array(self) -> _Array: ...
    @property
    def rotation_matrix(self) -> _Array: ...

class VibrationSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    attitude_filter_time_constant_s: float
    balance_grade_mps: float
    rotating_mass_kg: float
    def __init__(self, *, balance_grade_mps: float = ..., rotating_mass_kg: float = ..., attitude_filter_time_constant_s: float = ...) -> None: ...

class WindSettings:
    fields: ClassVar[List[str]] = ...  # read-only
    dryden_altitude_m: float
    dryden_w20_mps: float
    gusts: List[Gust]
    mean_mps: _Array
    turbulence_correlation_time_s: float
    turbulence_intensity_mps: float
    turbulence_model: TurbulenceModel
    def __init__(self, *, mean_mps: _ArrayIn = ..., turbulence_intensity_mps: float = ..., turbulence_correlation_time_s: float = ..., turbulence_model: TurbulenceModel = ..., dryden_w20_mps: float = ..., dryden_altitude_m: float = ..., gusts: List[Gust] = ...) -> None: ...
    def validate(self) -> None: ...

def _load_scenario_file(path: str) -> Scenario: ...
def _load_vehicle_file(path: str) -> VehicleParams: ...
def _parse_scenario_yaml(text: str, source: str, base_dir: str) -> Scenario: ...
def _parse_vehicle_yaml(text: str, source: str) -> VehicleParams: ...
def _time_update_loop(controller: Controller, state: VehicleState, reference: ReferenceHorizon, n: int) -> List[float]: ...
def _compare(scenarios: List[Scenario], controllers: List[str] = ..., seeds: int = ..., threads: int = ..., out: Optional[str] = ...) -> Tuple[Dict[str, Any], Any]: ...
def controller_names() -> List[str]: ...
def euler_from_quaternion(wxyz: _ArrayIn) -> _Array: ...
def nonlinear_mpc_settings_from(lmpc: LinearMpcSettings) -> NonlinearMpcSettings: ...
def quaternion_from_euler(roll_rad: float, pitch_rad: float, yaw_rad: float) -> _Array: ...
def _run(scenario: Scenario, controller: object, guarded: bool = ..., out: Optional[str] = ...) -> Tuple[Dict[str, Any], Any]: ...
