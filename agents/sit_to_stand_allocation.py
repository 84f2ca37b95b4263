"""Allocation mode for the sit-to-stand: ``nnilc_mpc``'s top level demands the knee torques, the agent
picks each leg's FES share.

The sit-to-stand counterpart of :mod:`agents.allocation` (``shared/design.md``, "Allocation as a
wrapper") on ``fes_gym/SitToStand-v0`` (seed 002 ch. 5, ``shared/spec/sit_to_stand.md``). The agent
replaces the fatigue-weighted MPC allocation of :class:`baselines.nnilc_mpc.NNILCMPC` (eqs.
5.20-5.22) and nothing else: the top level is ``nnilc_mpc``'s own (the NN iterative learning
controller of :class:`baselines.rnnilsc.RNNILSC` with ``nnilc_mpc``'s defaults, built by
:class:`StsTopLevel`, a :class:`~baselines.nnilc_mpc.NNILCMPC` whose knee allocation only records
the demand), so per leg it demands a knee torque ``tau_k`` (N m, flexion positive) and drives the
hip motor itself (the MPC allocates only the knee; the hip has motors only).
:class:`StsTorqueAllocator` turns the agent's shares into stimulation and knee-motor commands; it is
the one object used by the training wrapper (:class:`StsAllocationWrapper`, the SB3 adapter
:mod:`agents.vec_env`) and :class:`agents.policy.TrainedPolicy`.

Split of one leg's knee demand for the FES share ``s`` (as :class:`~baselines.nnilc_mpc.NNILCMPC`
does with its optimal share, all from the controller's model and estimates, never from the
plant's hidden states):

1. The quadriceps only extend: the FES part is ``s U`` of the extension demand ``U = max(-tau_k,
   0)``; a flexion demand goes to the motor alone.
2. ``psi = psi_l psi_v`` of the model's quadriceps (``quadratic_capped``, ``c0..c4``) at the
   measured knee flexion and rate (N m per unit ``a mu``), the FES capacity ``C = psi mu_hat``.
3. Stimulation ``u_F = s U / C`` (the steady-state inverse of ``tau_F = psi a mu``; the MPC tracks
   the same activation target over its horizon), at most 1 (eq. 5.22); 0 where ``C`` is below
   1e-6 N m. The activation lag (``T_a``) is not inverted: a deadbeat inverse over one 10 ms step
   would ask ~20 times the target.
4. The motor takes the rest of the demand with the FES torque of the *current* activation estimate,
   ``tau_M = tau_k + psi a_hat mu_hat`` (nnilc_mpc's rule), clipped to ``+-knee_tau_max``; so FES
   torque + motor torque = demand whenever the motor is not at its limit (``iota + varsigma = 1``,
   eq. 5.19), and the motor absorbs the activation transient.
5. Where that motor command exceeds ``knee_tau_max`` in extension, the excess is requested from the
   quadriceps on top of ``s U`` (``nnilc_mpc`` does not do this): a small share then cannot make the
   knee give way while the muscle still has capacity, so the agent's choice is the split, not
   whether the demand is met.

Observers (per leg; nnilc_mpc's): activation ``a' = u + (a - u) exp(-dt / T_a)`` (exact under the
held stimulation) and fatigue (eq. 5.25) at the step's mean activation, from the *applied*
stimulation ``info["stimulation"]``; at a trial boundary the env's rest between trials (activations
0, ``mu`` recovering for ``rest_s`` without stimulation). Start: ``a_hat = 0``, ``mu_hat =
initial_fatigue_estimate`` (1: assumed rested).

``allocation_limit`` names what kept the split from being delivered on either leg:
``"stimulation_max"`` (the share needs more than full stimulation, or the muscle has no capacity at
this angle), ``"motor_current_max"`` (a knee motor command beyond ``knee_tau_max``), both joined
by ``"+"``, or ``""``.

Model. The controller's model (the top level's rigid-body twin, the quadriceps gain and the
observers' time constants) is, with ``model_subject = None`` (default), each episode's own subject,
as ``nnilc_mpc`` takes it from the env description: the adapter (:mod:`agents.vec_env`) and the
wrapper pass each sub-env's subject through :meth:`StsTorqueAllocator.use_subjects`, a single env's
description names it otherwise. A subject id fixes the model (mismatch studies); a model passed to
the allocator (the harness's :class:`~fes_gym.plants.sit_to_stand.SitToStandPlant`, a
:class:`~fes_gym.subjects.Subject` or an id) replaces both.

Observation in allocation mode (float32): the env's measured observation followed by

| entry | meaning |
|---|---|
| ``fatigue_estimate_L``, ``_R`` | ``mu_hat`` per leg |
| ``knee_torque_demand_L``, ``_R`` | ``tau_k / knee_tau_max`` (flexion positive) |
| ``fes_capacity_L``, ``_R`` | ``C / knee_tau_max``: the most FES torque at full activation |
| ``iteration`` | ``trial / (iterations - 1)``: 0 in the first trial of the protocol, 1 in the last |

(the trial phase is the env's own ``trial_phase``).

Action in allocation mode: ``Box(-1, 1, (2,))`` (``shares="per_leg"``: L, R) or ``(1,)``
(``shares="single"``: both legs), share ``s = (a + 1) / 2``.
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from baselines.nnilc_mpc import NNILCMPC
from baselines.rnnilsc import RNNILSC
from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.physiology import NUMPY, make_torque_functions, steady_fatigue
from fes_gym.subjects import Subject, load_subject
from fes_gym.validation import check_choice, check_keys, check_number

from .allocation_base import (
    LIMIT_MOTOR,
    LIMIT_STIM,
    AllocationConfigBase,
    AllocationKind,
    AllocationWrapperBase,
    check_measured,
    checked_action,
)

SHARE_MODES = ("per_leg", "single")
LEGS = ("L", "R")
EXTRA_OBS = ("fatigue_estimate_L", "fatigue_estimate_R", "knee_torque_demand_L", "knee_torque_demand_R",
             "fes_capacity_L", "fes_capacity_R", "iteration")
TOP_LEVEL_KEYS = tuple(p for p in inspect.signature(RNNILSC.__init__).parameters if p not in ("self", "iota"))
"""The top level's settings (:class:`~baselines.rnnilsc.RNNILSC`'s, without the fixed ratio)."""
_MIN_CAPACITY = 1e-6  # N m: below this the muscle cannot carry a share
_QUADRICEPS = make_torque_functions("quadratic_capped", NUMPY)


def _model_subject(value: Any, where: str) -> Subject:
    """A subject from an id, a :class:`~fes_gym.subjects.Subject` or a model with one (``SitToStandPlant``)."""
    try:
        subject = load_subject(getattr(value, "subject", value))
    except ValueError as exc:
        raise ConfigError(f"{where}: {exc}") from exc
    if subject.plant != "sit_to_stand":
        raise ConfigError(f"{where}: {subject.id!r} is a {subject.plant!r} subject; the sit-to-stand needs plant "
                          "'sit_to_stand' (e.g. 'molazadeh2020/S1')")
    return subject


@dataclass
class StsAllocationConfig(AllocationConfigBase):
    """Settings of sit-to-stand allocation mode (see the module docstring).

    Attributes:
        shares: ``"per_leg"`` (one FES share per leg) or ``"single"`` (both legs).
        model_subject: subject of the controller's model; ``None``: each episode's own subject.
        top_level: keyword arguments of the top level (:data:`TOP_LEVEL_KEYS`; ``nnilc_mpc``'s
            defaults otherwise, e.g. no forgetting and no Q-filter).
        initial_fatigue_estimate: ``mu_hat`` at the start of an episode.
    """

    shares: str = "per_leg"
    model_subject: Any = None
    top_level: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    initial_fatigue_estimate: float = 1.0

    def __post_init__(self) -> None:
        check_choice(self.shares, "allocation.shares", SHARE_MODES)
        if self.model_subject is not None:
            _model_subject(self.model_subject, "allocation.model_subject")
        self.top_level = check_keys(dict(self.top_level or {}), "allocation.top_level", TOP_LEVEL_KEYS)
        StsTopLevel(**self.top_level)  # its own checks name the bad field
        check_number(self.initial_fatigue_estimate, "allocation.initial_fatigue_estimate", 0.0, 1.0, low_open=True)

    @property
    def n_shares(self) -> int:
        """Entries of the agent's action."""
        return len(LEGS) if self.shares == "per_leg" else 1

    def to_dict(self) -> dict[str, Any]:
        d = super().to_dict()
        d["top_level"] = dict(self.top_level)
        return d


