"""Knee-extension rig environments: ``fes_gym/KneeFES-v0`` and ``fes_gym/KneeHybrid-v0`` (``hybrid``).

The per-step computations (reward, termination, observation, info) are module functions written
on values that may be Python floats (the single env) or arrays over a batch (the vector env,
:mod:`fes_gym.envs.knee_vector`), so both envs run the same code.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from gymnasium import spaces

from ..errors import ConfigError
from ..physiology.recruitment import stimulation_level
from ..plants.knee import HALF_PI, M0, THETA_EQ, KneePlant, knee_gain_kernel, knee_step_kernel
from ..subjects import Subject
from ..units import DEG_PER_RAD
from ..validation import check_bool, check_number
from .actuators import Actuator, EnvDescription
from .base import PlantEnv, check_action, check_batch_action
from .knee_config import (
    ELECTRODE_RESISTANCE_OHM,
    PULSE_WIDTH_S,
    STIM_FREQUENCY_HZ,
    KneeConfig,
)

__all__ = ["KneeEnv", "KneeFESEnv", "KneeHybridEnv", "check_action", "check_batch_action", "fes_power"]

MEASURED_OBS = ("theta", "theta_dot", "reference", "reference_dot", "reference_ddot", "last_stimulation")
HYBRID_MEASURED_OBS = MEASURED_OBS + ("last_motor",)
FULL_EXTRA_OBS = ("activation", "fatigue")

_FES_POWER_GAIN = (STIM_FREQUENCY_HZ * PULSE_WIDTH_S * 1e-3) ** 2 * ELECTRODE_RESISTANCE_OHM
MAX_ANGULAR_VELOCITY = 50.0  # rad/s: observation bound; faster motion terminates the episode
MAX_REFERENCE_ACCEL = 1000.0  # rad/s^2: observation bound of reference_ddot


def fes_power(stim_mA: Any) -> Any:
    """Electrical stimulation power ``(f_s w_p I)^2 R_s`` (W) for amplitude ``I`` in mA."""
    return _FES_POWER_GAIN * stim_mA * stim_mA


# --- the knee's per-step computations, on floats or on batches --------------------------------------
def motor_power(cfg: KneeConfig, i: Any, thd: Any) -> Any:
    """Electrical input power of the motor ``R i^2 + K_m i theta_dot`` (W)."""
    return cfg.motor_resistance * i * i + cfg.K_m * i * thd


def knee_reward(cfg: KneeConfig, e: Any, u: Any, p_motor: Any, mu: Any, maximum: Callable = max) -> Any:
    """``-(w_tracking e^2 + w_stimulation u^2 + w_motor_power max(P_m, 0) + w_fatigue (1 - mu))``."""
    w = cfg.weights
    return -(w["tracking"] * e * e + w["stimulation"] * u * u
             + w["motor_power"] * maximum(p_motor, 0.0) + w["fatigue"] * (1.0 - mu))


def termination_reason(cfg: KneeConfig, phi: float, thd: float) -> str:
    """Why the episode ends in this state (``""``: it goes on); NaN states end it."""
    lo, hi = cfg.safe_knee_angle
    if not lo <= phi <= hi:
        return (f"knee angle {phi * DEG_PER_RAD:.1f} deg left the safe range "
                f"[{lo * DEG_PER_RAD:.1f}, {hi * DEG_PER_RAD:.1f}] deg")
    if not abs(thd) <= MAX_ANGULAR_VELOCITY:
        return f"angular velocity {thd:.1f} rad/s beyond {MAX_ANGULAR_VELOCITY} rad/s"
    return ""


def knee_observation(hybrid: bool, full: bool, th: Any, thd: Any, act: Any, mu: Any, r: Any, rd: Any, rdd: Any,
                     last_stim: Any, last_motor: Any) -> list:
    """Observation entries in the order of ``observation_names`` (see the env docstring)."""
    obs = [th, thd, r, rd, rdd, 0.5 * (last_stim + 1.0)]
    if hybrid:
        obs.append(last_motor)
    if full:
        obs += [act, mu]
    return obs


def knee_info(cfg: KneeConfig, zero: Any, t: Any, th: Any, thd: Any, act: Any, mu: Any, phi: Any,
              r: Any, rd: Any, rdd: Any, u: Any, i: Any, stim_mA: Any, gain: Any, tau_d: Any,
              subject: Any) -> dict[str, Any]:
    """The info of a state (see the env docstring); ``zero`` is 0 in the values' form."""
    return {
        "time": t,
        "angle": th,
        "knee_angle": phi,
        "angular_velocity": thd,
        "reference": r,
        "reference_dot": rd,
        "reference_ddot": rdd,
        "error": r - th,
        "stimulation": u,
        "stimulation_mA": stim_mA,
        "activation": act,
        "fatigue": mu,
        "fes_torque": gain * act * mu,
        "motor_current": i,
        "motor_torque": cfg.K_m * i if cfg.hybrid else zero,
        "motor_power_W": motor_power(cfg, i, thd) if cfg.hybrid else zero,
        "fes_power_W": fes_power(stim_mA),
        "disturbance_torque": tau_d,
        "subject": subject,
    }


