"""Allocation mode for the FES cycle: a cadence loop demands a crank torque, the agent picks the FES share.

The cycling counterpart of :mod:`agents.allocation` (``shared/design.md``, "Allocation as a
wrapper") on ``fes_gym/Cycle-v0`` (seed 001, Cousin 2019, ch. 2-3; ``shared/spec/cycle.md``). The
agent does not pedal the crank: a cadence loop computes the crank torque ``tau_d`` that FES and
motor together should apply, and the agent only says which fraction ``s`` of it the muscles should
produce. :class:`CycleTorqueAllocator` turns ``(s, tau_d)`` into six pulse widths and a motor
current through the controller's *model* and *estimated* muscle states; it is the one object used
by the training wrapper (:class:`CycleAllocationWrapper`, the SB3 adapter :mod:`agents.vec_env`),
by :class:`agents.policy.TrainedPolicy` and by the fixed-share baseline :class:`FixedShareAllocation`
(share 0: a motor-only cadence PI).

Cadence loop (``cadence_law``), ``e = q_dot_d - q_dot`` (rad/s) with its integral ``E`` (clamped so
that the integral term stays within ``+-integral_limit`` N m, anti-windup):

* ``"pi"``: ``tau_d = kp e + ki E`` (N m s/rad, N m/rad; default 15, 90). These are Controller
  A/C's motor gains of seed 001 sec. 3.3.2 written as a PI: ``k1 e2`` with ``e2 = e1_dot + alpha e1``
  (3-2) and ``e1 = q_d - q`` gives ``kp = k1 = 15``, ``ki = k1 alpha = 90`` for ``alpha = 6``
  (``baselines/cadence_power.py`` found the stiff ``k1 = 15`` necessary on the simulated rider).
* ``"inverse_dynamics"`` (default): (2-1) solved for the actuator torque with the model's ``M, V,
  G, P, b_c`` (muscle torques left out, they are what the split supplies):
  ``tau_d = M(q) v + V(q, q_dot) q_dot + G(q) + P(q, q_dot) + b_c q_dot`` with
  ``v = q_ddot_d + kp e + ki E`` (gains in 1/s and 1/s^2; default 20, 100). Its feedforward
  carries the legs' gravity and inertia ripple, so the FES part of the demand is mostly
  feedforward, and a share of 1 tracks the cadence where the PI law, with the EMD and activation
  lag in its FES path, does not (``LEARNED.md``).

Split of ``tau_d`` for FES shares ``s_m`` (one share for all muscles, or one per group Q/H/G,
``shares``). Everything comes from the model and the observers, never from the plant's hidden
states:

1. Observers (per muscle) integrate the model's EMD, recruitment, activation and fatigue
   (spec sec. 7, 12; eq. 3.6) from the *applied* pulse widths ``info["pulse_width"]`` (emitted by
   the stimulator after the regions): a delay line of ``round(t_emd / dt)`` steps, Ding 2007
   recruitment ``r = 1 - exp(-(pw - pd0) / pdt)``, ``a_dot = (r - a) / T`` with
   ``T = T_act`` if ``r > a`` else ``T_deact``, ``mu_dot = (mu_min - mu) a / T_f + (1 - mu)(1 - a) / T_r``
   (RK4, zero-order hold). Start: ``a_hat = 0``, ``mu_hat = initial_fatigue_estimate``.
2. Muscle gains ``g_m(q, q_dot) = T_m tau_max,m f_L,m f_V(T_m q_dot)``: crank torque per unit
   ``a mu`` (spec sec. 4, 7; the model's ``muscle_torques`` at ``a = mu = 1``).
3. Command. A pulse width sent now reaches the muscle ``t_emd`` later, so the command is sized at
   the predicted crank state ``(q + q_dot t_lead', q_dot)`` (``lead_time`` ``t_lead'``, default
   the model's ``t_emd``; the stimulator gates with ``q + 0.1 q_dot``, seed 001 line 760, for the
   same reason). The muscles that the stimulator lets through now (``stimulation_region`` and
   ``fes_enabled`` of the info) share the FES part of the positive demand at equal effort:
   ``a_req,m = s_m max(tau_d, 0) / C`` with ``C = sum_active max(g_m, 0) mu_hat_m``, so with one share
   the requested FES torque is ``s max(tau_d, 0)``. Muscles cannot brake and KDZ angles have no
   active muscle: the motor supplies those. ``pw_m = pd0 - pdt ln(1 - a_req,m)`` (the steady-state
   inverse of the recruitment; ``a_req = 0`` gives ``pw = 0``), at most ``pw_max,m``.
4. Motor. The pulse widths reaching the muscles in this step are known (the delay line), so the
   observers predict the FES torque of the step, ``tau_fes = sum_m g_m(q, q_dot) a_hat'_m mu_hat'_m``
   (end-of-step estimates, gains at the measured state, negative where a muscle is still active
   past its region), and the motor takes the rest: ``i = (tau_d - tau_fes) / b_e``, clipped to
   ``+-i_max``. So expected FES torque + motor torque = demand whenever the motor is not at its
   limit, and the motor absorbs the activation transients, the EMD and the KDZ.

``allocation_limit`` names what kept the split from being delivered: ``"stimulation_max"`` (an
active muscle's request exceeds its pulse-width limit: less FES torque than the share asked for
arrives ``t_emd`` later, the motor then supplies the rest if it can), ``"motor_current_max"`` (the
demand is not delivered in this step), both joined by ``"+"``, or ``""``.

Model. ``model_subject=None`` (default) uses a model of each episode's rider (the subject id in
``info["subject"]``), as the evaluation harness gives a model-based controller a model of the
plant's rider unless told otherwise; a value fixes the model's rider (mismatch studies). A model
passed to the allocator (the harness's, :meth:`CycleTorqueAllocator.set_model`) replaces both.

Observation in allocation mode (float32): the env's measured observation followed by

| entry | meaning |
|---|---|
| ``fatigue_estimate_<m>`` (6) | ``mu_hat_m``, order RQ, RH, RG, LQ, LH, LG |
| ``torque_demand`` | ``tau_d / torque_scale`` |
| ``fes_capacity`` | ``C / torque_scale`` at the predicted state: the most FES torque the muscles now let through could give |

with ``torque_scale = b_e i_max`` (the motor's torque range; ``b_e`` of the env's rider, or the
spec's 0.93 N m/A for riders drawn per episode) unless configured.

Action in allocation mode: ``Box(-1, 1, (1,))`` (``shares="single"``) or ``(3,)``
(``shares="per_group"``: Q, H, G, both legs alike), share ``s = (a + 1) / 2``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
from gymnasium import spaces

from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.estimation import DelayLine, MuscleObserver
from fes_gym.physiology import NUMPY, ding_inverse, ding_recruitment
from fes_gym.plants.cycle import (
    B_C,
    B_E,
    FATIGUE_ON,
    MU_MIN,
    MUSCLES,
    N_PARAMS,
    PD0,
    PDT,
    T_ACT,
    T_DEACT,
    T_F,
    T_R,
    CyclePlant,
    cycle_model,
)
from fes_gym.subjects import load_subject
from fes_gym.validation import check_choice, check_int, check_number

from .allocation_base import (
    LIMIT_MOTOR,
    LIMIT_STIM,
    AllocationConfigBase,
    AllocationKind,
    AllocationWrapperBase,
    FixedShareBase,
    check_measured,
    checked_action,
)

CADENCE_LAWS = ("pi", "inverse_dynamics")
SHARE_MODES = ("single", "per_group")
GROUPS = ("Q", "H", "G")
GROUP_OF_MUSCLE = np.array([GROUPS.index(m[1]) for m in MUSCLES])  # RQ, RH, RG, LQ, LH, LG -> Q, H, G
DEFAULT_GAINS = {"pi": (15.0, 90.0), "inverse_dynamics": (20.0, 100.0)}
EXTRA_OBS = (*(f"fatigue_estimate_{m}" for m in MUSCLES), "torque_demand", "fes_capacity")
NOMINAL_B_E = 0.93  # N m/A at the crank (spec sec. 9), for the torque scale of riders drawn per episode
_MIN_CAPACITY = 1e-6  # N m: below this the active muscles cannot carry a share
_N = len(MUSCLES)


@dataclass
class CycleAllocationConfig(AllocationConfigBase):
    """Settings of cycling allocation mode (see the module docstring).

    Attributes:
        cadence_law: ``"pi"`` or ``"inverse_dynamics"``.
        kp, ki: gains; ``None`` takes the law's default (PI: 15 N m s/rad, 90 N m/rad; inverse
            dynamics: 20 1/s, 100 1/s^2).
        integral_limit: bound of the integral term's torque (N m).
        shares: ``"single"`` (one FES share) or ``"per_group"`` (Q, H, G).
        model_subject: rider of the controller's model; ``None``: each episode's rider.
        lead_time: prediction horizon of the command (s); ``None``: the model's ``t_emd``.
        initial_fatigue_estimate: ``mu_hat`` at the start of an episode.
        torque_scale: torque normalization of the observation (N m); ``None``: ``b_e i_max``.
        observer_substeps: RK4 substeps of the observers per control step.
    """

    cadence_law: str = "inverse_dynamics"
    kp: float | None = None
    ki: float | None = None
    integral_limit: float = 20.0
    shares: str = "single"
    model_subject: Any = None
    lead_time: float | None = None
    initial_fatigue_estimate: float = 1.0
    torque_scale: float | None = None
    observer_substeps: int = 1

    def __post_init__(self) -> None:
        check_choice(self.cadence_law, "allocation.cadence_law", CADENCE_LAWS)
        for name, default in zip(("kp", "ki"), DEFAULT_GAINS[self.cadence_law]):
            if getattr(self, name) is None:
                setattr(self, name, default)
        for name in ("kp", "ki", "integral_limit"):
            setattr(self, name, check_number(getattr(self, name), f"allocation.{name}", 0.0, 1e4))
        check_choice(self.shares, "allocation.shares", SHARE_MODES)
        if self.lead_time is not None:
            check_number(self.lead_time, "allocation.lead_time (or None)", 0.0, 1.0, unit="s")
        if self.torque_scale is not None:
            check_number(self.torque_scale, "allocation.torque_scale (or None)", 0.0, low_open=True)
        check_number(self.initial_fatigue_estimate, "allocation.initial_fatigue_estimate", 0.0, 1.0, low_open=True)
        check_int(self.observer_substeps, "allocation.observer_substeps", 1, 100)
        if self.model_subject is not None:
            try:
                subject = load_subject(self.model_subject)
            except ValueError as exc:
                raise ConfigError(f"allocation.model_subject: {exc}") from exc
            if subject.plant != "cycle":
                raise ConfigError(f"allocation.model_subject: {subject.id!r} is a {subject.plant!r} subject; "
                                  "the cycle needs plant 'cycle' (e.g. 'cousin2019/AB')")

    @property
    def gains(self) -> tuple[float, float]:
        """``(kp, ki)``; ``__post_init__`` has replaced a ``None`` by the law's default."""
        assert self.kp is not None and self.ki is not None
        return self.kp, self.ki

    @property
    def n_shares(self) -> int:
        """Entries of the agent's action."""
        return 1 if self.shares == "single" else len(GROUPS)



