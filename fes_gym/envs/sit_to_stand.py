"""Environments of the sit-to-stand plant: ``fes_gym/SitToStand-v0`` and its actuation variants.

The single env is the batch of one: :class:`SitToStandBatch` holds ``N`` plants as columns
(:class:`~fes_gym.plants.sit_to_stand.SitToStandSim`) and computes the step, the iteration
protocol of the task (:mod:`fes_gym.tasks.sit_to_stand`), reward, termination, observation and
info once, for the single env (``N = 1``) and the native vector env alike.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from gymnasium import spaces

from ..errors import ConfigError
from ..physiology import fatigue_after
from ..plants.kernel_cache import HoldsKernels
from ..plants.sit_to_stand import (
    ANATOMICAL_RANGE_RAD,
    GRAVITY_MPS2,
    JOINTS,
    PHYSICS,
    ROW,
    SitToStandPlant,
    SitToStandSim,
    body_weight_N,
    hinge_from_anatomical,
)
from ..plants.sit_to_stand_forces import I
from ..subjects import Subject
from ..tasks.sit_to_stand import DEFAULT_TASK, SitToStandTask, make_task
from ..validation import check_bool, check_choice, check_number
from ._checks import check_env_kwargs, check_interval, check_timing_and_reward, resolve_subject, subjects_to_check
from .actuators import Actuator, EnvDescription
from .base import PlantEnv, PlantVectorEnv
from .sit_to_stand_report import (
    BOOL_INFO,
    INFO_ROWS,
    MAX_SPEED,
    N_INFO,
    N_OBS,
    REASONS,
    clock_kernel,
    constants,
    report_kernel,
)

DEFAULT_SUBJECT = "molazadeh2020/S1"
ACTUATIONS = ("hybrid", "fes_knee", "motor")
"""Actuation cases (spec sec. 9, STS-C): quadriceps FES and knee and hip motors; FES-only knee with
the hip motors; motors only. Each leg has its own channels."""
CHANNELS = {"hybrid": (0, 1, 2, 3, 4, 5), "fes_knee": (0, 1, 4, 5), "motor": (2, 3, 4, 5)}
"""Rows of the command vector ``(u_L, u_R, tau_knee_L, tau_knee_R, i_hip_L, i_hip_R)`` each case drives."""
REWARD_TERMS = ("tracking", "stimulation", "motor_power", "fatigue", "handle")
DEFAULT_REWARD_WEIGHTS = {"tracking": 1.0, "stimulation": 0.01, "motor_power": 0.01, "fatigue": 0.1, "handle": 0.1}
OBSERVATIONS = ("knee_angle", "hip_angle", "ankle_angle", "knee_velocity", "hip_velocity", "ankle_velocity",
                "knee_reference", "hip_reference", "seat_force_bw", "handle_force_bw", "trial_phase")
FULL_OBSERVATIONS = ("activation_L", "activation_R", "fatigue_L", "fatigue_R")
OBS_BOUND = 50.0  # observation bound; velocities beyond MAX_SPEED end the episode first
MOTOR_POWER_SCALE_W = 100.0
_INFO_ENTRIES = tuple((name, rows, name in BOOL_INFO) for name, rows in INFO_ROWS.items())
_REST_POSES: dict[tuple[float, ...], np.ndarray] = {}
"""Seated equilibrium (hinge angles) per subject parameter set, solved on first use."""


@dataclass
class SitToStandConfig:
    """Validated env settings (see :class:`SitToStandEnv` for each kwarg)."""

    subject: Any = DEFAULT_SUBJECT
    task: Any = DEFAULT_TASK
    duration: float | None = None
    dt: float = 0.01
    substeps: int = 3
    observe: str = "measured"
    reward_weights: Mapping[str, float] = field(default_factory=dict)
    disturbance: Callable[[float], Any] | None = None  # t -> joint moments (N m): one for all or (ankle, knee, hip)
    fatigue: bool = True
    initial_fatigue: float = 1.0
    initial_angle_noise: float = 0.0
    actuation: str = "hybrid"
    physics: str | None = None  # None: "compiled" on the numba backend, else "mujoco"
    handle_force_max_N: float | None = None
    safe_ankle_angle: tuple[float, float] = ANATOMICAL_RANGE_RAD["ankle"]
    safe_knee_angle: tuple[float, float] = ANATOMICAL_RANGE_RAD["knee"]
    safe_hip_angle: tuple[float, float] = ANATOMICAL_RANGE_RAD["hip"]

    task_obj: SitToStandTask = field(init=False)
    weights: dict = field(init=False)
    sampler: Any = field(init=False, default=None)
    fixed_subject: Subject | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        self.sampler, self.fixed_subject = resolve_subject(self.subject, "sit_to_stand", "'molazadeh2020/S1'")
        self.duration, self.dt, self.substeps, self.weights = check_timing_and_reward(
            self.duration, self.dt, 0.05, self.substeps, self.observe, self.reward_weights, REWARD_TERMS,
            DEFAULT_REWARD_WEIGHTS)
        try:
            self.task_obj = make_task(self.task, self.duration)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc
        if self.disturbance is not None and not callable(self.disturbance):
            raise ConfigError(f"disturbance must be None or a function t -> joint moments (N m), got {self.disturbance!r}")
        self.fatigue = check_bool(self.fatigue, "fatigue")
        self.initial_fatigue = check_number(self.initial_fatigue, "initial_fatigue", 0.0, 1.0, low_open=True)
        self.initial_angle_noise = check_number(self.initial_angle_noise, "initial_angle_noise", 0.0, 0.3, unit="rad")
        self.actuation = check_choice(self.actuation, "actuation", ACTUATIONS)
        if self.physics is not None:
            self.physics = check_choice(self.physics, "physics", PHYSICS)
        if self.handle_force_max_N is not None:
            self.handle_force_max_N = check_number(self.handle_force_max_N, "handle_force_max_N", 0.0, 5000.0,
                                                   unit="N")
        for joint in JOINTS:
            name = f"safe_{joint}_angle"
            setattr(self, name, check_interval(getattr(self, name), name, "rad"))
        for subject in subjects_to_check(self.fixed_subject, self.sampler, "sit_to_stand"):
            self.check_seat_step(subject)

    def check_seat_step(self, subject: Subject) -> None:
        """Refuse a substep ``h = dt / substeps`` beyond the explicit limit of the seat's damping.

        The seat forces are held over each substep, so their damping acts as an explicit (Euler)
        term on the seated body, stable for ``c h / m < 2``. At the static depth ``m g / k`` the
        normal damping ``c = k depth / v_seat`` gives ``h < 2 v_seat / g``, and the regularized
        friction ``c = mu F_n / v_slip`` gives ``h < 2 v_slip / (mu g)``; the hip's horizontal
        effective mass is below the seated mass, so the friction bound is taken at half (the
        shipped subjects: 6.1 ms both; ``v_slip`` = 0.01 m/s would need 2 ms).
        """
        h_max = min(2.0 * subject["v_seat"] / GRAVITY_MPS2,
                    subject["v_slip"] / (max(subject["mu_seat"], 1e-9) * GRAVITY_MPS2))
        h = self.dt / self.substeps
        if h > h_max:
            raise ConfigError(
                f"dt = {self.dt:g} s with substeps = {self.substeps} gives a substep of {h:.3g} s, beyond the seat's "
                f"explicit damping limit {h_max:.3g} s (min(2 v_seat / g, v_slip / (mu_seat g))) of subject "
                f"{subject.id!r}: use substeps >= {math.ceil(self.dt / h_max)} or dt <= {h_max * self.substeps:.3g} s")

    @classmethod
    def from_kwargs(cls, kwargs: Mapping[str, Any]) -> SitToStandConfig:
        check_env_kwargs(kwargs, [f.name for f in fields(cls) if f.init], "sit-to-stand")
        return cls(**kwargs)

    @property
    def steps(self) -> int:
        return int(round(self.task_obj.duration / self.dt))

    def time_grid(self) -> np.ndarray:
        return np.arange(self.steps + 1) * self.dt

    def disturbance_grid(self, times: np.ndarray) -> np.ndarray:
        """Disturbance moments ``(3, steps + 1)`` (ankle, knee, hip; N m in the anatomical
        flexion directions), held over the step that starts at each time."""
        if self.disturbance is None:
            return np.zeros((3, len(times)))
        rows = []
        for t in times:
            d = np.asarray(self.disturbance(float(t)), dtype=float)
            if d.shape not in ((), (3,)) or not np.all(np.isfinite(d)):
                raise ConfigError("disturbance: the function must return one finite moment or three "
                                  f"(ankle, knee, hip) in N m, got {d!r} at t = {t:g} s")
            rows.append(np.broadcast_to(d, (3,)))
        return np.array(rows).T

    def handle_cap_N(self, values: Mapping[str, float]) -> float:
        """The handle-force bound: the env's ``handle_force_max_N``, else the subject's cap."""
        if self.handle_force_max_N is not None:
            return self.handle_force_max_N
        return values["handle_cap_bw"] * body_weight_N(values)

    def actuators(self, values: Mapping[str, float]) -> tuple[Actuator, ...]:
        all_six = (Actuator("stimulation_L", "stimulation", "1", 0.0, 1.0),
                   Actuator("stimulation_R", "stimulation", "1", 0.0, 1.0),
                   Actuator("knee_motor_L", "motor", "N m", -values["knee_tau_max"], values["knee_tau_max"]),
                   Actuator("knee_motor_R", "motor", "N m", -values["knee_tau_max"], values["knee_tau_max"]),
                   Actuator("hip_motor_L", "motor", "A", -values["hip_i_max"], values["hip_i_max"]),
                   Actuator("hip_motor_R", "motor", "A", -values["hip_i_max"], values["hip_i_max"]))
        return tuple(all_six[i] for i in CHANNELS[self.actuation])


class SitToStandBatch(HoldsKernels):
    """``N`` sit-to-stand envs as columns over one :class:`SitToStandSim`, with the task's time
    grid, references, disturbances and the iteration protocol."""

    def __init__(self, cfg: SitToStandConfig, n: int, backend: str) -> None:
        self.cfg, self.n = cfg, n
        assert cfg.physics is not None  # the env resolved it from the backend
        self.sim = SitToStandSim(n, cfg.dt, cfg.substeps, backend, cfg.fatigue, cfg.physics)
        self.times = cfg.time_grid()
        task = cfg.task_obj
        self.ref = task.reference(self.times)  # (2, steps + 1)
        self.D = cfg.disturbance_grid(self.times)
        self.trial_steps = max(int(round(task.trial_s / cfg.dt)), 1)
        if len(self.times) > 1 and (len(self.times) - 1) % self.trial_steps == 0:
            # the episode's last sample ends its trial (trial_time = trial_s), not the next one's start
            self.ref[:, -1] = task.trial_reference(np.array([task.trial_s]))[:, 0]
        self.k = np.zeros(n, dtype=np.int64)
        self.U = np.zeros((6, n))
        self.scale = np.zeros((6, n))  # physical command per unit action (stimulation: see _commands)
        self.rest_q = np.zeros((3, n))
        self.bw = np.ones(n)
        self.ids = np.full(n, "", dtype=object)
        self.seated = np.ones(n, dtype=bool)
        self.seat_off_time = np.full(n, -1.0)  # trial time of seat-off; -1 while seated
        self._trial: np.ndarray = np.zeros(n, dtype=np.int64)
        self._within: np.ndarray = np.zeros(n, dtype=np.int64)  # steps into the current trial
        self._trial_time: np.ndarray = np.zeros(n)
        self.report, self.advance = report_kernel(backend), clock_kernel(backend)
        self._none, self.all_active = np.zeros(n, dtype=bool), np.ones(n, dtype=bool)
        self._reasons = np.array(REASONS, dtype=object)
        self._last = len(self.times) - 1
        self._last_ends_trial = self._last % self.trial_steps == 0
        n_act = len(CHANNELS[cfg.actuation])
        self._map, self._offset = np.zeros((6, n_act)), np.zeros((6, 1))
        for col, row in enumerate(CHANNELS[cfg.actuation]):
            self._map[row, col] = 0.5 if row < 2 else 1.0  # stimulation (a + 1) / 2; motors a * limit
            self._offset[row] = 0.5 if row < 2 else 0.0
        self.C = constants(tuple(getattr(cfg, f"safe_{j}_angle") for j in JOINTS), cfg.weights, MAX_SPEED,
                           OBS_BOUND, MOTOR_POWER_SCALE_W)
        self.n_obs = len(OBSERVATIONS) + (len(FULL_OBSERVATIONS) if cfg.observe == "full" else 0)
        self.obs, self.reward = np.zeros((n, N_OBS)), np.zeros(n)
        self.code, self.S = np.zeros(n, dtype=np.int64), np.zeros((N_INFO, n))

    # --- loading ---------------------------------------------------------------------------------
    def rest_pose(self, j: int, values: Mapping[str, float]) -> np.ndarray:
        """The seated equilibrium of a subject (hinge angles), solved once per subject on sub-env
        ``j`` (which it leaves loaded with that subject at rest)."""
        key = tuple(values.values())
        if key not in _REST_POSES:
            self.sim.load(j, values, 0.0, np.zeros(3), np.zeros(3), np.array([0.0, 0.0, 1.0, 1.0]))
            _REST_POSES[key] = self.sim.seated_rest(j)
        return _REST_POSES[key]

    def load(self, j: int, subject: Subject, x0: np.ndarray) -> None:
        """Start sub-env ``j`` from ``x0`` (anatomical angles and rates, then the muscle states)."""
        v = subject.values
        self.rest_q[:, j] = self.rest_pose(j, v)
        self.sim.load(j, v, self.cfg.handle_cap_N(v), hinge_from_anatomical(x0[:3]), hinge_from_anatomical(x0[3:6]),
                      x0[6:])
        self.scale[:, j] = (1.0, 1.0, v["knee_tau_max"], v["knee_tau_max"], v["hip_i_max"], v["hip_i_max"])
        self.bw[j] = body_weight_N(v)
        self.ids[j] = subject.id
        self.k[j] = 0
        self.U[:, j] = 0.0
        self.seated[j] = True
        self.seat_off_time[j] = -1.0
        self._advance(self._none)
        self._report()

    # --- stepping ----------------------------------------------------------------------------------
    def _commands(self, A: np.ndarray, active: np.ndarray, every: bool) -> None:
        """Physical commands ``U`` of the ``active`` columns from normalized actions ``A (N, n_act)``."""
        U = (self._map @ A.T + self._offset) * self.scale
        self.U = U if every else np.where(active, U, self.U)

    @staticmethod
    def _all(active: np.ndarray) -> bool:
        return bool(active.all())

    def step(self, A: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Advance the ``active`` columns by one control step; ``(reward, terminated, truncated, reason)``."""
        every = self._all(active)
        self._commands(A, active, every)
        self.sim.step(self.U, self.D[:, self.k], active)
        self._advance(active)
        self._report()
        reward, code = self.reward.copy(), self.code.copy()
        terminated = code != 0
        truncated = self.k >= self._last
        if (self._within == 0).any() and self._next_trial(active & ~terminated & ~truncated):
            self._report()  # the observation and info of the next trial's seated start
        return reward, terminated, truncated, self._reasons[code]

    def _report(self) -> None:
        sim = self.sim
        self.report(sim.Q, sim.QD, sim.X, self.U, sim.out, self.ref[:, self.k], sim.P, self.bw,
                    self._trial_time / self.cfg.task_obj.trial_s, self.C, self.obs, self.reward, self.code, self.S)

    def _next_trial(self, active: np.ndarray) -> bool:
        """The rest between trials where a trial just ended: seated at rest again, activations 0,
        fatigue recovered; whether any sub-env started a new trial."""
        task = self.cfg.task_obj
        starting = np.flatnonzero(active & (self.k % self.trial_steps == 0)).tolist()
        for j in starting:
            p = self.sim.P[:, j]
            x = self.sim.X[:, j].copy()
            x[:2] = 0.0
            if self.cfg.fatigue:
                x[2] = fatigue_after(task.rest_s, x[2], 0.0, p[I["T_f_L"]], p[I["T_r_L"]], p[I["mu_min"]])
                x[3] = fatigue_after(task.rest_s, x[3], 0.0, p[I["T_f_R"]], p[I["T_r_R"]], p[I["mu_min"]])
            self.sim.set_state(j, self.rest_q[:, j], np.zeros(3), x)
            self.U[:, j] = 0.0
            self.seated[j] = True
            self.seat_off_time[j] = -1.0
        return bool(starting)

    # --- what the env reports ------------------------------------------------------------------------
    def _advance(self, active: np.ndarray) -> None:
        """``k`` one on in the ``active`` columns, the trial clock of every column (the episode's
        last sample ends its trial and starts none) and seat-off (:func:`clock_kernel`)."""
        self.advance(self.k, active, self._last, self.trial_steps, self._last_ends_trial, self.cfg.dt,
                     self.sim.out[ROW["seat_Fz"]], self.seated, self.seat_off_time, self._trial, self._within,
                     self._trial_time)

    def observation(self) -> np.ndarray:
        return self.obs[:, :self.n_obs].astype(np.float32)

    def info(self) -> dict[str, Any]:
        S = self.S
        out: dict[str, Any] = {"time": self.times[self.k], "trial": self._trial.copy(),
                               "trial_time": self._trial_time.copy()}
        for name, rows in INFO_ROWS.items():
            value = S[rows].T if rows.stop - rows.start > 1 else S[rows.start]
            out[name] = value.astype(bool) if name in BOOL_INFO else value.copy()
        out.update(seated=self.seated.copy(), seat_off_time=self.seat_off_time.copy(),
                   ankle_reaction_N=self.sim.ankle.T.copy(), subject=self.ids.copy())
        return out

    def info_one(self, j: int) -> dict[str, Any]:
        """Sub-env ``j``'s entries of :meth:`info` (scalars as Python numbers), from one copy."""
        row = self.S[:, j].copy()
        values = row.tolist()
        out: dict[str, Any] = {"time": float(self.times[self.k[j]]), "trial": int(self._trial[j]),
                               "trial_time": float(self._trial_time[j])}
        for name, rows, flag in _INFO_ENTRIES:
            if rows.stop - rows.start > 1:
                out[name] = row[rows].astype(bool) if flag else row[rows]
            else:
                out[name] = bool(values[rows.start]) if flag else values[rows.start]
        out.update(seated=bool(self.seated[j]), seat_off_time=float(self.seat_off_time[j]),
                   ankle_reaction_N=self.sim.ankle[:, j].copy(), subject=self.ids[j])
        return out