def knee_actuators(cfg: KneeConfig) -> tuple[Actuator, ...]:
    acts: tuple[Actuator, ...] = (Actuator("stimulation", "stimulation", "1", 0.0, 1.0),)
    if cfg.hybrid:
        acts += (Actuator("motor", "motor", "A", -cfg.i_max, cfg.i_max),)
    return acts


def knee_observation_space(names: tuple[str, ...]) -> spaces.Box:
    bounds = {"theta": math.pi, "reference": math.pi, "last_stimulation": 1.0, "last_motor": 1.0,
              "activation": 1.0, "fatigue": 1.0, "theta_dot": MAX_ANGULAR_VELOCITY,
              "reference_dot": MAX_ANGULAR_VELOCITY, "reference_ddot": MAX_REFERENCE_ACCEL}
    high = np.array([bounds[n] for n in names], dtype=np.float32)
    low = np.where(np.isin(names, ("last_stimulation", "activation", "fatigue")), 0.0, -high).astype(np.float32)
    return spaces.Box(low, high, dtype=np.float32)


class KneeEnv(PlantEnv):
    """Seated leg-extension rig with quadriceps FES and, for the hybrid env, a knee motor.

    The plant is :class:`fes_gym.plants.KneePlant` (seed 000, ch. 4.1/6.1 with the fatigue state of
    eq. 3.6). The public angle convention is the shank angle ``theta`` of ch. 4-6 (rad): ``theta +
    theta_eq`` is the shank angle from vertical, extension positive; the anatomical knee angle is
    ``phi = pi/2 - theta - theta_eq`` (0 = full extension). Tasks ("step to 40 deg") are in ``theta``.

    ## Action Space
    ``Box(-1, 1, (1,))`` for ``KneeFES-v0``, ``Box(-1, 1, (2,))`` ordered [stimulation, motor] for
    ``KneeHybrid-v0``. The affine maps (``env.unwrapped.actuators``) are

    | index | actuator | physical range | map |
    |---|---|---|---|
    | 0 | stimulation (normalized, Kirsch 2.7) | [0, 1] | ``u = (a + 1) / 2`` |
    | 1 | motor current | [-i_max, i_max] A | ``i = a * i_max`` (torque ``K_m i``) |

    Actions that are NaN, infinite, of the wrong shape or outside [-1, 1] raise ``ValueError``;
    nothing is clipped.

    ## Observation Space
    ``Box`` of float32, ``"measured"`` mode (what the rig senses or the controller knows):

    | index | observation | unit |
    |---|---|---|
    | 0 | theta | rad |
    | 1 | theta_dot (bounded by 50 rad/s) | rad/s |
    | 2-4 | reference, its rate and acceleration | rad, rad/s, rad/s^2 |
    | 5 | last applied stimulation (normalized) | 1 |
    | 6 | last motor current / i_max (hybrid only) | 1 |

    ``observe="full"`` appends the hidden muscle states ``activation`` and ``fatigue`` (mu).

    ## Rewards
    ``r = -(w_tracking e^2 + w_stimulation u^2 + w_motor_power max(P_m, 0) + w_fatigue (1 - mu))``
    per step, with ``e = reference - theta`` (rad), ``u`` the normalized stimulation, ``P_m = R i^2 +
    K_m i theta_dot`` the motor's electrical input power (W) and ``1 - mu`` the lost force capacity.
    Defaults ``reward_weights = {"tracking": 1.0, "stimulation": 0.05, "motor_power": 0.002,
    "fatigue": 0.1}``: 1 rad^2 of error costs as much as 500 W of motor power.

    ## Starting State
    At rest at the passive equilibrium of the subject (plus load), ``a = 0``, ``mu =
    initial_fatigue``; ``initial_angle_noise`` (rad) adds a uniform offset drawn from the env's
    ``np_random``. ``reset(options=...)`` accepts ``subject`` (id, path, mapping, Subject),
    ``fatigue`` (initial mu) and ``state`` ([theta, theta_dot, a, mu]).

    ## Episode End
    | condition | signal |
    |---|---|
    | knee angle leaves ``safe_knee_angle`` (default -5 to 115 deg), ``abs(theta_dot) > 50`` rad/s, or the state is not finite | ``terminated``, ``info["termination_reason"]`` |
    | the task duration elapses | ``truncated`` |

    After ``terminated`` or ``truncated`` the episode is over: ``step`` raises
    ``gymnasium.error.ResetNeeded`` until ``reset`` (the vector envs reset that sub-env on its next
    step instead, ``NEXT_STEP`` autoreset). ``env.unwrapped.max_episode_steps`` is the episode's
    length in steps, ``round(duration / dt)``; the registered ``spec.max_episode_steps`` is ``None``
    because the length follows ``duration``, and a ``TimeLimit`` fixed at registration would not.

    ## Arguments
    ``subject`` (id, path, mapping, Subject, or a callable ``rng -> Subject`` such as
    :class:`~fes_gym.subjects.SubjectSampler` for per-episode subjects), ``task`` (name of
    :data:`fes_gym.tasks.KNEE_TASKS`, a Task, a mapping, or a function ``t -> theta``), ``duration``
    (s, overrides the task's), ``dt`` (control period, 0.01 s), ``substeps`` (RK4 substeps per
    step, 2), ``observe``, ``reward_weights``, ``disturbance`` (impulses or ``t -> N m``, added to
    the task's), ``added_load`` (``{mass, distance}``), ``fatigue`` (False holds mu),
    ``initial_fatigue``, ``initial_angle_noise``, ``safe_knee_angle`` (rad), ``render_mode``
    (``"rgb_array"``), ``backend`` (``"numba"`` where it imports, or ``"numpy"``), ``hybrid`` (set by
    the registry: False for ``KneeFES-v0``, True for ``KneeHybrid-v0``); hybrid only: ``i_max`` (9 A), ``K_m`` (6 N m/A), ``motor_resistance``
    (1 ohm, assumed). Unknown names raise with the allowed list.

    ``task`` forms: a built-in name; a :class:`~fes_gym.tasks.Task`; a function ``t -> theta`` (rad)
    or ``t -> (theta, rate, acceleration)``, evaluated per time (a constant such as ``lambda t:
    0.5`` or a scalar-only ``lambda t: 0.3 * math.sin(t)`` works), over ``duration`` or 30 s; or a
    mapping with ``reference`` (``{"type": "setpoints" | "sinusoid" | "samples", ...}`` with angles in
    rad or ``*_deg``, a Reference or a function) and optionally ``duration``, ``impulses``,
    ``added_load``, ``ss_window``, ``name``, ``notes`` (see :func:`fes_gym.tasks.make_task`).

    ``dt`` and ``substeps`` must keep the RK4 step ``dt / substeps`` inside the stability limit of
    the subject's linearized dynamics (knee angles across ``safe_knee_angle`` within 0-115 deg, at
    rest and under full stimulation; :mod:`fes_gym.plants.stability`); the fixed subject, or a
    sampler's base subjects, are checked at construction and a ``ConfigError`` gives the limit and
    the substeps that meet it. Subjects drawn per episode are not checked. A subject with a
    parameter outside its plausible range (:mod:`fes_gym.subjects.schema`), a NaN or an infinity is
    refused naming the field; so is a non-finite disturbance torque.

    ## Info
    Every ``reset``/``step`` returns, in SI units (angles in rad): ``time``, ``angle``,
    ``knee_angle``, ``angular_velocity``, ``reference``, ``reference_dot``, ``reference_ddot``,
    ``error``, ``stimulation`` (normalized, applied over the last step), ``stimulation_mA``,
    ``activation``, ``fatigue``, ``fes_torque``, ``motor_current``, ``motor_torque``,
    ``motor_power_W``, ``fes_power_W``, ``disturbance_torque``, ``subject``.

    ## Version History
    * v0: initial release. Stepping after termination raises ``ResetNeeded`` (it was allowed);
      ``dt``/``substeps`` beyond the subject's RK4 stability limit and implausible subject values
      are refused at construction.
    """

    plant_name = "knee"
    hybrid = False

    def __init__(self, hybrid: bool = False, render_mode: str | None = None, backend: str | None = None,
                 **kwargs: Any) -> None:
        self.hybrid = check_bool(hybrid, "hybrid")
        self._init_template(render_mode, backend, {"hybrid": self.hybrid})
        self.config = cfg = KneeConfig.from_kwargs(self.hybrid, kwargs)
        self._set_render_fps(cfg.dt)
        self.actuators = knee_actuators(cfg)
        self.n_act = len(self.actuators)
        self._rest_action = [-1.0, 0.0][: self.n_act]  # zero stimulation, zero current
        names = HYBRID_MEASURED_OBS if self.hybrid else MEASURED_OBS
        self.observation_names = names + (FULL_EXTRA_OBS if cfg.observe == "full" else ())
        self._full = cfg.observe == "full"
        self.action_space = spaces.Box(-1.0, 1.0, (self.n_act,), dtype=np.float32)
        self.observation_space = knee_observation_space(self.observation_names)
        self._times = cfg.time_grid()
        self._n_steps = len(self._times) - 1
        r, rd, rdd = cfg.task_obj.reference(self._times)
        self._ref = (np.asarray(r, float), np.asarray(rd, float), np.asarray(rdd, float))
        self._tau_d = cfg.disturbance_grid(self._times)
        # the same grids as Python floats: a step reads them without numpy scalar calls
        self._times_list: list[float] = self._times.tolist()
        self._ref_lists: tuple[list[float], ...] = tuple(v.tolist() for v in self._ref)
        self._tau_list: list[float] = np.asarray(self._tau_d, dtype=float).tolist()
        self._h = cfg.dt / cfg.substeps
        # Python floats through ``math`` are faster than numpy on one env.
        self._scalar_backend = "numba" if self.backend == "numba" else "math"
        self._x: tuple[float, ...] = (0.0, 0.0, 0.0, 1.0)
        self._k = 0
        self._last = self._rest_action

    @property
    def description(self) -> EnvDescription:
        """What a policy may know before acting (see :mod:`baselines.base`)."""
        return EnvDescription(
            env_id=self.env_id, dt=self.config.dt, actuators=self.actuators,
            observation_names=self.observation_names, observe=self.config.observe,
            subject=self.subject, task=self.config.task_obj,
            K_m=self.config.K_m if self.hybrid else None,
        )

    @property
    def plant(self) -> KneePlant:
        """The simulated plant of the current episode (load included)."""
        return super().plant

    # --- template hooks ----------------------------------------------------------------------
    def _use_subject(self, subject: Subject) -> None:
        self._plant = self.config.plant_for(subject)
        self._p = self._plant.p.copy() if self._scalar_backend == "numba" else self._plant._p_tuple
        self._c = self._p[M0:M0 + 6]
        self._theta_eq = float(self._plant.p[THETA_EQ])
        self._rest = float(self._plant.equilibrium_angle())
        self._step_kernel = knee_step_kernel(self._plant.form, self._scalar_backend)
        self._gain_kernel = knee_gain_kernel(self._plant.form, self._scalar_backend)

    def _initial_state(self, options: dict) -> tuple[float, ...]:
        cfg = self.config
        mu0 = check_number(options.get("fatigue", cfg.initial_fatigue), "reset option 'fatigue'", 0.0, 1.0,
                           low_open=True)
        theta0 = self._rest
        if cfg.initial_angle_noise > 0:
            theta0 += float(self.np_random.uniform(-cfg.initial_angle_noise, cfg.initial_angle_noise))
        x: tuple[float, ...] = (theta0, 0.0, 0.0, mu0)
        if "state" in options:
            x = tuple(float(v) for v in options["state"])
            if (len(x) != 4 or not all(math.isfinite(v) for v in x) or abs(x[1]) > MAX_ANGULAR_VELOCITY
                    or not (0 <= x[2] <= 1 and 0 < x[3] <= 1)):
                raise ConfigError("reset option 'state' must be finite [theta, theta_dot (|.| <= "
                                  f"{MAX_ANGULAR_VELOCITY} rad/s), a in [0, 1], mu in (0, 1]], got {x}")
        return x

    def _start(self, x0: tuple[float, ...]) -> None:
        self._x = x0
        self._k = 0
        self._last = self._rest_action
        self._applied = (0.0, 0.0)

    def _step(self, a: list[float]):
        cfg = self.config
        u = 0.5 * (a[0] + 1.0)
        i = a[1] * cfg.i_max if self.hybrid else 0.0
        th, thd, act, mu = self._x
        self._x = self._step_kernel(th, thd, act, mu, u, i, self._tau_list[self._k], self._p, self._h, cfg.substeps)
        self._k += 1
        self._last = a
        self._applied = (u, i)
        th, thd, act, mu = self._x
        p_motor = motor_power(cfg, i, thd) if self.hybrid else 0.0
        reward = knee_reward(cfg, self._ref_lists[0][self._k] - th, u, p_motor, mu)
        info = self._info()
        reason = termination_reason(cfg, info["knee_angle"], thd)
        if reason:
            info["termination_reason"] = reason
        return self._observation(), float(reward), bool(reason), self._k >= self._n_steps, info

    def _observation(self) -> np.ndarray:
        th, thd, act, mu = self._x
        k, ref, last = self._k, self._ref_lists, self._last
        return np.array(knee_observation(self.hybrid, self._full, th, thd, act, mu, ref[0][k], ref[1][k], ref[2][k],
                                         last[0], last[-1]), dtype=np.float32)

    def _info(self) -> dict[str, Any]:
        th, thd, act, mu = self._x
        k = self._k
        u, i = self._applied if k else (0.0, 0.0)
        phi = HALF_PI - th - self._theta_eq
        subj = self._plant_subject
        assert subj is not None  # set by reset before any info
        stim_mA = float(stimulation_level(u, subj["I_t"], subj["I_s"])) if u > 0 else 0.0
        ref = self._ref_lists
        return knee_info(self.config, 0.0, self._times_list[k], th, thd, act, mu, phi, ref[0][k], ref[1][k], ref[2][k],
                         u, i, stim_mA, self._gain_kernel(phi, -thd, self._c), self._tau_list[k - 1] if k else 0.0,
                         subj.id)

    def render(self) -> np.ndarray | None:
        if not self._check_render():
            return None
        from .rendering import render_knee

        th, _, _, mu = self._x
        return render_knee(
            theta=th, reference=float(self._ref[0][self._k]), theta_eq=self._theta_eq,
            stimulation=self._applied[0] if self._k else 0.0, fatigue=mu,
            motor_current=self._applied[1] if self.hybrid and self._k else None,
            i_max=self.config.i_max if self.hybrid else None, time=float(self._times[self._k]),
        )


class KneeFESEnv(KneeEnv):
    """``KneeEnv(hybrid=False)``: the class behind ``fes_gym/KneeFES-v0`` under its old name."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(hybrid=False, **kwargs)


class KneeHybridEnv(KneeEnv):
    """``KneeEnv(hybrid=True)``: the class behind ``fes_gym/KneeHybrid-v0`` under its old name."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(hybrid=True, **kwargs)
