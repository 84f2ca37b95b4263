"""Allocation mode: an outer feedback law demands a knee torque, the agent chooses the FES share.

In *direct* mode an agent drives ``[stimulation, motor]`` of ``fes_gym/KneeHybrid-v0`` itself. In
*allocation* mode (``shared/design.md``, "Allocation as a wrapper") it does not fly the joint: a
model-based outer law computes the demanded torque ``tau_d`` from the measured angle, rate and
reference, and the agent only decides which fraction ``s`` of it the quadriceps should produce
(optionally plus a small bounded residual torque). :class:`TorqueAllocator` turns ``(s, tau_d)``
into stimulation and motor current through the *model's* muscle and *estimated* muscle states;
it is the one object shared by the training wrapper (:class:`AllocationWrapper`, the SB3 adapter
in :mod:`agents.vec_env`) and :class:`agents.policy.TrainedPolicy`, so a trained allocation agent
acts on the plain env exactly as it was trained.

Outer laws (torques in N m, extension positive; ``e = r - theta``, ``e_dot = r_dot - theta_dot``;
``tau_n(theta, theta_dot) = -m g l_c sin(theta + theta_eq) + tau_p`` is the model's unactuated
joint torque, i.e. gravity plus passive torque (2.2) of eq. (4.1)/(6.1)):

* ``"feedback_linearization"`` (seed 000 ch. 5, eq. 5.14 with the linear outer loop
  ``u_2 = -kd e_2 - kp e_1 - ki int(e)`` in place of the super-twisting term of 5.17-5.19):
  ``tau_d = -tau_n(theta, theta_dot) + J (r_ddot + kd e_dot + kp e + ki int(e))``, gains in
  1/s^2, 1/s and 1/s^3 (defaults 100, 20, 0: a critically damped error at 10 rad/s). The
  integral (stable for ``ki < kd kp``) stands in for the super-twisting integral term: it removes
  the steady error that model mismatch leaves. Cancelling the model's exponential passive walls
  (2.2) at the *measured* angle feeds back positively under mismatch, so stiff gains are needed
  on sampled subjects whose ``theta_eq`` is off the model's (``LEARNED.md``).
* ``"pd"``: ``tau_d = -tau_n(r, 0) + kp e + kd e_dot + ki int(e)`` (holding-torque feedforward at
  the reference, as :class:`baselines.simple.MotorOnlyPD`), gains in N m/rad, N m s/rad and
  N m/(rad s) (60, 6, 60).

The integral term is clamped to ``+-integral_limit`` N m (anti-windup).

Allocation of ``tau = tau_d + tau_res`` for FES share ``s`` (all from the model, never from the
plant's true hidden states):

1. Observers integrate activation (2.6) and fatigue (3.6) from the *applied* stimulation
   (``info["stimulation"]``) with the model's ``T_a, T_f, T_r, mu_min`` (RK4, zero-order hold):
   ``a_hat``, ``mu_hat``. They start at ``a_hat = 0`` (the stimulator was off) and
   ``mu_hat = initial_fatigue_estimate`` (1: assumed rested).
2. Requested activation ``a_req = s tau / (psi_l psi_v(theta, theta_dot) mu_hat)`` (2.3).
3. Activation lag (``lag_compensation``): ``"invert"`` inverts the discretized (2.6) so that
   ``a_hat`` reaches ``a_req`` at the end of the step (deadbeat:
   ``u = (a_req - A a_hat) / (1 - A)``, ``A`` the RK4 decay factor of ``exp(-dt/T_a)``);
   ``"none"`` commands the steady-state value ``u = a_req``. ``u`` is clipped to [0, 1].
4. The FES torque expected at the end of the step, ``tau_fes = psi_l psi_v a_hat' mu_hat'``
   (observer prediction under ``u``), is what the motor does not have to supply:
   ``i = (tau - tau_fes) / K_m`` clipped to ``[-i_max, i_max]``. So FES torque + motor torque =
   demand whenever no limit binds, and the motor absorbs the activation transient. (Step 2 is
   repeated once with the predicted ``mu_hat'`` so that share 1 leaves the motor idle.) The gain
   is taken at the measured ``(theta, theta_dot)``: during fast motion the plant's gain changes
   within the step (``psi_v`` depends on the rate), so the plant's FES torque matches the
   expectation only once the motion settles.

``info["allocation_limit"]`` names what kept the split from being delivered: ``"stimulation_max"``
(the FES share needs more than full stimulation, or the muscle has no capacity at this angle; the
motor supplies the rest if it can), ``"motor_current_max"`` (the total demand is not delivered),
both joined by ``"+"``, or ``""``. A clip of ``u`` at 0 (a negative FES request, or activation
decaying slower than the share falls) is not a limit: the motor absorbs it.

Observation in allocation mode (float32): the env's measured observation followed by

| entry | meaning |
|---|---|
| ``fatigue_estimate`` | ``mu_hat`` (1) |
| ``torque_demand`` | outer-law demand ``tau_d / torque_scale`` (1) |
| ``fes_capacity`` | ``psi_l psi_v(theta, theta_dot) mu_hat / torque_scale``: the most FES torque at full activation (1) |

with ``torque_scale = K_m i_max`` (the motor's torque range) unless configured.

Action in allocation mode: ``Box(-1, 1, (1,))`` = FES share ``s = (a + 1) / 2``, or ``(2,)`` with
the residual ``tau_res = a[1] * residual_torque`` when ``residual_torque > 0``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.estimation import MuscleObserver
from fes_gym.physiology import NUMPY
from fes_gym.plants.knee import (
    ALPHA,
    FATIGUE_ON,
    M0,
    MU_MIN,
    T_A,
    T_F,
    T_R,
    KneePlant,
    knee_gain_kernel,
    make_knee_rhs,
)
from fes_gym.validation import check_choice, check_int, check_number

from .allocation_base import (
    LIMIT_MOTOR,
    LIMIT_STIM,
    AllocationConfigBase,
    AllocationKind,
    AllocationWrapperBase,
    check_measured,
    checked_action,
)

OUTER_LAWS = ("feedback_linearization", "pd")
LAG_COMPENSATIONS = ("invert", "none")
DEFAULT_GAINS = {"feedback_linearization": (100.0, 20.0, 0.0), "pd": (60.0, 6.0, 60.0)}
EXTRA_OBS = ("fatigue_estimate", "torque_demand", "fes_capacity")
_MIN_CAPACITY = 1e-6  # N m: below this the muscle cannot carry a share


@dataclass
class AllocationConfig(AllocationConfigBase):
    """Settings of allocation mode (see the module docstring).

    Attributes:
        outer_law: ``"pd"`` or ``"feedback_linearization"`` (ch. 5, eq. 5.14).
        kp, kd, ki: outer-law gains; ``None`` takes the law's default (100, 20, 0 for feedback
            linearization in 1/s^2, 1/s, 1/s^3; 60, 6, 60 for PD in N m/rad, N m s/rad,
            N m/(rad s)).
        integral_limit: bound of the integral term's torque (N m).
        model_subject: subject of the controller's own model (may differ from the plant's).
        model_K_m: the model's motor constant (N m/A); ``None`` takes the env's. A model passed
            to :class:`TorqueAllocator` brings its own.
        residual_torque: bound of the agent's residual torque (N m); 0 disables the residual.
        lag_compensation: ``"invert"`` (deadbeat inversion of 2.6) or ``"none"``.
        initial_fatigue_estimate: ``mu_hat`` at the start of an episode.
        torque_scale: torque normalization of the observation (N m); ``None``: ``K_m i_max``.
        observer_substeps: RK4 substeps of the observers per control step.
    """

    outer_law: str = "pd"
    kp: float | None = None
    kd: float | None = None
    ki: float | None = None
    integral_limit: float = 20.0
    model_subject: Any = "kirsch2016/SCI"
    model_K_m: float | None = None
    residual_torque: float = 0.0
    lag_compensation: str = "invert"
    initial_fatigue_estimate: float = 1.0
    torque_scale: float | None = None
    observer_substeps: int = 2

    def __post_init__(self) -> None:
        check_choice(self.outer_law, "allocation.outer_law", OUTER_LAWS)
        for name, default in zip(("kp", "kd", "ki"), DEFAULT_GAINS[self.outer_law]):
            if getattr(self, name) is None:
                setattr(self, name, default)
        for name in ("kp", "kd", "ki", "integral_limit", "residual_torque"):
            setattr(self, name, check_number(getattr(self, name), f"allocation.{name}", 0.0))
        for name in ("model_K_m", "torque_scale"):
            if getattr(self, name) is not None:
                check_number(getattr(self, name), f"allocation.{name} (or None)", 0.0, low_open=True)
        check_choice(self.lag_compensation, "allocation.lag_compensation", LAG_COMPENSATIONS)
        check_number(self.initial_fatigue_estimate, "allocation.initial_fatigue_estimate", 0.0, 1.0, low_open=True)
        check_int(self.observer_substeps, "allocation.observer_substeps", 1, 100)

    @property
    def gains(self) -> tuple[float, float, float]:
        """``(kp, kd, ki)``; ``__post_init__`` has replaced a ``None`` by the law's default."""
        assert self.kp is not None and self.kd is not None and self.ki is not None
        return self.kp, self.kd, self.ki



