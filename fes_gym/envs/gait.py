"""Environments of the hybrid FES + motor gait plant: ``fes_gym/Gait-v0`` (seed 000 ch. 7).

The single env is the batch of one: :class:`GaitCore` holds ``N`` plants as columns and computes
the step, reward, termination, observation and info once, for :class:`GaitEnv` (``N = 1``) and the
native :class:`GaitVectorEnv` alike. Physics in :mod:`fes_gym.plants.gait`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from gymnasium import spaces

from ..errors import ConfigError
from ..plants.gait import N_GROUPS, PHYSICS, GaitPlantBatch, GaitSubjectPlant, initial_fatigue
from ..plants.gait_actuators import GaitDevice
from ..plants.gait_subject import GROUPS, step_angle
from ..plants.kernel_cache import HoldsKernels
from ..plants.planar import MujocoTree, TreeRenderer
from ..subjects import Subject
from ..tasks.gait import GaitTask, make_gait_task
from ..validation import check_bool, check_choice, check_number
from ._checks import check_env_kwargs, check_interval, check_timing_and_reward, resolve_subject
from .actuators import Actuator, EnvDescription
from .base import PlantEnv, PlantVectorEnv, check_action_array
from .gait_kernels import INFO_WIDTH, SIGNAL_ROWS, TERMINATION_CODES, gait_env_kernels, info_views

DEFAULT_SUBJECT = "kirsch2016/gait"
ACTUATIONS = ("hybrid", "fes", "motor")
JOINT_NAMES = ("hip", "knee", "ankle")
REWARD_TERMS = ("tracking", "stimulation", "motor_power", "walker", "fatigue", "terminal")
DEFAULT_REWARD_WEIGHTS = {"tracking": 1.0, "stimulation": 0.01, "motor_power": 0.001, "walker": 0.01,
                          "fatigue": 0.1, "terminal": 10.0}
MEASURED = ("q1", "phi_h", "phi_k", "phi_a", "q1_dot", "phi_h_dot", "phi_k_dot", "phi_a_dot", "step_phase",
            "heel_z", "toe_z")
FULL_EXTRA = tuple(f"fatigue_{g}" for g in GROUPS) + tuple(f"fatigue_stance_{g}" for g in GROUPS)
CLUTCH_ACTION = "knee_clutch"
"""The clutch's action channel (``knee_clutch=True``): physical value ``> 0.5`` (normalized ``> 0``) locks."""
CLUTCH_OBS = "knee_clutch_locked"
OBS_BOUND = 50.0  # observation box; angular rates beyond it terminate
# Anatomical ranges (rad) an orthosis keeps its joints in (info "joint_limit_steps" counts the steps
# ending outside; the passive walls, not a stop, hold the joints): hip -35..100 deg, knee -10..140
# deg, ankle -50..35 deg (assumed: beyond the ranges of Winter's gait data, inside the joints' own).
DEFAULT_JOINT_LIMITS = ((-0.6, 1.75), (-0.17, 2.45), (-0.87, 0.6))


