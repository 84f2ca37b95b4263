"""Motorized recumbent FES cycle: the plant of one rider on a coupled or split crank.

Seed 001 (Cousin 2019), ch. 2, in the concrete form of ``shared/spec/cycle.md`` (sections cited as
"spec sec."). :class:`CyclePlant` holds one rider's parameter vector and evaluates the dynamics of
:mod:`fes_gym.plants.cycle_dynamics` (vector layouts: :mod:`fes_gym.plants.cycle_layout`; both
re-exported here) on numpy values and casadi symbols.

Stimulation (spec sec. 7, 8): the plant's muscle input is the pulse width (us) that *reaches* the
muscle, i.e. already gated and delayed. The env gates the commanded pulse width with the regions
``sigma_m(q + t_lead q_dot)`` (:meth:`CyclePlant.gate`) and delays it by the electromechanical
delay ``t_emd`` (:class:`DelayLine`). Regions are ``T_m > eps_m`` with ``eps_m = region_fraction *
max_q T_m``, computed for the rider's geometry at construction (seed 001 eq. 2-4, line 373).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from ..subjects import Subject, SubjectLike, load_subject
from .cycle_dynamics import CycleModel, cycle_model, cycle_step_kernel, make_cycle_model, make_cycle_rk4
from .cycle_layout import (
    A0,
    A0_SPLIT,
    B_C,
    B_E,
    B_H,
    B_K,
    C_V,
    DEFAULT_REGION_FRACTION,
    DEFAULT_T_LEAD,
    EPS,
    F_V_MAX,
    FATIGUE_ON,
    G_OPT,
    G_W,
    GRAV,
    GRAVITY,
    H_OPT,
    H_W,
    I_S,
    I_T,
    INPUT_NAMES,
    INPUT_UNITS,
    J_C,
    K_P,
    KAPPA_H,
    L_C,
    L_S,
    L_T,
    M_S,
    M_T,
    MU0,
    MU0_SPLIT,
    MU_MIN,
    MUSCLES,
    N_MUSCLES,
    N_PARAMS,
    N_U,
    N_U_SPLIT,
    N_X,
    N_X_SPLIT,
    P_EL_MEAN,
    PARAM_NAMES,
    PD0,
    PDT,
    PI,
    PSI,
    PW_LIMIT,
    Q_OPT,
    Q_W,
    R_S,
    R_T,
    SPLIT_INPUT_NAMES,
    SPLIT_INPUT_UNITS,
    SPLIT_STATE_NAMES,
    SPLIT_STATE_UNITS,
    STATE_NAMES,
    STATE_UNITS,
    T_ACT,
    T_DEACT,
    T_F,
    T_LEAD,
    T_R,
    TAU_MAX,
    X_C,
    Y_C,
)
from .kernel_cache import HoldsKernels

__all__ = [
    "A0", "A0_SPLIT", "B_C", "B_E", "B_H", "B_K", "C_V", "DEFAULT_REGION_FRACTION", "DEFAULT_T_LEAD", "EPS",
    "F_V_MAX", "FATIGUE_ON", "G_OPT", "G_W", "GRAV", "GRAVITY", "H_OPT", "H_W", "I_S", "I_T", "INPUT_NAMES",
    "INPUT_UNITS", "J_C", "K_P", "KAPPA_H", "L_C", "L_S", "L_T", "M_S", "M_T", "MU0", "MU0_SPLIT", "MU_MIN",
    "MUSCLES", "N_MUSCLES", "N_PARAMS", "N_U", "N_U_SPLIT", "N_X", "N_X_SPLIT", "P_EL_MEAN", "PARAM_NAMES", "PD0",
    "PDT", "PI", "PSI", "PW_LIMIT", "Q_OPT", "Q_W", "R_S", "R_T", "SPLIT_INPUT_NAMES", "SPLIT_INPUT_UNITS",
    "SPLIT_STATE_NAMES", "SPLIT_STATE_UNITS", "STATE_NAMES", "STATE_UNITS", "T_ACT", "T_DEACT", "T_F", "T_LEAD",
    "T_R", "TAU_MAX", "X_C", "Y_C",
    "CycleModel", "CyclePlant", "DelayLine", "cycle_model", "cycle_parameter_vector", "cycle_step_kernel",
    "make_cycle_model", "make_cycle_rk4",
]

_GRID = 3600  # crank samples per revolution for means, maxima and bounds (0.1 deg)


def cycle_parameter_vector(subject: Subject, fatigue: bool = True, t_lead: float = DEFAULT_T_LEAD,
                           region_fraction: float = DEFAULT_REGION_FRACTION) -> np.ndarray:
    """Pack a cycle subject into the plant's parameter vector ``p`` (layout :data:`PARAM_NAMES`).

    Two entries are derived from the rider's geometry here (spec sec. 6.2 and 8): the cycle mean
    of the raw elastic crank torque of one leg (``p_el_mean``, removed so the elastic part does no
    net work per revolution) and the region thresholds ``eps_m = region_fraction * max_q T_m``.
    """
    if subject.plant != "cycle":
        raise ValueError(f"subject {subject.id!r} is for plant {subject.plant!r}, not 'cycle'")
    if not (math.isfinite(t_lead) and t_lead >= 0.0):
        raise ValueError(f"t_lead must be a finite lead time >= 0 s, got {t_lead!r}")
    if not (isinstance(region_fraction, (int, float)) and 0.0 < region_fraction <= 1.0):
        raise ValueError(f"region_fraction must be in (0, 1] (eps_m in (0, max T_m], seed 001 "
                         f"eq. 2-4), got {region_fraction!r}")
    v = subject.values
    strength = (v["tau_max_Q"], v["tau_max_H"], v["tau_max_G"])
    left = v["strength_L"]
    p = np.array([
        v["l_t"], v["l_s"], v["l_c"], v["x_c"], v["y_c"], v["psi"],
        v["m_t"], v["r_t"], v["I_t"], v["m_s"], v["r_s"], v["I_s"], GRAVITY,
        v["J_c"], v["b_c"], v["b_e"],
        v["b_h"], v["b_k"], 1.0, 0.0,  # k_P = 1 and no mean removal while measuring the raw mean
        v["kappa_H"], v["c_v"], v["f_v_max"],
        v["theta_opt_Q"], v["width_Q"], v["theta_opt_H"], v["width_H"], v["theta_opt_G"], v["width_G"],
        v["T_act"], v["T_deact"], v["T_f"], v["T_r"], v["mu_min"], 1.0 if fatigue else 0.0, float(t_lead),
        *strength, *(left * s for s in strength),
        *(v["pd0"],) * 6, *(v["pdt"],) * 6, *(0.0,) * 6,
    ], dtype=np.float64)
    model = cycle_model("numpy")
    theta = np.linspace(0.0, 2.0 * PI, _GRID, endpoint=False)
    # periodic trapezoid rule = sample mean: spectrally accurate for the smooth periodic integrand
    p[P_EL_MEAN] = float(np.mean(model.leg(theta, p)[7]))
    p[K_P] = v["k_P"]
    T = np.array(model.transfer(theta, p))
    p[EPS:EPS + 6] = region_fraction * np.concatenate([T.max(axis=1), T.max(axis=1)])
    return p


@dataclass
class CyclePlant(HoldsKernels):
    """The FES cycle for one rider: dynamics, crank terms, regions, power meter, casadi views.

    A model-based controller builds its own ``CyclePlant`` (possibly of another rider) so that
    plant-model mismatch is explicit.

    Args:
        subject: a registered id (``"cousin2019/AB"``, ``"cousin2019/SCI"``), a path, a mapping or
            a :class:`~fes_gym.subjects.Subject` with ``plant: cycle``.
        split: the split-crank cycle of seed 001 ch. 5 (spec sec. 11) instead of the coupled one.
        fatigue: integrate the fatigue states (``False`` holds each ``mu`` at its initial value).
        t_lead: stimulation phase advance (s): regions are evaluated at ``q + t_lead q_dot``.
        region_fraction: ``eps_m / max_q T_m`` of the stimulation regions (spec sec. 8).
        pw_max: pulse-width limit applied by :meth:`gate` (us), at most the stimulator's 500 us.
    """

    subject: SubjectLike
    split: bool = False
    fatigue: bool = True
    t_lead: float = DEFAULT_T_LEAD
    region_fraction: float = DEFAULT_REGION_FRACTION
    pw_max: float = PW_LIMIT

    def __post_init__(self) -> None:
        self.subject = load_subject(self.subject)
        if not (isinstance(self.pw_max, (int, float)) and 0.0 < self.pw_max <= PW_LIMIT):
            raise ValueError(f"pw_max must be in (0, {PW_LIMIT:g}] us, got {self.pw_max!r}")
        self.p = cycle_parameter_vector(self.subject, self.fatigue, self.t_lead, self.region_fraction)
        self._p_tuple = tuple(float(v) for v in self.p)
        self.state_names: tuple[str, ...]
        self.state_units: tuple[str, ...]
        self.input_names: tuple[str, ...]
        self.input_units: tuple[str, ...]
        if self.split:
            self.state_names, self.state_units = SPLIT_STATE_NAMES, SPLIT_STATE_UNITS
            self.input_names, self.input_units = SPLIT_INPUT_NAMES, SPLIT_INPUT_UNITS
        else:
            self.state_names, self.state_units = STATE_NAMES, STATE_UNITS
            self.input_names, self.input_units = INPUT_NAMES, INPUT_UNITS
        self.n_x, self.n_u = len(self.state_names), len(self.input_names)
        self.a0, self.mu0 = (A0_SPLIT, MU0_SPLIT) if self.split else (A0, MU0)
        self._math = cycle_model("math", self.split)
        self._np = cycle_model("numpy", self.split)

    # --- conveniences -----------------------------------------------------------------------
    @property
    def emd(self) -> float:
        """Electromechanical delay ``t_emd`` (s) that the env's :class:`DelayLine` applies."""
        assert isinstance(self.subject, Subject)  # loaded by __post_init__
        return float(self.subject["t_emd"])

    @property
    def thresholds(self) -> np.ndarray:
        """Region thresholds ``eps_m`` (order :data:`MUSCLES`)."""
        return self.p[EPS:EPS + 6].copy()

    def initial_state(self, q: float = 0.0, q_dot: float = 0.0, q_L: float | None = None,
                      q_dot_L: float | None = None) -> np.ndarray:
        """Rested rider (``a = 0``, ``mu = 1``) at crank angle ``q``; split: ``q_L = q + pi``
        and the same rate unless given."""
        x = np.zeros(self.n_x)
        x[0], x[1] = q, q_dot
        if self.split:
            x[2] = q + PI if q_L is None else q_L
            x[3] = q_dot if q_dot_L is None else q_dot_L
        x[self.mu0:] = 1.0
        return x

    def _tau(self, tau_d: Any) -> Any:
        if self.split:
            tau = np.broadcast_to(np.asarray(tau_d, dtype=float), (2,))
            return (float(tau[0]), float(tau[1]))
        return float(tau_d)

    # --- evaluation -------------------------------------------------------------------------
    def rhs(self, x: Any, u: Any, tau_d: Any = 0.0) -> np.ndarray:
        """``x_dot = f(x, u)`` on numpy values (Python floats internally)."""
        x, u = [float(v) for v in x], [float(v) for v in u]
        return np.array(self._math.rhs(x, u, self._tau(tau_d), self._p_tuple))

    def step(self, x: Any, u: Any, dt: float, substeps: int = 1, tau_d: Any = 0.0) -> np.ndarray:
        """Advance ``x`` by ``dt`` with RK4 over ``substeps`` and the inputs held."""
        kernel = cycle_step_kernel(self.split, "math")
        out = kernel([float(v) for v in x], [float(v) for v in u], self._tau(tau_d), self._p_tuple,
                     dt / substeps, int(substeps))
        return np.array(out)

    def power_meter(self, x: Any, u: Any, tau_d: Any = 0.0) -> Any:
        """Crank-spider torque of the legs (N m, spec sec. 9); split: array ``[tau_R, tau_L]``.

        Rider power is ``power_meter * q_dot`` (per side when split)."""
        x, u = [float(v) for v in x], [float(v) for v in u]
        out = self._math.power_meter(x, u, self._tau(tau_d), self._p_tuple)
        return np.array(out) if self.split else float(out)

    def rider_power(self, x: Any, u: Any, tau_d: Any = 0.0) -> Any:
        """Power the legs deliver to the crank (W): power-meter torque times cadence."""
        tau = self.power_meter(x, u, tau_d)
        if self.split:
            return tau * np.array([x[1], x[3]], dtype=float)
        return tau * float(x[1])

    def muscle_torques(self, x: Any) -> np.ndarray:
        """Crank torques ``T_m tau_m`` of the six groups in state ``x`` (N m, order :data:`MUSCLES`);
        ``x`` may be a batch of shape ``(n_x, N)``."""
        out = self._np.muscle_torques(np.asarray(x, dtype=float), self.p)
        return np.array(np.broadcast_arrays(*out), dtype=float)

    def inverse_dynamics(self, x: Any, q_ddot: Any = 0.0, tau_d: Any = 0.0) -> Any:
        """Motor torque ``b_e i`` (N m) that gives crank acceleration ``q_ddot`` in state ``x``.

        (2-1) solved for ``tau_e``: ``M q_ddot + V q_dot + G + P + b_c q_dot - sum_m T_m tau_m -
        tau_d``. Split: per side (``J_c/2``, ``b_c/2``), ``q_ddot`` and ``tau_d`` per side too.
        Divide by ``b_e`` for the current."""
        x = np.asarray(x, dtype=float)
        mus = self.muscle_torques(x)
        if self.split:
            q, qd = np.stack([x[0], x[2]]), np.stack([x[1], x[3]])
            qdd = np.broadcast_to(np.asarray(q_ddot, dtype=float), (2,))
            tau = np.broadcast_to(np.asarray(tau_d, dtype=float), (2,))
            qdd, tau = qdd.reshape((2,) + (1,) * (q.ndim - 1)), tau.reshape((2,) + (1,) * (q.ndim - 1))
            t = self.crank_terms(q, qd)
            b_c = 0.5 * self.p[B_C]
            tau_mus = np.stack([mus[:3].sum(axis=0), mus[3:].sum(axis=0)])
        else:
            q, qd, qdd, tau = x[0], x[1], np.asarray(q_ddot, dtype=float), np.asarray(tau_d, dtype=float)
            t = self.crank_terms(q, qd)
            b_c = self.p[B_C]
            tau_mus = mus.sum(axis=0)
        return t["M"] * qdd + t["V"] * qd + t["G"] + t["P"] + b_c * qd - tau_mus - tau

    # --- kinematics and crank terms (numpy, batched over q) ---------------------------------
    def leg_kinematics(self, theta: Any) -> dict[str, np.ndarray]:
        """One leg at leg crank angle ``theta`` (rad; right ``q``, left ``q + pi``)."""
        out = self._np.leg(np.asarray(theta, dtype=float), self.p)
        names = ("knee_flexion", "hip_flexion", "dknee_dq", "dhip_dq", "inertia", "dinertia_dq",
                 "gravity", "passive_elastic", "damping", "potential")
        return {n: np.asarray(v, dtype=float) for n, v in zip(names, out)}

    def transfer_ratios(self, q: Any) -> np.ndarray:
        """``T_m`` of the six groups at crank angle ``q``, shape ``(6, *q.shape)``.

        Coupled: the left leg is at ``q + pi``; split: ``q`` is ``[q_R, q_L]`` (leading axis 2)."""
        q = np.asarray(q, dtype=float)
        qR, qL = (q[0], q[1]) if self.split else (q, q + PI)
        return np.array([*self._np.transfer(qR, self.p), *self._np.transfer(qL, self.p)], dtype=float)

    def crank_terms(self, q: Any, q_dot: Any = 0.0) -> dict[str, np.ndarray]:
        """``M, M', V, G, P`` of (2-1) (with ``V = M' q_dot / 2``), numpy over a batch.

        Coupled: arrays shaped like ``q``. Split: ``q``, ``q_dot`` are ``[q_R, q_L]``-stacked and
        each term has a leading axis of 2 (sides R, L)."""
        q, qd = np.asarray(q, dtype=float), np.asarray(q_dot, dtype=float)
        if self.split:
            qd = np.broadcast_to(qd, q.shape)
            t = self._np.crank_terms(q[0], qd[0], q[1], qd[1], self.p)
            M, dM, G, P = (np.array([t[i], t[i + 4]], dtype=float) for i in range(4))
        else:
            M, dM, G, P = (np.asarray(v, dtype=float) for v in self._np.crank_terms(q, qd, self.p))
        shape = np.broadcast_shapes(np.shape(M), np.shape(qd))
        M, dM, G, P = (np.broadcast_to(v, shape) for v in (M, dM, G, P))
        return {"M": M, "dM": dM, "V": 0.5 * dM * qd, "G": G, "P": P}

    def potential_energy(self, q: Any) -> np.ndarray:
        """Gravitational potential of the legs relative to the hip height (J); split: per side."""
        q = np.asarray(q, dtype=float)
        if self.split:
            return np.array([self._np.leg(q[0], self.p)[9], self._np.leg(q[1], self.p)[9]], dtype=float)
        return np.asarray(self._np.leg(q, self.p)[9] + self._np.leg(q + PI, self.p)[9], dtype=float)

    def property_bounds(self) -> dict[str, float]:
        """Constants of Properties 2.1-2.4 (seed 001 lines 301-315) over a revolution.

        ``c_m <= M <= c_M``, ``|V| <= c_V |q_dot|``, ``|G| <= c_G``, ``|P| <= c_P1 + c_P2
        |q_dot|`` (per side when split: the larger side)."""
        q = np.linspace(0.0, 2.0 * PI, _GRID, endpoint=False)
        if self.split:
            q = np.stack([q, q])
        t0, t1 = self.crank_terms(q, 0.0), self.crank_terms(q, 1.0)
        return {"c_m": float(t0["M"].min()), "c_M": float(t0["M"].max()),
                "c_V": float(0.5 * np.abs(t0["dM"]).max()), "c_G": float(np.abs(t0["G"]).max()),
                "c_P1": float(np.abs(t0["P"]).max()), "c_P2": float(np.abs(t1["P"] - t0["P"]).max())}

    # --- stimulation ------------------------------------------------------------------------
    def stimulation_mask(self, q: Any, q_dot: Any = 0.0, q_L: Any = None, q_dot_L: Any = None) -> np.ndarray:
        """``sigma_m(q + t_lead q_dot)``, shape ``(6, ...)`` (seed 001 eq. 2-7, line 760).

        Split: ``q``, ``q_dot`` are the right side's and ``q_L``, ``q_dot_L`` the left's."""
        q, qd = np.asarray(q, dtype=float), np.asarray(q_dot, dtype=float)
        if self.split:
            if q_L is None:
                raise ValueError("split crank: stimulation_mask needs q_L (and q_dot_L)")
            qL = np.asarray(q_L, dtype=float)
            qdL = qd if q_dot_L is None else np.asarray(q_dot_L, dtype=float)
            s = self._np.sigma(q, qd, qL, qdL, self.p)
        else:
            s = self._np.sigma(q, qd, self.p)
        return np.array(np.broadcast_arrays(*s), dtype=float)

    def gate(self, x: Any, pw: Any) -> np.ndarray:
        """Pulse widths that leave the stimulator: ``sigma_m(q_stim) clip(pw_m, 0, pw_max)``.

        ``x`` is a state (or a batch, shape ``(n_x, N)``), ``pw`` the commanded pulse widths
        (6 or ``(6, N)``, us). The result still has to pass the delay line before the plant."""
        x = np.asarray(x, dtype=float)
        if self.split:
            mask = self.stimulation_mask(x[0], x[1], x[2], x[3])
        else:
            mask = self.stimulation_mask(x[0], x[1])
        return mask * np.clip(np.asarray(pw, dtype=float), 0.0, self.pw_max)

    def regions(self, step_deg: float = 0.01) -> dict[str, list[tuple[float, float]]]:
        """Stimulation regions without lead: muscle -> ``[(on, off), ...]`` in crank degrees.

        Intervals may wrap through 360 (``on > off``). For the coupled crank the left-leg regions
        are in the (right) crank angle ``q``; for the split crank each in its own side's angle."""
        q = np.arange(0.0, 360.0, step_deg)
        qr = np.radians(q)
        T = self.transfer_ratios(np.stack([qr, qr]) if self.split else qr)
        out: dict[str, list[tuple[float, float]]] = {}
        for m, (row, eps) in enumerate(zip(T, self.thresholds)):
            on = row > eps
            rises = np.flatnonzero(on & ~np.roll(on, 1))
            falls = np.flatnonzero(~on & np.roll(on, 1))
            pairs = []
            for r in rises:
                f = falls[falls > r]
                f = f[0] if f.size else falls[0]
                pairs.append((float(q[r]), float(q[f])))
            out[MUSCLES[m]] = pairs
        return out

    # --- casadi -----------------------------------------------------------------------------
    def _casadi_p(self, p: Any) -> Any:
        return ca.DM(self.p) if p is None else p

    def casadi_rhs(self, x: Any, u: Any, tau_d: Any = 0.0, p: Any = None) -> Any:
        """``f(x, u)`` as a casadi column for symbolic ``x`` and ``u``.

        ``tau_d`` is a scalar (coupled) or a 2-vector (split); ``p`` defaults to this plant's
        numeric parameters (pass a symbol of length ``N_PARAMS`` to differentiate with respect to
        parameters; ``p_el_mean`` and ``eps_m`` are then inputs, not functions of the geometry)."""
        if self.split and not isinstance(tau_d, (ca.SX, ca.MX, ca.DM)):
            tau_d = ca.DM(np.broadcast_to(np.asarray(tau_d, float), (2,)))
        model = cycle_model("casadi", self.split)
        return ca.vertcat(*model.rhs(x, u, tau_d, self._casadi_p(p)))

    def casadi_function(self) -> ca.Function:
        """``f(x[n_x], u[n_u], tau_d[1 or 2], p[N_PARAMS]) -> x_dot[n_x]`` as a casadi ``Function``."""
        x, u = ca.SX.sym("x", self.n_x), ca.SX.sym("u", self.n_u)
        tau_d, p = ca.SX.sym("tau_d", 2 if self.split else 1), ca.SX.sym("p", N_PARAMS)
        f = self.casadi_rhs(x, u, tau_d if self.split else tau_d[0], p)
        return ca.Function("cycle_rhs", [x, u, tau_d, p], [f], ["x", "u", "tau_d", "p"], ["x_dot"])

    def casadi_step(self, dt: float, substeps: int = 1) -> ca.Function:
        """The RK4 step of :meth:`step` as ``F(x, u, tau_d, p) -> x_next`` (for multiple shooting)."""
        x, u = ca.SX.sym("x", self.n_x), ca.SX.sym("u", self.n_u)
        tau_d, p = ca.SX.sym("tau_d", 2 if self.split else 1), ca.SX.sym("p", N_PARAMS)
        step = cycle_step_kernel(self.split, "casadi")
        out = step(x, u, tau_d if self.split else tau_d[0], p, dt / substeps, int(substeps))
        return ca.Function("cycle_step", [x, u, tau_d, p], [ca.vertcat(*out)],
                           ["x", "u", "tau_d", "p"], ["x_next"])

    def casadi_crank_terms(self) -> ca.Function:
        """``(q, q_dot, p) -> (M, dM, G, P, T[6])`` of the coupled crank (``V = dM q_dot / 2``);
        split: ``q``, ``q_dot`` are 2-vectors and ``M, dM, G, P`` 2-vectors (sides R, L)."""
        m = 2 if self.split else 1
        q, qd, p = ca.SX.sym("q", m), ca.SX.sym("q_dot", m), ca.SX.sym("p", N_PARAMS)
        model = cycle_model("casadi", self.split)
        if self.split:
            t = model.crank_terms(q[0], qd[0], q[1], qd[1], p)
            terms = [ca.vertcat(t[i], t[i + 4]) for i in range(4)]
            T = [*model.transfer(q[0], p), *model.transfer(q[1], p)]
        else:
            terms = list(model.crank_terms(q, qd, p))
            T = [*model.transfer(q, p), *model.transfer(q + PI, p)]
        return ca.Function("cycle_crank_terms", [q, qd, p], [*terms, ca.vertcat(*T)],
                           ["q", "q_dot", "p"], ["M", "dM", "G", "P", "T"])

    def linearize(self, x: Any, u: Any, tau_d: Any = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Jacobians ``A = df/dx`` and ``B = df/du`` at ``(x, u)`` via casadi AD.

        The activation time constant switches at ``r_m = a_m`` and ``f_V`` has kinks (spec sec. 7);
        at those points the Jacobian is one-sided."""
        xs, us = ca.SX.sym("x", self.n_x), ca.SX.sym("u", self.n_u)
        f = self.casadi_rhs(xs, us, tau_d)
        jac = ca.Function("cycle_jacobians", [xs, us], [ca.jacobian(f, xs), ca.jacobian(f, us)])
        A, B = jac(np.asarray(x, float), np.asarray(u, float))
        return np.array(A), np.array(B)


class DelayLine:
    """Fixed delay of a batched signal: what was pushed ``steps`` calls ago comes out.

    Models the electromechanical delay ``t_emd`` between the pulse width that leaves the stimulator
    and the one that recruits the muscle (spec sec. 7, 10). A numpy ring buffer of shape
    ``(steps, *shape)``; ``steps = 0`` passes the signal through.

    Args:
        steps: delay in calls of :meth:`push` (>= 0).
        shape: shape of one sample, e.g. ``(6,)`` or ``(6, N)`` for a batch of N envs.
        fill: value the line starts (and :meth:`reset`) with.
    """

    def __init__(self, steps: int, shape: tuple[int, ...] | int = (N_MUSCLES,), fill: float = 0.0) -> None:
        if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 0:
            raise ValueError(f"steps must be an int >= 0, got {steps!r}")
        self.steps = int(steps)
        self.shape = (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)
        self.fill = float(fill)
        self._buf = np.full((self.steps, *self.shape), self.fill)
        self._i = 0

    @classmethod
    def from_time(cls, delay: float, dt: float, shape: tuple[int, ...] | int = (N_MUSCLES,),
                  fill: float = 0.0) -> DelayLine:
        """A line of ``delay / dt`` steps; ``delay`` must be a whole number of ``dt``."""
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be > 0 s, got {dt!r}")
        if not (math.isfinite(delay) and delay >= 0):
            raise ValueError(f"delay must be >= 0 s, got {delay!r}")
        n = round(delay / dt)
        if abs(n * dt - delay) > 1e-9 * max(1.0, delay):
            raise ValueError(f"delay = {delay!r} s is not a whole number of steps dt = {dt!r} s")
        return cls(int(n), shape, fill)

    def push(self, value: Any) -> np.ndarray:
        """Insert ``value`` (broadcast to ``shape``) and return the sample from ``steps`` ago."""
        value = np.broadcast_to(np.asarray(value, dtype=float), self.shape)
        if self.steps == 0:
            return value.copy()
        out = self._buf[self._i].copy()
        self._buf[self._i] = value
        self._i = (self._i + 1) % self.steps
        return out

    def reset(self, index: Any = None, fill: float | None = None) -> None:
        """Refill the whole line, or only ``index`` along the last axis (some envs of a batch)."""
        value = self.fill if fill is None else float(fill)
        if index is None:
            self._buf[...] = value
            self._i = 0
        else:
            self._buf[..., index] = value