def _as_array(values: Any, n: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(values, dtype=np.float64), (n,)).copy()


class TorqueAllocator:
    """Outer law + observers + FES/motor split for a batch of ``num_envs`` episodes.

    Lifecycle per episode: :meth:`start` with the reset's ``(obs, info)``; then per step
    :meth:`command` (agent action -> env action) and :meth:`update` with the step's
    ``(obs, info)``. ``info`` is a single env's dict of scalars or a vector env's dict of arrays;
    only measured keys are read (``angle``, ``angular_velocity``, ``reference``,
    ``reference_dot``, ``reference_ddot``, ``stimulation``).

    Args:
        config: allocation settings.
        description: the env's :class:`fes_gym.envs.EnvDescription` (dt, actuators, K_m).
        num_envs: batch size.
        model: the controller's model; default ``KneePlant(config.model_subject)``.
    """

    def __init__(self, config: AllocationConfig, description: EnvDescription, num_envs: int = 1,
                 model: KneePlant | None = None) -> None:
        if not description.hybrid:
            raise ConfigError(f"allocation mode needs a motor: {description.env_id} has none "
                              "(use fes_gym/KneeHybrid-v0)")
        check_measured(description)
        self.config = config
        self.description = description
        self.num_envs = int(num_envs)
        self.dt = float(description.dt)
        if description.K_m is None:
            raise ConfigError(f"allocation mode needs the motor constant: {description.env_id}'s description "
                              "has no K_m")
        motor = next(a for a in description.actuators if a.kind == "motor")
        self.i_max = float(motor.high)
        # The scale is the device's (not the model's), so the observation is the same whatever model.
        self.torque_scale = float(config.torque_scale or description.K_m * self.i_max)
        self.set_model(model if model is not None else
                       KneePlant(config.model_subject, K_m=config.model_K_m or description.K_m))
        n = self.num_envs
        self.a_hat, self.mu_hat = np.zeros(n), np.ones(n)
        self.tau_outer, self.gain = np.zeros(n), np.zeros(n)
        self.error_integral = np.zeros(n)
        self.action_space = spaces.Box(-1.0, 1.0, (2 if config.residual_torque > 0 else 1,), dtype=np.float32)
        """The agent's action: FES share (and the residual torque when enabled)."""

    # --- model ------------------------------------------------------------------------------
    def set_model(self, model: KneePlant) -> None:
        """Use ``model`` (a :class:`KneePlant`) for the outer law, the muscle and the observers."""
        self.model = model
        self.K_m = float(model.K_m)
        p = model.p
        self._p = p
        self._J = 1.0 / p[ALPHA]
        self._rhs = make_knee_rhs(NUMPY, model.form)
        self._gain_fn = knee_gain_kernel(model.form, "numpy")
        self.observer = MuscleObserver(p[T_A], p[T_F], p[T_R], p[MU_MIN], fatigue_on=p[FATIGUE_ON])
        self._decay = self.observer.activation_decay(self.dt, self.config.observer_substeps)

    def natural_torque(self, theta: np.ndarray, theta_dot: np.ndarray) -> np.ndarray:
        """Model torque without actuators, gravity plus passive (N m): ``J theta_ddot(u = 0)``."""
        zero = np.zeros_like(theta)
        _, thdd, _, _ = self._rhs(theta, theta_dot, zero, zero + 1.0, zero, zero, zero, self._p)
        return thdd * self._J

    def fes_gain(self, theta: np.ndarray, theta_dot: np.ndarray) -> np.ndarray:
        """Model ``psi_l psi_v`` (N m per unit ``a mu``) at the measured angle and rate."""
        phi = self.model.knee_angle(theta)
        return self._gain_fn(phi, -theta_dot, self._p[M0:M0 + 6])

    def observer_step(self, a: np.ndarray, mu: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Activation (2.6) and fatigue (3.6) after one control step under stimulation ``u``."""
        return self.observer.advance(a, mu, u, self.dt, self.config.observer_substeps)

    # --- spaces -----------------------------------------------------------------------------
    @property
    def observation_names(self) -> tuple[str, ...]:
        """Names of the augmented observation entries, in order."""
        return tuple(self.description.observation_names) + EXTRA_OBS

    def observation_space(self, env_space: spaces.Box) -> spaces.Box:
        """``env_space`` extended by :data:`EXTRA_OBS`."""
        low = np.concatenate([env_space.low, [0.0, -np.inf, 0.0]]).astype(np.float32)
        high = np.concatenate([env_space.high, [1.0, np.inf, np.inf]]).astype(np.float32)
        return spaces.Box(low, high, dtype=np.float32)

    # --- episode ----------------------------------------------------------------------------
    def start(self, obs: np.ndarray, info: Mapping[str, Any], indices: np.ndarray | None = None) -> np.ndarray:
        """Begin episodes at ``indices`` (default all) from the reset's ``(obs, info)``.

        ``obs`` and ``info`` cover the whole batch; rows outside ``indices`` are left alone.
        Returns the augmented observations of the whole batch.
        """
        idx = np.arange(self.num_envs) if indices is None else np.asarray(indices)
        self.a_hat[idx] = 0.0
        self.mu_hat[idx] = self.config.initial_fatigue_estimate
        self.error_integral[idx] = 0.0
        self._measure(info, idx, integrate=False)
        return self.observation(obs)

    def update(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """Advance the observers with the applied stimulation and measure; augmented obs."""
        u = _as_array(info["stimulation"], self.num_envs)
        self.a_hat, self.mu_hat = self.observer_step(self.a_hat, self.mu_hat, u)
        self._measure(info, np.arange(self.num_envs))
        return self.observation(obs)

    def _measure(self, info: Mapping[str, Any], idx: np.ndarray, integrate: bool = True) -> None:
        n = self.num_envs
        th = _as_array(info["angle"], n)[idx]
        thd = _as_array(info["angular_velocity"], n)[idx]
        r = _as_array(info["reference"], n)[idx]
        rd = _as_array(info["reference_dot"], n)[idx]
        rdd = _as_array(info["reference_ddot"], n)[idx]
        e, ed = r - th, rd - thd
        cfg = self.config
        kp, kd, ki = cfg.gains
        scale = self._J if cfg.outer_law == "feedback_linearization" else 1.0  # N m per unit gain term
        if integrate and ki > 0:
            bound = cfg.integral_limit / (scale * ki)
            self.error_integral[idx] = np.clip(self.error_integral[idx] + e * self.dt, -bound, bound)
        integral = ki * self.error_integral[idx]
        if cfg.outer_law == "feedback_linearization":  # eq. (5.14), linear u_2
            tau = -self.natural_torque(th, thd) + self._J * (rdd + kd * ed + kp * e + integral)
        else:
            tau = -self.natural_torque(r, np.zeros_like(r)) + kp * e + kd * ed + integral
        self.tau_outer[idx] = tau
        self.gain[idx] = self.fes_gain(th, thd)

    def observation(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` (batch, n) followed by ``mu_hat``, demand and FES capacity (normalized)."""
        s = self.torque_scale
        extra = np.stack([self.mu_hat, self.tau_outer / s, self.gain * self.mu_hat / s], axis=1)
        return np.concatenate([np.asarray(obs, dtype=np.float64).reshape(self.num_envs, -1), extra],
                              axis=1).astype(np.float32)

    # --- allocation -------------------------------------------------------------------------
    def command(self, action: Any) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Env actions ``(num_envs, 2)`` in [-1, 1] for agent actions ``(num_envs, 1 or 2)``.

        Returns the normalized ``[stimulation, motor]`` actions and the allocation diagnostics
        (arrays): ``fes_share``, ``torque_demand`` (outer law + residual), ``residual_torque``,
        ``fes_torque_requested``, ``fes_torque_expected``, ``motor_torque_command``,
        ``torque_delivered`` (expected FES + motor) and ``allocation_limit``.
        """
        A = checked_action(action, self.num_envs, self.action_space.shape[0])
        cfg = self.config
        share = 0.5 * (A[:, 0] + 1.0)
        residual = A[:, 1] * cfg.residual_torque if A.shape[1] > 1 else np.zeros(self.num_envs)
        tau = self.tau_outer + residual
        fes_req = share * tau
        # Two passes: the second sizes the activation for the fatigue predicted at the step's end.
        mu_end = self.mu_hat
        for _ in range(2):
            capacity = self.gain * mu_end
            able = capacity > _MIN_CAPACITY
            a_req = np.where(able, fes_req / np.where(able, capacity, 1.0), 0.0)
            if cfg.lag_compensation == "invert":
                u_raw = (a_req - self._decay * self.a_hat) / (1.0 - self._decay)
            else:
                u_raw = a_req
            u = np.clip(u_raw, 0.0, 1.0)
            a_next, mu_next = self.observer_step(self.a_hat, self.mu_hat, u)
            mu_end = mu_next
        stim_limited = (u_raw > 1.0) | (~able & (fes_req > 0.0))
        fes_exp = self.gain * a_next * mu_next
        i_raw = (tau - fes_exp) / self.K_m
        motor_limited = np.abs(i_raw) > self.i_max
        i = np.clip(i_raw, -self.i_max, self.i_max)
        limit = np.where(stim_limited & motor_limited, f"{LIMIT_STIM}+{LIMIT_MOTOR}",
                         np.where(stim_limited, LIMIT_STIM, np.where(motor_limited, LIMIT_MOTOR, ""))).astype(object)
        env_action = np.stack([2.0 * u - 1.0, np.clip(i / self.i_max, -1.0, 1.0)], axis=1)
        diag = {
            "fes_share": share,
            "torque_demand": tau,
            "residual_torque": residual,
            "fes_torque_requested": fes_req,
            "fes_torque_expected": fes_exp,
            "motor_torque_command": self.K_m * i,
            "torque_delivered": fes_exp + self.K_m * i,
            "allocation_limit": limit,
        }
        return env_action, diag


class AllocationWrapper(AllocationWrapperBase):
    """Allocation mode for one ``fes_gym/KneeHybrid-v0`` env (see the module docstring).

    ``info`` of ``step`` gains the allocation diagnostics of :meth:`TorqueAllocator.command`
    (scalars; ``allocation_limit`` a string), and every ``info`` gains the observers'
    ``fatigue_estimate`` and ``activation_estimate`` after the step.
    """

    allocator_class = TorqueAllocator
    config_class = AllocationConfig

    def _add_estimates(self, info: dict) -> None:
        info["fatigue_estimate"] = float(self.allocator.mu_hat[0])
        info["activation_estimate"] = float(self.allocator.a_hat[0])


KNEE_ALLOCATION = AllocationKind(AllocationConfig, TorqueAllocator, AllocationWrapper)
"""The knee's allocation mode (its registry record's ``allocator``)."""