@dataclass
class GaitConfig:
    """Validated env settings."""

    subject: Any = DEFAULT_SUBJECT
    task: Any = "gait_step"
    duration: float | None = None
    dt: float = 0.01
    substeps: int = 10
    observe: str = "measured"
    reward_weights: Mapping[str, float] = field(default_factory=dict)
    disturbance: Callable[[float], float] | None = None  # external swing-hip moment t -> N m
    fatigue: bool = True
    initial_fatigue: float = 1.0
    initial_angle_noise: float = 0.0
    actuation: str = "hybrid"
    K_m: float = 6.0
    i_max: float = 9.0
    walker_max: float = 200.0
    motor_efficiency: float = 0.8
    stimulation_frequency: float = 24.0
    pulse_width: float = 150.0
    safe_stance_angle: tuple[float, float] = (-1.2, 1.2)
    joint_limits: tuple[tuple[float, float], ...] = DEFAULT_JOINT_LIMITS
    max_penetration: float = 0.05
    physics: str = "compiled"
    knee_clutch: bool = False
    clutch_stiffness: float = 1.0e4
    clutch_damping: float = 30.0
    clutch_max_torque: float = 500.0
    knee_extension_stop_rad: float | None = 0.0

    task_obj: GaitTask = field(init=False)
    weights: dict = field(init=False)
    device: GaitDevice = field(init=False)
    sampler: Any = field(init=False, default=None)
    fixed_subject: Subject | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        self.sampler, self.fixed_subject = resolve_subject(self.subject, "gait", DEFAULT_SUBJECT)
        self.duration, self.dt, self.substeps, self.weights = check_timing_and_reward(
            self.duration, self.dt, 0.05, self.substeps, self.observe, self.reward_weights, REWARD_TERMS,
            DEFAULT_REWARD_WEIGHTS)
        self.task_obj = make_gait_task(self.task, self.duration)
        if self.disturbance is not None and not callable(self.disturbance):
            raise ConfigError(f"disturbance must be None or a function t -> hip moment (N m), got {self.disturbance!r}")
        self.fatigue = check_bool(self.fatigue, "fatigue")
        self.initial_fatigue = check_number(self.initial_fatigue, "initial_fatigue", 0.0, 1.0, low_open=True)
        self.initial_angle_noise = check_number(self.initial_angle_noise, "initial_angle_noise", 0.0, 0.5, unit="rad")
        self.actuation = check_choice(self.actuation, "actuation", ACTUATIONS)
        self.device = GaitDevice(
            K_m=check_number(self.K_m, "K_m", 0.0, low_open=True, unit="N m/A"),
            i_max=check_number(self.i_max, "i_max", 0.0, low_open=True, unit="A"),
            efficiency=check_number(self.motor_efficiency, "motor_efficiency", 0.0, 1.0, low_open=True),
            walker_max=check_number(self.walker_max, "walker_max", 0.0, unit="N m"),
            f_s=check_number(self.stimulation_frequency, "stimulation_frequency", 0.0, 200.0, low_open=True, unit="Hz"),
            w_p=check_number(self.pulse_width, "pulse_width", 0.0, 1000.0, low_open=True, unit="us"),
            clutch_stiffness=check_number(self.clutch_stiffness, "clutch_stiffness", 0.0, 1.0e6, low_open=True,
                                          unit="N m/rad"),
            clutch_damping=check_number(self.clutch_damping, "clutch_damping", 0.0, 500.0, unit="N m s/rad"),
            clutch_max_torque=check_number(self.clutch_max_torque, "clutch_max_torque", 0.0, low_open=True,
                                           unit="N m"),
            knee_extension_stop_rad=self._extension_stop())
        self.knee_clutch = check_bool(self.knee_clutch, "knee_clutch")
        self.safe_stance_angle = check_interval(self.safe_stance_angle, "safe_stance_angle", "rad")
        if not isinstance(self.joint_limits, (tuple, list)) or len(self.joint_limits) != 3:
            raise ConfigError(f"joint_limits must be three (low, high) pairs (rad) for {list(JOINT_NAMES)}, "
                              f"got {self.joint_limits!r}")
        self.joint_limits = tuple(check_interval(lim, f"joint_limits[{name!r}]", "rad")
                                  for name, lim in zip(JOINT_NAMES, self.joint_limits))
        self.max_penetration = check_number(self.max_penetration, "max_penetration", 0.0, low_open=True, unit="m")
        self.physics = check_choice(self.physics, "physics", PHYSICS)

    def _extension_stop(self) -> float:
        """The orthosis' knee extension stop (rad): ``-inf`` (none) without the knee clutch or for ``None``."""
        if not check_bool(self.knee_clutch, "knee_clutch") or self.knee_extension_stop_rad is None:
            return -math.inf
        return check_number(self.knee_extension_stop_rad, "knee_extension_stop_rad", -0.5, 0.5, unit="rad")

    @classmethod
    def from_kwargs(cls, kwargs: Mapping[str, Any]) -> GaitConfig:
        check_env_kwargs(kwargs, [f.name for f in fields(cls) if f.init], "gait")
        return cls(**kwargs)

    @property
    def n_steps(self) -> int:
        """Control steps of the episode."""
        return int(round(self.task_obj.duration / self.dt))

    @property
    def steps_per_gait_step(self) -> int:
        return max(1, int(round(self.task_obj.step_time_s / self.dt)))

    def actuators(self) -> tuple[Actuator, ...]:
        dev = self.device
        out = [Actuator("walker", "walker", "N m", -dev.walker_max, dev.walker_max)]
        if self.actuation != "fes":
            out += [Actuator(f"motor_{j}", "motor", "A", -dev.i_max, dev.i_max) for j in JOINT_NAMES]
        if self.actuation != "motor":
            out += [Actuator(f"stimulation_{g}", "stimulation", "1", 0.0, 1.0) for g in GROUPS]
        if self.knee_clutch:
            out.append(Actuator(CLUTCH_ACTION, "clutch", "1", 0.0, 1.0))
        return tuple(out)

    def disturbance_grid(self) -> np.ndarray:
        times = np.arange(self.n_steps + 1) * self.dt
        if self.disturbance is None:
            return np.zeros(len(times))
        tau = np.array([float(self.disturbance(t)) for t in times])
        if not np.all(np.isfinite(tau)):
            raise ConfigError("disturbance: the function must return a finite hip moment (N m)")
        return tau