@cache
def _gain_kernel(backend: str) -> Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], None]:
    """``kernel(Q (2, N), QD (N,), P_rows (N, N_PARAMS), out (2 * 6 + 4, N))``.

    Rows of ``out``: the muscle gains ``g_m`` at crank angle ``Q[0]`` and at ``Q[1]`` (both with
    cadence ``QD``), then ``M, M', G, P`` of the coupled crank at ``(Q[0], QD)``.
    """
    if backend == "numba":
        from fes_gym.plants._jit import njit

        model = cycle_model("numba")
        torques, terms = model.muscle_torques, model.crank_terms

        def compiled_kernel(Q: np.ndarray, QD: np.ndarray, P_rows: np.ndarray, out: np.ndarray) -> None:
            x = np.ones(14)
            for j in range(QD.shape[0]):
                p = P_rows[j]
                x[1] = QD[j]
                for h in range(2):
                    x[0] = Q[h, j]
                    g = torques(x, p)
                    for m in range(6):
                        out[6 * h + m, j] = g[m]
                t = terms(Q[0, j], QD[j], p)
                for i in range(4):
                    out[12 + i, j] = t[i]

        return njit(compiled_kernel)

    model = cycle_model("numpy")

    def kernel(Q: np.ndarray, QD: np.ndarray, P_rows: np.ndarray, out: np.ndarray) -> None:
        P = P_rows.T
        x = np.ones((14, QD.shape[0]))
        x[1] = QD
        for h in range(2):
            x[0] = Q[h]
            out[6 * h:6 * h + 6] = np.broadcast_arrays(*model.muscle_torques(x, P))
        out[12:16] = np.broadcast_arrays(*model.crank_terms(Q[0], QD, P))

    return kernel