class SitToStandEnv(PlantEnv):
    """Sit-to-stand in a hybrid exoskeleton: rise from a seat, then hold standing (seed 002 ch. 4-5).

    A three-link sagittal chain (shanks, thighs, HAT; both legs lumped, actuators per leg) on the
    shared planar core (compiled rigid-body dynamics; MuJoCo as the reference and renderer), seated on a compliant seat, with a virtual arm on walker handles,
    quadriceps FES per leg with fatigue, knee and hip motors per leg (:mod:`fes_gym.plants.sit_to_stand`,
    ``shared/spec/sit_to_stand.md``). An episode is the task's iteration protocol: ``iterations``
    trials of ``trial_s`` (20 s: rise, then hold), each starting seated at rest, with the rest between
    trials applied to the fatigue (:mod:`fes_gym.tasks.sit_to_stand`).

    ## Action Space
    ``Box(-1, 1, (n,))``, one channel per leg and actuator of the variant (``actuation``):
    ``hybrid`` (``fes_gym/SitToStand-v0``): stimulation L, R, knee motor L, R, hip motor L, R;
    ``fes_knee`` (``fes_gym/SitToStandFES-v0``): stimulation L, R, hip motor L, R;
    ``motor`` (``fes_gym/SitToStandMotor-v0``): knee motor L, R, hip motor L, R.
    Stimulation is ``(a + 1) / 2`` of the recruitable range; knee motors ``a * knee_tau_max`` N m in
    the knee-flexion direction; hip motors ``a * hip_i_max`` A (``K_m i`` in the hip-flexion
    direction, no driving torque beyond 30 rpm).

    ## Observation Space
    ``[knee, hip, ankle angle, their rates, knee and hip reference, seat force / BW, handle force /
    BW, trial phase]`` (anatomical flexion angles in rad: 0 standing straight, sitting about pi/2),
    plus ``activation_L, activation_R, fatigue_L, fatigue_R`` with ``observe="full"``; float32,
    clipped to +-50.

    ## Rewards
    ``-(w_tracking (e_knee^2 + e_hip^2) + w_stimulation mean(u^2) + w_motor_power P_motors / 100 W
    + w_fatigue (1 - mean(mu)) + w_handle |F_handle| / BW)``.

    ## Episode End
    Terminated when an anatomical angle leaves its ``safe_*_angle`` or a joint moves faster than
    20 rad/s; truncated when the task's protocol (or ``duration``) has elapsed.

    ## Arguments
    ``subject`` (``"molazadeh2020/S1"``; S2, S3, P4), ``task`` (``"sts_c"``; see
    :data:`~fes_gym.tasks.sit_to_stand.STS_TASKS`), ``duration``, ``dt`` (0.01 s), ``substeps`` (3; the seat's damping limits ``dt / substeps`` to ``2 v_seat / g``),
    ``observe``, ``reward_weights``, ``physics`` (``"compiled"``, the default on the numba backend,
    or ``"mujoco"``, the default on numpy; see the Version History), ``disturbance`` (``t -> N m`` on every joint or ``(ankle, knee,
    hip)``), ``fatigue``, ``initial_fatigue``, ``initial_angle_noise`` (uniform trunk lean of the
    seated start, rad), ``actuation``, ``handle_force_max_N`` (the handle-force bound, >= 0; default
    the subject's ``handle_cap_bw`` body weights), ``safe_ankle_angle``, ``safe_knee_angle``,
    ``safe_hip_angle``, ``backend``, ``render_mode`` (``"rgb_array"``: MuJoCo's offscreen frame).
    Reset options: ``subject``, ``fatigue`` (one value or per leg ``(L, R)``), ``state`` (anatomical
    ``[ankle, knee, hip angle, their rates, a_L, a_R, mu_L, mu_R]``, angles inside the joint ranges).

    ## Version History
    * v0: initial release. ``physics`` added (``"compiled"``, the default on the numba backend: the
      planar core's numba rigid-body dynamics inside one compiled control step; ``"mujoco"``:
      MuJoCo's RK4, one call per substep, as before, and the default on the numpy backend). Both integrate the same held forces with RK4 and agree to rounding,
      so trajectories changed only in the last bits (the golden cases were re-recorded).
      The last sample of an episode that ends a trial reports that trial's standing reference (it
      reported the seated start of a next trial): the reference and error of that one sample, in
      the observation and info, and the last step's tracking reward changed.
    """

    plant_name = "sit_to_stand"

    def __init__(self, actuation: str = "hybrid", render_mode: str | None = None, backend: str | None = None,
                 **kwargs: Any) -> None:
        self.config = SitToStandConfig.from_kwargs({**kwargs, "actuation": actuation})
        self.actuation = self.config.actuation
        self._init_template(render_mode, backend, {"actuation": self.actuation})
        if self.config.physics is None:
            self.config.physics = "compiled" if self.backend == "numba" else "mujoco"
        elif self.config.physics == "compiled" and self.backend != "numba":
            raise ConfigError("physics='compiled' needs backend='numba' (the planar core's rigid-body kernels are "
                              "numba); use physics='mujoco' with the numpy backend")
        self._set_render_fps(self.config.dt)
        cfg = self.config
        first = cfg.fixed_subject or self._first_sampled()
        self.actuators = cfg.actuators(first.values)
        self.n_act = len(self.actuators)
        self.observation_names = OBSERVATIONS + (FULL_OBSERVATIONS if cfg.observe == "full" else ())
        self.action_space = spaces.Box(-1.0, 1.0, (self.n_act,), dtype=np.float32)
        high = np.full(len(self.observation_names), OBS_BOUND, dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self._core = SitToStandBatch(cfg, 1, self.backend)
        self._renderer: Any = None

    def _first_sampled(self) -> Subject:
        from ..subjects import load_subject

        bases = getattr(self.config.sampler, "bases", ())
        return load_subject(bases[0] if bases else DEFAULT_SUBJECT)

    @property
    def description(self) -> EnvDescription:
        subject = self.subject
        K_m = subject["hip_Km"] if subject is not None else None
        return EnvDescription(env_id=self.env_id, dt=self.config.dt, actuators=self.actuators,
                              observation_names=self.observation_names, observe=self.config.observe,
                              subject=subject, task=self.config.task_obj, K_m=K_m)

    def _use_subject(self, subject: Subject) -> None:
        self._plant = SitToStandPlant(subject)

    def _initial_state(self, options: dict) -> np.ndarray:
        return initial_state(self.config, self._core, self._plant.subject, options, self.np_random)

    def _start(self, x0: np.ndarray) -> None:
        self._core.load(0, self._plant.subject, x0)

    def _step(self, action: list[float]) -> tuple:
        reward, terminated, truncated, reason = self._core.step(np.array([action]), self._core.all_active)
        return self._transition(reward[0], terminated[0], truncated[0], reason[0])

    def _observation(self) -> np.ndarray:
        return self._core.observation()[0]

    def _info(self) -> dict[str, Any]:
        return self._core.info_one(0)

    def render(self) -> np.ndarray | None:
        if not self._check_render():
            return None
        from ..plants.planar import TreeRenderer

        sim = self._core.sim.sim(0)
        if self._renderer is None or self._renderer.model is not sim.model:
            self._renderer = TreeRenderer(sim.model, 480, 480)
        return self._renderer.render(sim.data)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        super().close()

    def __getstate__(self) -> dict[str, Any]:
        state = super().__getstate__()
        state["_renderer"] = None  # a GL context does not pickle; render() makes a new one
        return state


def initial_state(cfg: SitToStandConfig, core: SitToStandBatch, subject: Subject, options: dict,
                  rng: np.random.Generator) -> np.ndarray:
    """The episode's start ``[angles, rates, a_L, a_R, mu_L, mu_R]`` (anatomical) from the reset
    options: the subject's seated equilibrium (trunk lean drawn from ``initial_angle_noise``) or
    ``options["state"]``; fatigue from ``options["fatigue"]`` (one value or per leg)."""
    given = np.asarray(options.get("fatigue", cfg.initial_fatigue), dtype=float)
    mu = np.broadcast_to(given, (2,)) if given.ndim == 0 else given
    if mu.shape != (2,) or not np.all((mu > 0.0) & (mu <= 1.0)):
        raise ConfigError(f"reset option 'fatigue' must be one number or (L, R) in (0, 1], got {options.get('fatigue')!r}")
    if "state" in options:
        x = np.asarray(options["state"], dtype=float)
        if x.shape != (10,):
            raise ConfigError("reset option 'state' must be 10 numbers [ankle, knee, hip angle (rad), their rates "
                              f"(rad/s), a_L, a_R in [0, 1], mu_L, mu_R in (0, 1]], got {options['state']!r}")
        for i, joint in enumerate(JOINTS):
            lo, hi = ANATOMICAL_RANGE_RAD[joint]
            if not lo <= x[i] <= hi:
                raise ConfigError(f"reset option 'state': the {joint} angle must be in [{lo:g}, {hi:g}] rad "
                                  f"(the joint's range), got {x[i]!r}")
        if not (np.all((x[6:8] >= 0.0) & (x[6:8] <= 1.0)) and np.all((x[8:] > 0.0) & (x[8:] <= 1.0))):
            raise ConfigError(f"reset option 'state': a_L, a_R must be in [0, 1] and mu_L, mu_R in (0, 1], "
                              f"got {x[6:].tolist()}")
        return x
    phi = hinge_from_anatomical(core.rest_pose(0, subject.values))
    if cfg.initial_angle_noise > 0:
        phi[2] += float(rng.uniform(-cfg.initial_angle_noise, cfg.initial_angle_noise))
    return np.concatenate([phi, np.zeros(3), [0.0, 0.0], mu])


class SitToStandVectorEnv(PlantVectorEnv):
    """Batched :class:`SitToStandEnv` (the same :class:`SitToStandBatch`, ``N`` columns)."""

    env_class = SitToStandEnv

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(num_envs, backend, **kwargs)
        self._core = SitToStandBatch(self.config, self.num_envs, self.backend)

    def _load(self, j: int, x0: np.ndarray) -> None:
        self._core.load(j, self.template.plant.subject, x0)

    def _step_batch(self, actions: np.ndarray, pending: np.ndarray) -> tuple:
        return self._core.step(actions, ~pending)

    def _observation(self) -> np.ndarray:
        return self._core.observation()

    def _info(self) -> dict[str, Any]:
        return self._core.info()

    @property
    def actuation(self) -> str:
        return self.config.actuation