class StsTopLevel(NNILCMPC):
    """``nnilc_mpc``'s top level with its knee allocation left to the caller: :meth:`act` writes only
    the hip motors and leaves each leg's knee torque demand (N m, flexion positive) in
    :attr:`knee_demand`."""

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        self.knee_demand = np.zeros(len(LEGS))

    def _knee(self, leg: int, side: str, knee: float, iota: float, X: np.ndarray, s: float, phi: np.ndarray,
              dphi: np.ndarray, action: np.ndarray) -> None:
        self.knee_demand[leg] = knee


def _rows(info: Mapping[str, Any], key: str, n: int) -> np.ndarray:
    """A single env's entry (scalar or ``(k,)``) or a vector env's ``(N,)``/``(N, k)`` -> ``(N, k)`` float."""
    return np.asarray(info[key], dtype=np.float64).reshape(n, -1)


class StsTorqueAllocator:
    """``nnilc_mpc``'s top level + observers + FES/motor split per leg for a batch of sit-to-stand episodes.

    Same lifecycle as :class:`agents.allocation.TorqueAllocator`: :meth:`start` with the reset's
    ``(obs, info)``, then per env step :meth:`command` (agent action -> env action) and
    :meth:`update` with the step's ``(obs, info)``. Only measured keys of ``info`` are read
    (``angle``, ``angular_velocity``, ``reference``, ``trial``, ``trial_time``, ``stimulation``),
    never ``activation`` or ``fatigue``.

    Args:
        config: allocation settings.
        description: the env's :class:`fes_gym.envs.EnvDescription` (dt, actuators, task, hip ``K_m``).
        num_envs: batch size.
        model: the controller's model (a :class:`~fes_gym.plants.sit_to_stand.SitToStandPlant`, a
            :class:`~fes_gym.subjects.Subject` or an id), replacing ``config.model_subject``.
    """

    def __init__(self, config: StsAllocationConfig, description: EnvDescription, num_envs: int = 1,
                 model: Any | None = None) -> None:
        names = [a.name for a in description.actuators]
        needed = [f"{kind}_{leg}" for kind in ("stimulation", "knee_motor", "hip_motor") for leg in LEGS]
        if names != needed:
            raise ConfigError(f"sit-to-stand allocation mode needs quadriceps FES and knee and hip motors per leg "
                              f"(fes_gym/SitToStand-v0, actuation 'hybrid'); {description.env_id} has {names}")
        check_measured(description)
        self.config = config
        self.description = description
        self.num_envs = n = int(num_envs)
        self.dt = float(description.dt)
        self.tau_max = float(description.actuators[2].high)  # knee_tau_max (N m), the same for both legs
        self.iterations = int(description.task.iterations)
        self.rest_s = float(description.task.rest_s)
        fixed = model if model is not None else config.model_subject
        self.fixed_model = None if fixed is None else _model_subject(fixed, "allocation model")
        """The model of every episode, or ``None``: each episode's own subject."""
        self._next: dict[int, Subject] = {}
        self.models: list[Subject | None] = [None] * n
        """The model subject of each sub-env's current episode."""
        self._c = np.ones((n, 5))
        self._T_a, self._mu_min, self._T_f, self._T_r = np.ones((n, 1)), np.zeros((n, 1)), np.ones((n, 2)), np.ones((n, 2))
        self.top = [StsTopLevel(**config.top_level) for _ in range(n)]
        self.a_hat, self.mu_hat = np.zeros((n, 2)), np.ones((n, 2))
        self.knee_demand, self.gain = np.zeros((n, 2)), np.zeros((n, 2))
        self.trial = np.zeros(n, dtype=np.int64)
        self._env_action = np.zeros((n, len(names)))  # the top level's hip commands of the current step
        self.action_space = spaces.Box(-1.0, 1.0, (config.n_shares,), dtype=np.float32)
        """The agent's action: the FES share(s)."""

    # --- model ------------------------------------------------------------------------------
    def use_subjects(self, subjects: Sequence[Subject], indices: Sequence[int]) -> None:
        """The plant subjects of the episodes about to :meth:`start` at ``indices``: their models where
        ``model_subject`` is ``None`` (the SB3 adapter and the wrapper call this before :meth:`start`)."""
        for j, subject in zip(indices, subjects):
            self._next[int(j)] = subject

    def _set_model(self, j: int, subject: Subject) -> None:
        """Row ``j``'s quadriceps gain and observer constants from ``subject``."""
        self.models[j] = subject
        v = subject.values
        self._c[j] = (v["c0"], v["c1"], v["c2"], v["c3"], v["c4"])
        self._T_a[j], self._mu_min[j] = v["T_a"], v["mu_min"]
        self._T_f[j] = (v["T_f_L"], v["T_f_R"])
        self._T_r[j] = (v["T_r_L"], v["T_r_R"])

    def _episode_model(self, j: int) -> Subject:
        if self.fixed_model is not None:
            return self.fixed_model
        if j in self._next:
            return self._next.pop(j)
        if self.num_envs > 1 or self.description.subject is None:
            raise ConfigError("allocation.model_subject is None (each episode's subject), but no subject was given "
                              f"for sub-env {j} (use_subjects) and a batch's description names only one: set "
                              "allocation.model_subject or start episodes through the SB3 adapter")
        return self.description.subject

    def fatigue_after(self, t: float, mu: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Exact eq. 5.25 per leg after ``t`` s of constant activation ``a`` (``(N, 2)`` arrays)."""
        k = a / self._T_f + (1.0 - a) / self._T_r
        mu_inf = steady_fatigue(a, self._T_f, self._T_r, self._mu_min)
        return mu_inf + (mu - mu_inf) * np.exp(-k * t)

    # --- spaces -----------------------------------------------------------------------------
    @property
    def observation_names(self) -> tuple[str, ...]:
        """Names of the augmented observation entries, in order."""
        return tuple(self.description.observation_names) + EXTRA_OBS

    def observation_space(self, env_space: spaces.Box) -> spaces.Box:
        """``env_space`` extended by :data:`EXTRA_OBS`."""
        low = np.concatenate([env_space.low, [0.0, 0.0, -np.inf, -np.inf, 0.0, 0.0, 0.0]]).astype(np.float32)
        high = np.concatenate([env_space.high, [1.0, 1.0, np.inf, np.inf, np.inf, np.inf, 1.0]]).astype(np.float32)
        return spaces.Box(low, high, dtype=np.float32)

    # --- episode ----------------------------------------------------------------------------
    def start(self, obs: np.ndarray, info: Mapping[str, Any], indices: Any = None) -> np.ndarray:
        """Begin episodes at ``indices`` (default all) from the reset's ``(obs, info)``: a fresh top level
        (no iteration memory), rested observers. Returns the augmented observations of the whole batch."""
        n = self.num_envs
        idx = np.arange(n) if indices is None else np.atleast_1d(np.asarray(indices))
        for j in idx:
            model = self._episode_model(int(j))
            self._set_model(int(j), model)
            self.top[j].reset(dataclasses.replace(self.description, subject=model, K_m=model["hip_Km"]))
        self.a_hat[idx] = 0.0
        self.mu_hat[idx] = self.config.initial_fatigue_estimate
        self.trial[idx] = _rows(info, "trial", n)[idx, 0].astype(np.int64)
        self._measure(obs, info, idx)
        return self.observation(obs)

    def update(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """Advance the observers with the applied stimulation (and the rest where a trial began), run
        the top level; augmented obs."""
        n = self.num_envs
        u = _rows(info, "stimulation", n)
        a_next = u + (self.a_hat - u) * np.exp(-self.dt / self._T_a)
        self.mu_hat = self.fatigue_after(self.dt, self.mu_hat, 0.5 * (self.a_hat + a_next))
        self.a_hat = a_next
        trial = _rows(info, "trial", n)[:, 0].astype(np.int64)
        rested = trial != self.trial
        if rested.any():
            self.a_hat[rested] = 0.0
            self.mu_hat[rested] = self.fatigue_after(self.rest_s, self.mu_hat, np.zeros((n, 2)))[rested]
            self.trial = trial
        self._measure(obs, info, np.arange(n))
        return self.observation(obs)

    def _measure(self, obs: np.ndarray, info: Mapping[str, Any], idx: np.ndarray) -> None:
        n = self.num_envs
        O = np.asarray(obs, dtype=np.float64).reshape(n, -1)
        angle, rate = _rows(info, "angle", n), _rows(info, "angular_velocity", n)
        reference, trial_time = _rows(info, "reference", n), _rows(info, "trial_time", n)[:, 0]
        for j in idx:
            one = {"trial": int(self.trial[j]), "trial_time": float(trial_time[j]), "angle": angle[j],
                   "angular_velocity": rate[j], "reference": reference[j]}
            self._env_action[j] = self.top[j].act(O[j], one)
            self.knee_demand[j] = self.top[j].knee_demand
        self.gain[idx] = _QUADRICEPS.gain(angle[idx, 1], rate[idx, 1], self._c[idx].T)[:, None]

    def observation(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` (batch, n) followed by :data:`EXTRA_OBS`."""
        n, s = self.num_envs, self.tau_max
        iteration = self.trial / max(self.iterations - 1, 1)
        extra = np.concatenate([self.mu_hat, self.knee_demand / s, self.gain * self.mu_hat / s, iteration[:, None]],
                               axis=1)
        return np.concatenate([np.asarray(obs, dtype=np.float64).reshape(n, -1), extra], axis=1).astype(np.float32)

    # --- allocation -------------------------------------------------------------------------
    def command(self, action: Any) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Env actions ``(num_envs, 6)`` in [-1, 1] for agent actions ``(num_envs, 1 or 2)``.

        Returns the normalized ``[stimulation L, R, knee motor L, R, hip motor L, R]`` actions and the
        allocation diagnostics (arrays over the batch; torques summed over both legs, N m, flexion
        positive): ``fes_share`` (mean of the legs' shares), ``torque_demand`` (knee),
        ``fes_torque_requested`` (the extension asked of the quadriceps, ``s U`` plus the motor's excess),
        ``fes_torque_expected`` (``psi a_hat mu_hat``), ``motor_torque_command`` (knee),
        ``torque_delivered`` (knee motor minus expected FES) and ``allocation_limit``.
        """
        n = self.num_envs
        A = checked_action(action, n, self.action_space.shape[0])
        share = np.broadcast_to(0.5 * (A + 1.0), (n, 2))
        tau = self.knee_demand
        fes_exp = self.gain * self.a_hat * self.mu_hat
        motor_raw = tau + fes_exp
        # the extension the motor cannot give now is asked of the quadriceps too (step 5)
        fes_req = share * np.maximum(-tau, 0.0) + np.maximum(-motor_raw - self.tau_max, 0.0)
        capacity = self.gain * self.mu_hat
        able = capacity > _MIN_CAPACITY
        a_req = np.where(able, fes_req / np.where(able, capacity, 1.0), 0.0)
        u = np.minimum(a_req, 1.0)
        stim_limited = (a_req > 1.0) | (~able & (fes_req > 0.0))
        motor_limited = np.abs(motor_raw) > self.tau_max
        motor = np.clip(motor_raw, -self.tau_max, self.tau_max)
        stim_any, motor_any = stim_limited.any(axis=1), motor_limited.any(axis=1)
        limit = np.where(stim_any & motor_any, f"{LIMIT_STIM}+{LIMIT_MOTOR}",
                         np.where(stim_any, LIMIT_STIM, np.where(motor_any, LIMIT_MOTOR, ""))).astype(object)
        env_action = self._env_action.copy()
        env_action[:, 0:2] = 2.0 * u - 1.0
        env_action[:, 2:4] = motor / self.tau_max
        diag = {
            "fes_share": share.mean(axis=1),
            "torque_demand": tau.sum(axis=1),
            "fes_torque_requested": fes_req.sum(axis=1),
            "fes_torque_expected": fes_exp.sum(axis=1),
            "motor_torque_command": motor.sum(axis=1),
            "torque_delivered": (motor - fes_exp).sum(axis=1),
            "allocation_limit": limit,
        }
        return env_action, diag


class StsAllocationWrapper(AllocationWrapperBase):
    """Allocation mode for one ``fes_gym/SitToStand-v0`` env (see the module docstring).

    ``info`` of ``step`` gains the diagnostics of :meth:`StsTorqueAllocator.command` (scalars;
    ``allocation_limit`` a string), and every ``info`` gains the observers' ``fatigue_estimate``
    and ``activation_estimate`` (L, R) after the step.
    """

    allocator_class = StsTorqueAllocator
    config_class = StsAllocationConfig

    def _add_estimates(self, info: dict) -> None:
        info["fatigue_estimate"] = self.allocator.mu_hat[0].copy()
        info["activation_estimate"] = self.allocator.a_hat[0].copy()


STS_ALLOCATION = AllocationKind(StsAllocationConfig, StsTorqueAllocator, StsAllocationWrapper)
"""The sit-to-stand's allocation mode (its registry record's ``allocator``)."""