def _default_backend() -> str:
    try:
        import numba  # noqa: F401
    except ImportError:
        return "numpy"
    return "numba"


def _as_rows(values: Any, n: int) -> np.ndarray:
    """A scalar key of a single env's info or a vector env's ``(N,)`` info -> ``(N,)`` float."""
    return np.broadcast_to(np.asarray(values, dtype=np.float64), (n,)).copy()


def _as_muscles(values: Any, n: int) -> np.ndarray:
    """A per-muscle key, ``(6,)`` (single env) or ``(N, 6)`` (vector env) -> ``(6, N)``."""
    return np.asarray(values).reshape(n, _N).T


class CycleTorqueAllocator:
    """Cadence loop + observers + FES/motor split for a batch of ``num_envs`` cycling episodes.

    Same lifecycle as :class:`agents.allocation.TorqueAllocator`: :meth:`start` with the reset's
    ``(obs, info)``, then per env step :meth:`command` (agent action -> env action) and
    :meth:`update` with the step's ``(obs, info)``. ``info`` is a single env's dict or a vector
    env's dict of arrays; only measured keys are read (``crank_angle``, ``cadence``,
    ``cadence_reference``, ``cadence_reference_dot``, ``stimulation_region``, ``fes_enabled``,
    ``pulse_width``, ``subject``), never ``activation`` or ``fatigue``.

    Args:
        config: allocation settings.
        description: the env's :class:`fes_gym.envs.EnvDescription` (dt, actuators, ``K_m = b_e``).
        num_envs: batch size.
        model: the controller's :class:`~fes_gym.plants.cycle.CyclePlant` for every sub-env
            (replaces ``config.model_subject`` and the per-episode models).
        backend: ``"numba"`` or ``"numpy"`` for the model evaluations (default: numba if present).
    """

    def __init__(self, config: CycleAllocationConfig, description: EnvDescription, num_envs: int = 1,
                 model: CyclePlant | None = None, backend: str | None = None) -> None:
        n_motors = sum(a.kind == "motor" for a in description.actuators)
        if n_motors != 1:
            raise ConfigError(f"cycling allocation mode needs the one crank motor of fes_gym/Cycle-v0; "
                              f"{description.env_id} has {n_motors} (the split crank needs a loop and a motor "
                              "per side; use direct mode there)")
        check_measured(description)
        self.config = config
        self.description = description
        self.num_envs = n = int(num_envs)
        self.dt = float(description.dt)
        stim = [a for a in description.actuators if a.kind == "stimulation"]
        motor = [a for a in description.actuators if a.kind == "motor"]
        if len(stim) != _N or len(motor) != 1:
            raise ConfigError(f"cycling allocation needs {_N} stimulation channels and one motor, "
                              f"got {len(stim)} and {len(motor)}")
        self.pw_max = np.array([a.high for a in stim], dtype=float)[:, None]
        self.i_max = float(motor[0].high)
        # The scale is the device's (not the model's), so the observation is the same whatever model;
        # an env with per-episode riders has no K_m before its first reset: the spec's b_e then.
        self.torque_scale = float(config.torque_scale or (description.K_m or NOMINAL_B_E) * self.i_max)
        self._kernel = _gain_kernel(backend or _default_backend())
        self.action_space = spaces.Box(-1.0, 1.0, (config.n_shares,), dtype=np.float32)
        """The agent's action: the FES share(s)."""
        self._models: dict[str, CyclePlant] = {}
        self._inertia_cache: dict[int, tuple[CyclePlant, float]] = {}
        self._fixed_model = model is not None or config.model_subject is not None
        self.P_rows = np.zeros((n, N_PARAMS))
        # per-row model values (set by set_model; ones until then keep the arithmetic finite)
        self._pd0, self._pdt, self._r_max = np.ones((_N, n)), np.ones((_N, n)), np.ones((_N, n))
        (self._T_act, self._T_deact, self._T_f, self._T_r, self._mu_min, self._fatigue_on, self._b_e, self._b_c,
         self._lead, self._inertia_max) = (np.ones(n) for _ in range(10))
        self.models: list[CyclePlant | None] = [None] * n
        """The model of each sub-env's current episode."""
        self.delay_steps: int | None = None
        self.a_hat, self.mu_hat = np.zeros((_N, n)), np.ones((_N, n))
        self.error_integral = np.zeros(n)
        self.tau_demand = np.zeros(n)
        self._terms = np.zeros((16, n))
        self._region = np.zeros((_N, n), dtype=bool)
        self._fes_on = np.zeros(n, dtype=bool)
        self.delay = DelayLine(0, (_N, n))
        """The pulse widths in transit to the muscles (the electromechanical delay)."""
        self.observer = MuscleObserver(self._T_act, self._T_f, self._T_r, self._mu_min, T_deact=self._T_deact,
                                       fatigue_on=self._fatigue_on)
        self._cache: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        if self._fixed_model:
            self.set_model(model if model is not None else CyclePlant(config.model_subject))

    # --- model ------------------------------------------------------------------------------
    def set_model(self, model: CyclePlant, indices: Any = None) -> None:
        """Use ``model`` (a coupled :class:`CyclePlant`) for the sub-envs ``indices`` (default all)."""
        if not isinstance(model, CyclePlant) or model.split:
            raise ConfigError(f"cycling allocation needs a coupled-crank CyclePlant model, got {model!r}")
        idx = np.arange(self.num_envs) if indices is None else np.atleast_1d(np.asarray(indices))
        steps = int(round(model.emd / self.dt))
        if self.delay_steps is None:
            self.delay_steps = steps
            self.delay = DelayLine(steps, (_N, self.num_envs))
        elif steps != self.delay_steps:
            raise ConfigError(f"all models of a batch must share one electromechanical delay ({self.delay_steps} "
                              f"steps); {load_subject(model.subject).id!r} has {steps}")
        for j in idx:
            self.models[j] = model
        p = model.p
        self.P_rows[idx] = p
        for name, value in (("_pd0", p[PD0:PD0 + _N, None]), ("_pdt", p[PDT:PDT + _N, None]),
                            ("_T_act", p[T_ACT]), ("_T_deact", p[T_DEACT]), ("_T_f", p[T_F]), ("_T_r", p[T_R]),
                            ("_mu_min", p[MU_MIN]), ("_fatigue_on", p[FATIGUE_ON]), ("_b_e", p[B_E]),
                            ("_b_c", p[B_C]), ("_lead", self._lead_of(model)), ("_inertia_max", self._inertia_of(model))):
            getattr(self, name)[..., idx] = value
        self._r_max[:, idx] = ding_recruitment(self.pw_max, self._pd0[:, idx], self._pdt[:, idx], NUMPY)

    def _lead_of(self, model: CyclePlant) -> float:
        return model.emd if self.config.lead_time is None else float(self.config.lead_time)

    def _inertia_of(self, model: CyclePlant) -> float:
        """Scale of the inverse-dynamics integral clamp: the largest crank inertia over a revolution."""
        if self.config.cadence_law != "inverse_dynamics":
            return 1.0
        key = id(model)
        if key not in self._inertia_cache:
            self._inertia_cache[key] = (model, model.property_bounds()["c_M"])
        return self._inertia_cache[key][1]

    def _episode_model(self, subject_id: str) -> CyclePlant:
        if subject_id not in self._models:
            try:
                self._models[subject_id] = CyclePlant(subject_id)
            except ValueError as exc:
                raise ConfigError(f"allocation.model_subject is None (a model of each episode's rider), but rider "
                                  f"{subject_id!r} cannot be loaded by id: {exc}; set allocation.model_subject") from exc
        return self._models[subject_id]

    def observer_step(self, a: np.ndarray, mu: np.ndarray, pw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Activation and fatigue estimates ``(6, N)`` after one step with pulse widths ``pw`` at the muscles."""
        r = ding_recruitment(pw, self._pd0, self._pdt, NUMPY)
        return self.observer.advance(a, mu, r, self.dt, self.config.observer_substeps)

    # --- spaces -----------------------------------------------------------------------------
    @property
    def observation_names(self) -> tuple[str, ...]:
        """Names of the augmented observation entries, in order."""
        return tuple(self.description.observation_names) + EXTRA_OBS

    def observation_space(self, env_space: spaces.Box) -> spaces.Box:
        """``env_space`` extended by :data:`EXTRA_OBS`."""
        low = np.concatenate([env_space.low, np.zeros(_N), [-np.inf, 0.0]]).astype(np.float32)
        high = np.concatenate([env_space.high, np.ones(_N), [np.inf, np.inf]]).astype(np.float32)
        return spaces.Box(low, high, dtype=np.float32)

    # --- episode ----------------------------------------------------------------------------
    def start(self, obs: np.ndarray, info: Mapping[str, Any], indices: Any = None) -> np.ndarray:
        """Begin episodes at ``indices`` (default all) from the reset's ``(obs, info)``.

        ``obs`` and ``info`` cover the whole batch; rows outside ``indices`` are left alone.
        Returns the augmented observations of the whole batch.
        """
        n = self.num_envs
        idx = np.arange(n) if indices is None else np.atleast_1d(np.asarray(indices))
        if not self._fixed_model:
            ids = np.broadcast_to(np.asarray(info["subject"], dtype=object), (n,))
            for j in idx:
                model = self._episode_model(str(ids[j]))
                if self.models[j] is not model:
                    self.set_model(model, [j])
        self.a_hat[:, idx] = 0.0
        self.mu_hat[:, idx] = self.config.initial_fatigue_estimate
        self.error_integral[idx] = 0.0
        self.delay.clear(idx)
        self._cache = None
        self._measure(info, idx, integrate=False)
        return self.observation(obs)

    def update(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """Advance the observers with the applied pulse widths and measure; augmented obs."""
        n = self.num_envs
        applied = _as_muscles(info["pulse_width"], n).astype(np.float64)
        arriving = self.delay.arriving(applied)
        cache = self._cache
        if cache is not None and np.array_equal(cache[0], arriving):
            self.a_hat, self.mu_hat = cache[1], cache[2]
        else:
            self.a_hat, self.mu_hat = self.observer_step(self.a_hat, self.mu_hat, arriving)
        self._cache = None
        self.delay.push(applied)
        self._measure(info, np.arange(n))
        return self.observation(obs)

    def _measure(self, info: Mapping[str, Any], idx: np.ndarray, integrate: bool = True) -> None:
        n, cfg = self.num_envs, self.config
        kp, ki = cfg.gains
        q = _as_rows(info["crank_angle"], n)[idx]
        qd = _as_rows(info["cadence"], n)[idx]
        qd_ref = _as_rows(info["cadence_reference"], n)[idx]
        e = qd_ref - qd
        if integrate and ki > 0:
            bound = cfg.integral_limit / (ki * self._inertia_max[idx])
            self.error_integral[idx] = np.clip(self.error_integral[idx] + e * self.dt, -bound, bound)
        Q = np.stack([q, q + qd * self._lead[idx]])
        out = np.empty((16, len(idx)))
        self._kernel(Q, qd, np.ascontiguousarray(self.P_rows[idx]), out)
        self._terms[:, idx] = out
        feedback = kp * e + ki * self.error_integral[idx]
        if cfg.cadence_law == "pi":
            tau = feedback
        else:  # (2-1) solved for the actuator torque, muscles left out
            M, dM, G, P = out[12:16]
            qdd_ref = _as_rows(info["cadence_reference_dot"], n)[idx]
            tau = M * (qdd_ref + feedback) + 0.5 * dM * qd * qd + G + P + self._b_c[idx] * qd
        self.tau_demand[idx] = tau
        self._region[:, idx] = _as_muscles(info["stimulation_region"], n)[:, idx].astype(bool)
        self._fes_on[idx] = np.broadcast_to(np.asarray(info["fes_enabled"], dtype=bool), (n,))[idx]

    def fes_capacity(self) -> np.ndarray:
        """``C = sum_active max(g_m, 0) mu_hat_m`` at the predicted state (N m), ``(N,)``."""
        return self._capacities().sum(axis=0)

    def _capacities(self) -> np.ndarray:
        active = self._region & self._fes_on
        return np.where(active, np.maximum(self._terms[6:12], 0.0) * self.mu_hat, 0.0)

    def observation(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` (batch, n) followed by ``mu_hat``, the demand and the FES capacity (normalized)."""
        s = self.torque_scale
        extra = np.concatenate([self.mu_hat, self.tau_demand[None] / s, self.fes_capacity()[None] / s]).T
        return np.concatenate([np.asarray(obs, dtype=np.float64).reshape(self.num_envs, -1), extra],
                              axis=1).astype(np.float32)

    # --- allocation -------------------------------------------------------------------------
    def command(self, action: Any) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Env actions ``(num_envs, 7)`` in [-1, 1] for agent actions ``(num_envs, 1 or 3)``.

        Returns the normalized ``[pw_1..pw_6, motor]`` actions and the allocation diagnostics
        (arrays over the batch): ``fes_share`` (mean of the shares), ``torque_demand``,
        ``fes_torque_requested`` (what the command asks of the muscles, delivered ``t_emd``
        later), ``fes_torque_expected`` (the observers' FES torque of this step),
        ``motor_torque_command``, ``torque_delivered`` (expected FES + motor) and
        ``allocation_limit``.
        """
        n = self.num_envs
        A = checked_action(action, n, self.action_space.shape[0])
        share = 0.5 * (A + 1.0)
        s_m = share.T if A.shape[1] == 1 else share[:, GROUP_OF_MUSCLE].T  # (1 or 6, N)
        tau = self.tau_demand
        cap = self._capacities()
        total = cap.sum(axis=0)
        able = total > _MIN_CAPACITY
        push = np.where(able, np.maximum(tau, 0.0) / np.where(able, total, 1.0), 0.0)
        a_req = np.where(cap > 0.0, s_m * push, 0.0)
        stim_limited = np.any(a_req > self._r_max, axis=0)
        pw = np.minimum(ding_inverse(np.minimum(a_req, self._r_max), self._pd0, self._pdt), self.pw_max)
        # FES torque of this step: the pulse widths now reaching the muscles are already known
        arriving = self.delay.arriving(np.where(self._region & self._fes_on, pw, 0.0))
        a_next, mu_next = self.observer_step(self.a_hat, self.mu_hat, arriving)
        self._cache = (arriving, a_next, mu_next)
        fes_exp = np.sum(self._terms[0:6] * a_next * mu_next, axis=0)
        i_raw = (tau - fes_exp) / self._b_e
        motor_limited = np.abs(i_raw) > self.i_max
        i = np.clip(i_raw, -self.i_max, self.i_max)
        limit = np.where(stim_limited & motor_limited, f"{LIMIT_STIM}+{LIMIT_MOTOR}",
                         np.where(stim_limited, LIMIT_STIM, np.where(motor_limited, LIMIT_MOTOR, ""))).astype(object)
        env_action = np.concatenate([(2.0 * pw / self.pw_max - 1.0).T, (i / self.i_max)[:, None]], axis=1)
        diag = {
            "fes_share": share.mean(axis=1),
            "torque_demand": tau.copy(),
            "fes_torque_requested": np.sum(cap * a_req, axis=0),
            "fes_torque_expected": fes_exp,
            "motor_torque_command": self._b_e * i,
            "torque_delivered": fes_exp + self._b_e * i,
            "allocation_limit": limit,
        }
        return np.clip(env_action, -1.0, 1.0), diag


class CycleAllocationWrapper(AllocationWrapperBase):
    """Allocation mode for one ``fes_gym/Cycle-v0`` env (see the module docstring).

    ``info`` of ``step`` gains the diagnostics of :meth:`CycleTorqueAllocator.command` (scalars;
    ``allocation_limit`` a string), and every ``info`` gains the observers' ``fatigue_estimate``
    and ``activation_estimate`` (6 each) after the step.
    """

    allocator_class = CycleTorqueAllocator
    config_class = CycleAllocationConfig

    def _add_estimates(self, info: dict) -> None:
        info["fatigue_estimate"] = self.allocator.mu_hat[:, 0].copy()
        info["activation_estimate"] = self.allocator.a_hat[:, 0].copy()


CYCLE_ALLOCATION = AllocationKind(CycleAllocationConfig, CycleTorqueAllocator, CycleAllocationWrapper)
"""The cycle's allocation mode (its registry record's ``allocator``)."""


class FixedShareAllocation(FixedShareBase):
    """The cycling allocation with a constant FES share: a baseline beside the learned allocation.

    ``share=0`` never stimulates: the cadence loop drives the crank with the motor alone (a
    motor-only PI, or inverse-dynamics cadence control). ``share`` is one value in [0, 1] or,
    with ``shares: per_group`` in ``allocation``, three (Q, H, G).

    Args:
        share: FES share(s).
        allocation: :class:`CycleAllocationConfig` keys.
    """

    name = "fixed_share_allocation"
    plants = ("cycle",)
    motors = (1,)
    allocator_class = CycleTorqueAllocator

    def __init__(self, share: Any = 0.0, allocation: Mapping[str, Any] | None = None) -> None:
        self.config = CycleAllocationConfig.from_mapping(allocation)
        s = np.atleast_1d(np.asarray(share, dtype=float))
        if s.shape != (self.config.n_shares,) or not np.all((s >= 0.0) & (s <= 1.0)):
            raise ConfigError(f"share must be {self.config.n_shares} value(s) in [0, 1] for shares="
                              f"{self.config.shares!r}, got {share!r}")
        self.share = s
        self._limits = {}