class GaitCore(HoldsKernels):
    """``N`` gait episodes as columns: the plant batch plus time, step count, inputs and signals;
    reward, termination, observation and info come from the compiled kernels of
    :mod:`.gait_kernels` (plain Python on the ``numpy`` backend)."""

    def __init__(self, cfg: GaitConfig, n: int, backend: str) -> None:
        self.cfg, self.n = cfg, n
        self.plant = GaitPlantBatch(n, cfg.device, cfg.dt, cfg.substeps, cfg.fatigue, backend, cfg.physics)
        self.before_step, self.after_step, self.terminate, self.observe, self.write_info = gait_env_kernels(backend)
        acts = cfg.actuators()
        self.low = np.array([a.low for a in acts])
        self.span = np.array([a.high - a.low for a in acts])
        self.motor_rows = np.array([i for i, a in enumerate(acts) if a.kind == "motor"], dtype=np.int64)
        self.stim_rows = np.array([i for i, a in enumerate(acts) if a.kind == "stimulation"], dtype=np.int64)
        self.clutch_row = len(acts) - 1 if cfg.knee_clutch else None
        self.locked = np.zeros(n, dtype=bool)  # the held clutch command
        self.clutch_torque, self.stop_torque = np.zeros(n), np.zeros(n)
        self.tau_d = cfg.disturbance_grid()
        task = cfg.task_obj
        self.weights = np.array([cfg.weights[key] for key in REWARD_TERMS])
        self.limits = np.array(cfg.joint_limits, dtype=float)
        self.task_args = (cfg.dt, task.step_time_s, task.knee_flexion_peak_rad)
        self.n_steps, self.steps_per_gait_step = cfg.n_steps, cfg.steps_per_gait_step
        self.k = np.zeros(n, dtype=np.int64)       # control steps since reset
        self.k_step = np.zeros(n, dtype=np.int64)  # control steps since the current gait step began
        self.steps_done = np.zeros(n, dtype=np.int64)
        self.limit_hits = np.zeros(n, dtype=np.int64)  # control steps ending outside joint_limits
        self.alpha = np.zeros(n)
        self.theta0, self.thetaf = np.zeros((4, n)), np.zeros((4, n))
        self.tau_w, self.current, self.u = np.zeros(n), np.zeros((3, n)), np.zeros((N_GROUPS, n))
        self.signals = np.zeros((sum(rows for _, rows in SIGNAL_ROWS), n))
        self.ids = np.full(n, "", dtype=object)
        self.reasons = np.array([""] + [self._reason_text(c) for c in TERMINATION_CODES[1:]], dtype=object)
        n_obs = len(MEASURED) + (len(FULL_EXTRA) if cfg.observe == "full" else 0)
        self._obs = np.zeros((n, n_obs + (1 if cfg.knee_clutch else 0)), dtype=np.float32)

    def _reason_text(self, code: str) -> str:
        cfg = self.cfg
        lo, hi = cfg.safe_stance_angle
        return {"not finite": "state not finite (the simulation turned unstable)",
                "sunk": f"foot more than {cfg.max_penetration:g} m into the ground",
                "fell": f"fall: the stance leg left safe_stance_angle ({lo:g}, {hi:g}) rad",
                "missed": f"step not completed: an angle ended more than "
                          f"{cfg.task_obj.terminal_tolerance_rad:g} rad from qf"}[code]

    def load(self, j: int, plant: GaitSubjectPlant, x0: np.ndarray, mu: np.ndarray, mu_stance: np.ndarray) -> None:
        theta0, thetaf = plant.poses  # type: ignore[attr-defined]
        self.plant.load(j, plant, x0[:4], x0[4:], mu, mu_stance)
        self.theta0[:, j], self.thetaf[:, j] = theta0, thetaf
        self.alpha[j] = step_angle(plant.subject.values)
        self.k[j] = self.k_step[j] = self.steps_done[j] = self.limit_hits[j] = 0
        self.tau_w[j], self.current[:, j], self.u[:, j] = 0.0, 0.0, 0.0
        self.locked[j], self.clutch_torque[j], self.stop_torque[j] = False, 0.0, 0.0
        self.ids[j] = plant.subject.id
        self.signals[:, j] = 0.0

    def step(self, A: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        cfg, n = self.cfg, self.n
        tau_w, current, u = np.empty(n), np.empty((3, n)), np.empty((N_GROUPS, n))
        self.before_step(np.ascontiguousarray(A, dtype=float), active, self.low, self.span, self.motor_rows,
                         self.stim_rows, tau_w, current, u, self.tau_w, self.current, self.u)
        locked = None
        if self.clutch_row is not None:
            locked = np.asarray(A, dtype=float)[:, self.clutch_row] > 0.0
            np.copyto(self.locked, locked, where=active)
        s = self.plant.step(active, tau_w, current, u, self.tau_d[self.k], locked)
        if locked is not None:
            np.copyto(self.clutch_torque, s.clutch_torque, where=active)
            np.copyto(self.stop_torque, s.stop_torque, where=active)
        reward, truncated = np.empty(n), np.empty(n, dtype=bool)
        missed, swap = np.empty(n, dtype=bool), np.empty(n, dtype=bool)
        dt, step_time, peak = self.task_args
        self.after_step(self.plant.theta, self.thetaf, self.alpha, self.k, self.k_step, self.steps_done, active, u,
                        tau_w, s.fes_torque, s.motor_torque, s.passive_torque, s.ground_force, s.fes_energy_J,
                        s.motor_energy_J, self.signals, self.plant.mu, dt, step_time, peak,
                        cfg.task_obj.terminal_tolerance_rad, self.steps_per_gait_step, self.n_steps, self.weights,
                        cfg.device.walker_max, reward, truncated, missed, swap)
        if swap.any():
            for j in np.flatnonzero(swap).tolist():  # the next step, legs swapped
                self.plant.swap_legs(j)
                self.plant.set_state(j, self.theta0[:, j], np.zeros(4))
                self.k_step[j] = 0
        code = np.empty(n, dtype=np.int64)
        lo, hi = cfg.safe_stance_angle
        self.terminate(self.plant.theta, self.plant.theta_dot, s.max_penetration_m, s.unstable, missed, active, lo, hi,
                       cfg.max_penetration, self.limits, self.limit_hits, code)
        return reward, code > 0, truncated, self.reasons[code]

    def observation(self) -> np.ndarray:
        dt, step_time, _ = self.task_args
        p = self.plant
        self.observe(p.theta, p.theta_dot, self.k_step, dt, step_time, p._geometry, p.mu, p.mu_stance,
                     self.cfg.observe == "full", self.clutch_row is not None, self.locked, OBS_BOUND, self._obs)
        return self._obs.copy()

    def info(self, row: int | None = None) -> dict[str, Any]:
        """Every column's info entries (arrays with a leading column axis), or column ``row``'s."""
        p, dev = self.plant, self.cfg.device
        dt, step_time, peak = self.task_args
        buffer = np.empty((self.n, INFO_WIDTH))
        self.write_info(p.theta, p.theta_dot, self.thetaf, self.alpha, self.k, self.k_step, self.u, p.mu,
                        p.mu_stance, self.signals, self.current, self.tau_w, p.stimulation_calibration, p._geometry,
                        dt, step_time, peak, dev.efficiency, dev.f_s, dev.w_p, buffer)
        floats = info_views(buffer, row)
        counts: dict[str, Any]
        if row is None:
            counts = {"steps_completed": self.steps_done.copy(), "swing_leg": (self.steps_done % 2).astype(np.int64),
                      "joint_limit_steps": self.limit_hits.copy()}
            subject = self.ids.copy()
        else:
            done = int(self.steps_done[row])
            counts = {"steps_completed": done, "swing_leg": done % 2, "joint_limit_steps": int(self.limit_hits[row])}
            subject = self.ids[row]
        if self.clutch_row is not None and row is None:
            counts.update(knee_clutch_locked=self.locked.astype(np.int64), clutch_torque=self.clutch_torque.copy(),
                          clutch_angle=p.lock_angle.copy(), extension_stop_torque=self.stop_torque.copy())
        elif self.clutch_row is not None:
            counts.update(knee_clutch_locked=int(self.locked[row]), clutch_torque=float(self.clutch_torque[row]),
                          clutch_angle=float(p.lock_angle[row]), extension_stop_torque=float(self.stop_torque[row]))
        return {"time": floats.pop("time"), **counts, **floats, "subject": subject}


class GaitEnv(PlantEnv):
    """Hybrid FES + motor gait: one step of a four-link swing leg with a walker (seed 000 ch. 7).

    The stance ankle is pinned and the stance knee locked; the HAT is a point mass at the hip; the
    swing thigh, shank and foot move under the walker moment, hip/knee/ankle motors
    (``K_m = 6`` N m/A, ``|i| <= 9`` A) and six stimulated muscle groups with their own fatigue,
    passive joint moments and a spring-damper-friction ground at the heel and toe
    (``shared/spec/gait.md``). ``actuation``: ``"hybrid"`` (all), ``"fes"`` (walker + FES) or
    ``"motor"`` (walker + motors).

    ``knee_clutch=True`` (``fes_gym/GaitSEAHO-v0``, which also raises ``walker_max`` to 400 N m:
    ch. 8 gives no bound, and 200 N m cannot start a step from rest, GAIT.md) adds SEAHO's wrap
    spring clutch at the swing knee (seed 000 ch. 8 sec. 8.1): locked, it stops knee flexion and
    lets the knee extend (a stiff one-way ratchet, ``clutch_stiffness`` N m/rad and
    ``clutch_damping`` N m s/rad, slipping at ``clutch_max_torque`` N m,
    :mod:`fes_gym.plants.gait_actuators`); unlocked, the knee is free with its passive moments.
    Each step starts with the ratchet at the knee's angle. The orthosis' knee also stops
    hyperextension at ``knee_extension_stop_rad`` (default 0, full extension; ``None``: no stop)
    with the clutch's stiffness, damping and slip.

    ``physics``: ``"compiled"`` (default: fast) runs each control step (forces, ``substeps``
    semi-implicit Euler steps, fatigue) in one numba kernel on the planar core's compiled rigid-body
    dynamics; ``"mujoco"`` steps MuJoCo (the tested reference: both agree to rounding). On the
    ``numpy`` backend (numba missing) MuJoCo steps the plant whatever ``physics`` says. Frames are
    MuJoCo's either way.

    ## Action Space
    ``Box(-1, 1, (n,))``: the walker moment (``a walker_max`` N m), then with motors the hip, knee
    and ankle currents (``a i_max`` A), then with FES the stimulation of hf, he, kf, ke, af, ae
    (``(a + 1) / 2``): ``n`` = 10 (hybrid), 7 (fes), 4 (motor); with ``knee_clutch`` one more, last:
    the clutch command, locked for ``a > 0`` (the neutral action 0 leaves the knee free, as in
    ``Gait-v0``).

    ## Observation Space
    ``[q1, phi_h, phi_k, phi_a]`` (stance angle and anatomical swing-leg angles, rad), their rates,
    the phase of the step (0-1), heel and toe heights (m), with ``knee_clutch`` the clutch's held
    command (``knee_clutch_locked``, 1 locked, 0 free); ``observe="full"`` adds the twelve fatigue
    states (swing leg, then stance leg). float32, clipped to +-50.

    ## Rewards
    ``-(w_tracking |ref - angles|^2 + w_stimulation mean(u^2) + w_motor_power P_motor
    + w_walker (tau_w / walker_max)^2 + w_fatigue mean(1 - mu))``, and at the end of each step
    ``-w_terminal |q - qf|^2`` (the task's reference and ``qf``: :mod:`fes_gym.tasks.gait`).

    ## Info
    Physical signals per step: ``q``/``q_dot`` (K16's absolute angles), ``joint_angle``/
    ``joint_velocity`` (``[phi_h, phi_k, phi_a]``), ``reference``, ``error``, ``terminal_residual``
    (``q - qf``), ``stimulation`` and ``fatigue`` (six groups; ``fatigue_stance`` the other leg's),
    ``fes_torque``, ``motor_current``, ``motor_torque``, ``passive_torque`` (N m per joint),
    ``walker_moment``, ``motor_power_W``, ``fes_power_W`` / ``fes_power_floor_W`` (per channel, idle
    channels free / at the threshold current), ``fes_energy_J`` (both conventions) and
    ``motor_energy_J`` over the step, ``ground_force`` (heel ``F_x, F_z``, toe ``F_x, F_z``, N),
    ``heel_xz``/``toe_xz``, ``steps_completed``, ``swing_leg``, ``joint_limit_steps``; with
    ``knee_clutch`` also ``knee_clutch_locked`` (0/1), ``clutch_torque`` (its knee moment over the
    last MuJoCo step, N m, ``<= 0``: against flexion), ``clutch_angle`` (the ratchet's knee
    flexion, rad) and ``extension_stop_torque`` (the extension stop's knee moment, N m, ``>= 0``).

    ## Episode End
    Terminated when the state is not finite (or its accelerations are, or exceed 1e10: MuJoCo's
    instability test, in both physics), a foot sinks more than ``max_penetration`` into the ground, the stance leg leaves ``safe_stance_angle``, or (walking) a
    step ends farther than the task's tolerance from ``qf``; truncated when the task's duration
    elapses. Leaving ``joint_limits`` ends nothing: ``info["joint_limit_steps"]`` counts it.

    ## Version History
    * v0: initial release.
    * v0, ``physics`` option: the compiled control step (default) beside MuJoCo; both now evaluate
      the ground law's implicit damping with ``M`` and ``C qd + G`` at each MuJoCo step's start
      (trajectories differ from the first release's after the first contact step).
    * v0, ``knee_clutch`` option, ``fes_gym/GaitSEAHO-v0`` and the ``seaho_walk`` task: the knee
      clutch of seed 000 ch. 8 (Gait-v0 without it unchanged, bit for bit).
    """

    plant_name = "gait"

    def __init__(self, render_mode: str | None = None, backend: str | None = None, **kwargs: Any) -> None:
        self.config = GaitConfig.from_kwargs(kwargs)
        self.knee_clutch = self.config.knee_clutch  # the variant flags (GaitSEAHO-v0)
        self.walker_max = self.config.device.walker_max
        self._init_template(render_mode, backend, {"knee_clutch": True} if self.knee_clutch else {})
        self._set_render_fps(self.config.dt)
        cfg = self.config
        self.actuators = cfg.actuators()
        self.n_act = len(self.actuators)
        self.observation_names = (MEASURED + ((CLUTCH_OBS,) if cfg.knee_clutch else ())
                                  + (FULL_EXTRA if cfg.observe == "full" else ()))
        self.action_space = spaces.Box(-1.0, 1.0, (self.n_act,), dtype=np.float32)
        high = np.full(len(self.observation_names), OBS_BOUND, dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self._core = GaitCore(cfg, 1, self.backend)
        self._active = np.ones(1, dtype=bool)
        self._renderer: TreeRenderer | None = None
        self._render_sim: MujocoTree | None = None
        self._render_plant: GaitSubjectPlant | None = None

    @property
    def description(self) -> EnvDescription:
        cfg = self.config
        return EnvDescription(env_id=self.env_id, dt=cfg.dt, actuators=self.actuators,
                              observation_names=self.observation_names, observe=cfg.observe,
                              subject=self.subject, task=cfg.task_obj,
                              K_m=None if cfg.actuation == "fes" else cfg.device.K_m)

    def _use_subject(self, subject: Subject) -> None:
        self._plant = GaitSubjectPlant(subject, self.config.dt / self.config.substeps)

    def _initial_state(self, options: dict) -> np.ndarray:
        cfg = self.config
        try:
            mu, mu_stance = initial_fatigue(options.get("fatigue", cfg.initial_fatigue))
        except ValueError as exc:
            raise ConfigError(f"reset option 'fatigue': {exc}") from None
        theta0, _ = self._plant.poses
        theta = theta0.copy()
        if cfg.initial_angle_noise > 0:
            theta += self.np_random.uniform(-cfg.initial_angle_noise, cfg.initial_angle_noise, 4)
        x = np.concatenate([theta, np.zeros(4)])
        if "state" in options:
            x = np.asarray(options["state"], dtype=float)
            if x.shape != (8,):
                raise ConfigError("reset option 'state' must be 8 finite numbers: the hinge angles "
                                  f"[th1, hip, knee, ankle] (rad) and their rates (rad/s), got {options['state']!r}")
        return np.concatenate([x, mu, mu_stance])

    def _start(self, x0: np.ndarray) -> None:
        self._core.load(0, self._plant, x0[:8], x0[8:8 + N_GROUPS], x0[8 + N_GROUPS:])

    def _check_action(self, action: Any) -> np.ndarray:
        return check_action_array(action, self.n_act)

    def _step(self, action: np.ndarray) -> tuple:
        reward, terminated, truncated, reason = self._core.step(action[None, :], self._active)
        return self._transition(reward[0], terminated[0], truncated[0], reason[0])

    def _observation(self) -> np.ndarray:
        return self._core.observation()[0]

    def _info(self) -> dict[str, Any]:
        return self._core.info(0)

    def render(self) -> np.ndarray | None:
        if not self._check_render():
            return None
        plant = self._core.plant.plants[0]
        assert plant is not None
        if self._render_plant is not plant:  # a copy of the model to draw: drawing leaves the plant alone
            self.close()
            self._render_sim, self._render_plant = plant.simulator(), plant
            self._renderer = TreeRenderer(self._render_sim.model, 480, 480)
        assert self._render_sim is not None and self._renderer is not None
        self._render_sim.set_state(self._core.plant.theta[:, 0], self._core.plant.theta_dot[:, 0])
        return self._renderer.render(self._render_sim.data)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
        self._renderer, self._render_sim, self._render_plant = None, None, None
        super().close()


class GaitVectorEnv(PlantVectorEnv):
    """Batched :class:`GaitEnv` (the same :class:`GaitCore`, ``N`` columns)."""

    env_class = GaitEnv

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(num_envs, backend, **kwargs)
        self._core = GaitCore(self.config, self.num_envs, self.backend)

    def _load(self, j: int, x0: np.ndarray) -> None:
        self._core.load(j, self.template.plant, x0[:8], x0[8:8 + N_GROUPS], x0[8 + N_GROUPS:])

    @property
    def knee_clutch(self) -> bool:
        return bool(self.config.knee_clutch)

    @property
    def walker_max(self) -> float:
        return float(self.config.device.walker_max)

    def _step_batch(self, actions: np.ndarray, pending: np.ndarray) -> tuple:
        return self._core.step(actions, ~pending)

    def _observation(self) -> np.ndarray:
        return self._core.observation()

    def _info(self) -> dict[str, Any]:
        return self._core.info()
