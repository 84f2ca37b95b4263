"""Knee-extension rig: a shank driven by quadriceps FES and an optional knee motor.

Seed 000 (Kirsch 2016), ch. 4.1 eqs. (4.1)-(4.6) and ch. 6.1 eqs. (6.1)-(6.7), in the physically
consistent form of ``shared/spec/knee.md`` section 2::

    J theta_ddot = -m g l_c sin(theta + theta_eq) + tau_p(phi, phi_dot) + tau_fes + K_m i + tau_d
    tau_p   = d1 (phi - phi0) + d2 phi_dot + d3 exp(d4 phi) - d5 exp(d6 phi)        (2.2)
    tau_fes = max(psi_l(phi) psi_v(phi_dot), 0) a mu                                (2.3, 6.3)
    a_dot   = (u - a) / T_a                                                          (2.6)
    mu_dot  = (mu_min - mu) a / T_f + (1 - mu)(1 - a) / T_r                          (3.6, 6.6)

with ``alpha = 1/J`` and ``beta = m g l_c / J`` (Table 2.1) and ``phi = pi/2 - theta - theta_eq``.
(2.1) prints gravity with the wrong sign and (6.7) subtracts ``tau_p``; with ``tau_p`` defined on
``phi`` the sign above is the one that damps (``d2 phi_dot = -d2 theta_dot``) and resists hyper-
flexion and hyper-extension, as (4.6) has it.

Coordinates: ``theta`` is the shank angle of ch. 4-6 (``theta + theta_eq`` from vertical, rad),
positive towards extension; tasks ("40 deg") are stated in ``theta``.

State ``x = [theta (rad), theta_dot (rad/s), a (1), mu (1)]``; input ``u = [stimulation u in
[0, 1], motor current i (A)]``; exogenous torque ``tau_d`` (N m). The muscle form is structural
(``quadratic`` of ch. 2/4/6 or ``gaussian`` of ch. 5). The dynamics are one generic function
(:func:`knee_rhs`) evaluated on Python floats, numpy batches and casadi symbols.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from ..physiology import (
    CASADI,
    MATH,
    NUMPY,
    Ops,
    activation_rate,
    fatigue_rate,
    make_torque_functions,
    steady_fatigue,
)
from ..subjects import Subject, SubjectLike, load_subject
from .kernel_cache import HoldsKernels, kernel_factory

STATE_NAMES = ("theta", "theta_dot", "activation", "fatigue")
STATE_UNITS = ("rad", "rad/s", "1", "1")
INPUT_NAMES = ("stimulation", "motor_current")
INPUT_UNITS = ("1", "A")

# Layout of the parameter vector ``p`` (indices are module constants for speed and for numba).
PARAM_NAMES = (
    "alpha", "beta", "theta_eq", "phi0", "d1", "d2", "d3", "d4", "d5", "d6",
    "m0", "m1", "m2", "m3", "m4", "m5",  # muscle coefficients c0..c5 (see physiology.torque)
    "T_a", "T_f", "T_r", "mu_min", "K_m", "fatigue_on",
)
ALPHA, BETA, THETA_EQ, PHI0, D1, D2, D3, D4, D5, D6 = range(10)
M0 = 10
T_A, T_F, T_R, MU_MIN, K_M, FATIGUE_ON = range(16, 22)
N_PARAMS = len(PARAM_NAMES)

HALF_PI = math.pi / 2
DEFAULT_K_M = 6.0  # N m/A, seed 000 Table 5.1


def knee_parameter_vector(subject: Subject, K_m: float = DEFAULT_K_M, fatigue: bool = True) -> np.ndarray:
    """Pack a subject (and the motor constant) into the plant's parameter vector ``p``."""
    v = subject.values
    c = [v.get(f"c{j}", 0.0) for j in range(6)]
    return np.array(
        [v["alpha"], v["beta"], v["theta_eq"], v["phi0"], v["d1"], v["d2"], v["d3"], v["d4"], v["d5"],
         v["d6"], *c, v["T_a"], v["T_f"], v["T_r"], v["mu_min"], float(K_m), 1.0 if fatigue else 0.0],
        dtype=np.float64,
    )


def _identity(f: Callable) -> Callable:
    return f


def make_knee_rhs(ops: Ops, form: str, compile: Callable = _identity) -> Callable[..., tuple]:
    """The knee dynamics for one backend and muscle form.

    Returns ``rhs(th, thd, a, mu, u, i, tau_d, p) -> (th_dot, thd_dot, a_dot, mu_dot)``. Scalars,
    arrays over a batch (``p`` of shape ``(N_PARAMS, N)``) and casadi symbols all work.
    ``compile`` is applied to every function involved (identity, or ``numba.njit``).
    """
    sin, exp = ops.sin, ops.exp
    gain_of = make_torque_functions(form, ops, compile).gain
    act_rate, fat_rate = compile(activation_rate), compile(fatigue_rate)

    def rhs(th, thd, a, mu, u, i, tau_d, p):
        phi = HALF_PI - th - p[THETA_EQ]
        phid = -thd
        tau_p = (p[D1] * (phi - p[PHI0]) + p[D2] * phid
                 + p[D3] * exp(p[D4] * phi) - p[D5] * exp(p[D6] * phi))
        tau = tau_p + gain_of(phi, phid, p[M0:M0 + 6]) * a * mu + p[K_M] * i + tau_d
        thdd = p[ALPHA] * tau - p[BETA] * sin(th + p[THETA_EQ])
        mu_dot = p[FATIGUE_ON] * fat_rate(mu, a, p[T_F], p[T_R], p[MU_MIN])
        return thd, thdd, act_rate(a, u, p[T_A]), mu_dot

    return compile(rhs)


def make_knee_rk4(rhs: Callable[..., tuple]) -> Callable[..., tuple]:
    """Classic RK4 over ``n`` substeps of ``h`` with inputs held (zero-order hold).

    Returns ``step(th, thd, a, mu, u, i, tau_d, p, h, n) -> (th, thd, a, mu)``. The state is passed
    as separate components so the same code runs on floats, batches and symbols.
    """

    def step(th, thd, a, mu, u, i, tau_d, p, h, n):
        h2 = 0.5 * h
        h6 = h / 6.0
        for _ in range(n):
            k1 = rhs(th, thd, a, mu, u, i, tau_d, p)
            k2 = rhs(th + h2 * k1[0], thd + h2 * k1[1], a + h2 * k1[2], mu + h2 * k1[3], u, i, tau_d, p)
            k3 = rhs(th + h2 * k2[0], thd + h2 * k2[1], a + h2 * k2[2], mu + h2 * k2[3], u, i, tau_d, p)
            k4 = rhs(th + h * k3[0], thd + h * k3[1], a + h * k3[2], mu + h * k3[3], u, i, tau_d, p)
            th = th + h6 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0])
            thd = thd + h6 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1])
            a = a + h6 * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2])
            mu = mu + h6 * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3])
        return th, thd, a, mu

    return step


@kernel_factory
def knee_rhs_kernel(form: str) -> Callable[..., tuple]:
    """The plain (``math``) right-hand side of :func:`make_knee_rhs` for a muscle form."""
    return make_knee_rhs(MATH, form)


@kernel_factory
def knee_step_kernel(form: str, backend: str = "math") -> Callable[..., tuple]:
    """The compiled (numba) or plain RK4 step for ``backend`` in {"math", "numpy", "numba"}."""
    if backend == "numpy":
        return make_knee_rk4(make_knee_rhs(NUMPY, form))
    if backend == "math":
        return make_knee_rk4(make_knee_rhs(MATH, form))
    if backend == "numba":
        from ._jit import NUMBA_OPS, njit
        return njit(make_knee_rk4(make_knee_rhs(NUMBA_OPS, form, njit)))
    raise ValueError(f"backend must be 'math', 'numpy' or 'numba', got {backend!r}")


@kernel_factory
def knee_batch_kernel(form: str) -> Callable[..., np.ndarray]:
    """numba loop of the scalar RK4 step over a batch (the vector env's fast path).

    ``batch(X (4, N), U (N,), I (N,), tau_d (N,), P_rows (N, N_PARAMS), h, n) -> X_next (4, N)``.
    Each column gets exactly the arithmetic of :func:`knee_step_kernel` with ``"numba"``, so a
    batch matches single environments bit for bit.
    """
    from ._jit import njit

    step = knee_step_kernel(form, "numba")

    def batch(X, U, I, tau_d, P_rows, h, n):
        out = np.empty_like(X)
        for j in range(X.shape[1]):
            th, thd, a, mu = step(X[0, j], X[1, j], X[2, j], X[3, j], U[j], I[j], tau_d[j], P_rows[j], h, n)
            out[0, j] = th
            out[1, j] = thd
            out[2, j] = a
            out[3, j] = mu
        return out

    return njit(batch)


@kernel_factory
def knee_gain_kernel(form: str, backend: str = "math") -> Callable[..., Any]:
    """``gain(phi, phi_dot, c)``: FES torque per unit ``a * mu`` (N m), compiled like the step."""
    if backend == "numba":
        from ._jit import NUMBA_OPS, njit
        return make_torque_functions(form, NUMBA_OPS, njit).gain
    return make_torque_functions(form, NUMPY if backend == "numpy" else MATH).gain


class InfeasibleTargetError(ValueError):
    """A requested equilibrium cannot be reached within the actuator ranges."""


@dataclass
class KneePlant(HoldsKernels):
    """The knee rig for one subject: dynamics, torques, equilibria and casadi views.

    A model-based controller builds its own ``KneePlant`` (possibly of another subject) so that
    plant-model mismatch is explicit.

    Args:
        subject: a registered id, a path, a mapping or a :class:`~fes_gym.subjects.Subject`.
        K_m: motor torque constant (N m/A); seed 000 Table 5.1 gives 6.
        fatigue: integrate the fatigue state (``False`` holds ``mu`` at its initial value).
    """

    subject: SubjectLike
    K_m: float = DEFAULT_K_M
    fatigue: bool = True
    state_names = STATE_NAMES
    input_names = INPUT_NAMES

    def __post_init__(self) -> None:
        self.subject = load_subject(self.subject)
        if self.subject.plant != "knee":
            raise ValueError(f"KneePlant needs a knee subject; {self.subject.id!r} is a "
                             f"{self.subject.plant!r} subject")
        if not (math.isfinite(self.K_m) and self.K_m > 0):
            raise ValueError(f"K_m must be a finite motor constant > 0 N m/A, got {self.K_m!r}")
        self.form = self.subject.muscle_form
        self.p = knee_parameter_vector(self.subject, self.K_m, self.fatigue)
        self._p_tuple = tuple(float(v) for v in self.p)
        self._rhs = knee_rhs_kernel(self.form)
        self._gain = knee_gain_kernel(self.form)

    # --- evaluation -------------------------------------------------------------------------
    def rhs(self, x: Any, u: Any, tau_d: float = 0.0) -> np.ndarray:
        """``x_dot = f(x, u)`` on numpy values (Python floats internally)."""
        th, thd, a, mu = (float(v) for v in x)
        return np.array(self._rhs(th, thd, a, mu, float(u[0]), float(u[1]), float(tau_d), self._p_tuple))

    def step(self, x: Any, u: Any, dt: float, substeps: int = 1, tau_d: float = 0.0) -> np.ndarray:
        """Advance ``x`` by ``dt`` with RK4 over ``substeps`` and the input held."""
        kernel = knee_step_kernel(self.form, "math")
        th, thd, a, mu = (float(v) for v in x)
        out = kernel(th, thd, a, mu, float(u[0]), float(u[1]), float(tau_d), self._p_tuple,
                     dt / substeps, int(substeps))
        return np.array(out)

    # --- casadi -----------------------------------------------------------------------------
    def casadi_rhs(self, x: Any, u: Any, tau_d: Any = 0.0, p: Any = None) -> Any:
        """``f(x, u)`` as a casadi column for symbolic ``x`` (4) and ``u`` (2).

        ``p`` defaults to this plant's numeric parameters; pass a symbol of length ``N_PARAMS`` to
        differentiate with respect to parameters.
        """
        rhs = make_knee_rhs(CASADI, self.form)
        p = ca.DM(self.p) if p is None else p
        return ca.vertcat(*rhs(x[0], x[1], x[2], x[3], u[0], u[1], tau_d, p))

    def casadi_function(self) -> ca.Function:
        """``f(x[4], u[2], tau_d, p[N_PARAMS]) -> x_dot[4]`` as a casadi ``Function``."""
        x, u = ca.SX.sym("x", 4), ca.SX.sym("u", 2)
        tau_d, p = ca.SX.sym("tau_d"), ca.SX.sym("p", N_PARAMS)
        return ca.Function("knee_rhs", [x, u, tau_d, p], [self.casadi_rhs(x, u, tau_d, p)],
                           ["x", "u", "tau_d", "p"], ["x_dot"])

    def linearize(self, x: Any, u: Any) -> tuple[np.ndarray, np.ndarray]:
        """Jacobians ``A = df/dx`` (4x4) and ``B = df/du`` (4x2) at ``(x, u)`` via casadi AD."""
        xs, us = ca.SX.sym("x", 4), ca.SX.sym("u", 2)
        f = self.casadi_rhs(xs, us)
        jac = ca.Function("knee_jacobians", [xs, us], [ca.jacobian(f, xs), ca.jacobian(f, us)])
        A, B = jac(np.asarray(x, float), np.asarray(u, float))
        return np.array(A), np.array(B)

    # --- torques ----------------------------------------------------------------------------
    def knee_angle(self, theta: Any) -> Any:
        """Anatomical knee angle ``phi = pi/2 - theta - theta_eq`` (rad, flexion positive)."""
        return HALF_PI - theta - self._p_tuple[THETA_EQ]

    def gravity_torque(self, theta: float) -> float:
        """Gravity torque on the shank in the ``theta`` direction (N m)."""
        return -self._p_tuple[BETA] / self._p_tuple[ALPHA] * math.sin(theta + self._p_tuple[THETA_EQ])

    def passive_torque(self, theta: float, theta_dot: float = 0.0) -> float:
        """Passive joint torque ``tau_p`` (2.2) in the ``theta`` direction (N m)."""
        p = self._p_tuple
        phi, phid = self.knee_angle(theta), -theta_dot
        return float(p[D1] * (phi - p[PHI0]) + p[D2] * phid
                     + p[D3] * math.exp(p[D4] * phi) - p[D5] * math.exp(p[D6] * phi))

    def fes_gain(self, theta: float, theta_dot: float = 0.0) -> float:
        """``psi_l psi_v``: FES torque per unit ``a * mu`` at the given angle and rate (N m)."""
        return self._gain(HALF_PI - theta - self._p_tuple[THETA_EQ], -theta_dot, self._p_tuple[M0:M0 + 6])

    def fes_torque(self, x: Any) -> float:
        """Knee torque produced by the stimulated quadriceps in state ``x`` (N m)."""
        return float(self.fes_gain(float(x[0]), float(x[1])) * x[2] * x[3])

    def holding_torque(self, theta: float) -> float:
        """Actuator torque that makes ``theta`` a static equilibrium (N m, extension positive)."""
        return -(self.gravity_torque(theta) + self.passive_torque(theta, 0.0))

    # --- equilibria -------------------------------------------------------------------------
    def equilibrium_input(self, theta: float, fes_share: float = 1.0, mu: float | str = 1.0,
                          u_max: float = 1.0, i_max: float = math.inf,
                          tau_d: float = 0.0) -> tuple[float, float]:
        """Stimulation and motor current that hold ``theta`` at rest.

        The holding torque, less a torque ``tau_d`` (N m, extension positive) already acting on the
        shank (e.g. an offset-free controller's disturbance estimate), is split ``fes_share`` to
        FES and the rest to the motor. ``mu`` is the fatigue level to hold it with: a number, or
        ``"steady"`` for the fatigue fixed point under the resulting activation (the long-run
        hold). Raises :class:`InfeasibleTargetError` naming the limit that binds.
        """
        if not 0.0 <= fes_share <= 1.0:
            raise ValueError(f"fes_share must be in [0, 1], got {fes_share!r}")
        tau = self.holding_torque(theta) - tau_d
        tau_fes = fes_share * tau
        i = (tau - tau_fes) / self.K_m
        if abs(i) > i_max:
            raise InfeasibleTargetError(
                f"holding theta = {math.degrees(theta):.2f} deg needs motor current {i:.3f} A, "
                f"outside [-{i_max}, {i_max}] A")
        if tau_fes == 0.0:
            return 0.0, i
        gain = self.fes_gain(theta)
        if tau_fes < 0.0 or gain <= 0.0:
            raise InfeasibleTargetError(
                f"holding theta = {math.degrees(theta):.2f} deg needs FES torque {tau_fes:.3f} N m "
                f"with muscle gain {gain:.3f} N m; the quadriceps can only extend")
        need = tau_fes / gain  # required a * mu
        if mu == "steady":
            return self._steady_hold_activation(need, u_max, theta), i
        if not 0.0 < float(mu) <= 1.0:
            raise ValueError(f"mu must be in (0, 1] or 'steady', got {mu!r}")
        u = need / float(mu)
        if u > u_max:
            raise InfeasibleTargetError(
                f"holding theta = {math.degrees(theta):.2f} deg with FES share {fes_share:.2f} needs "
                f"stimulation {u:.4f}, above the maximum {u_max} (fatigue mu = {mu})")
        return u, i

    def _steady_hold_activation(self, need: float, u_max: float, theta: float) -> float:
        """Smallest constant activation ``a`` with ``a mu_inf(a) = need``.

        ``a mu_inf(a)`` rises from 0, peaks, and falls to ``mu_min`` at ``a = 1`` (more stimulation
        fatigues more), so the root is sought on the rising branch up to the peak.
        """
        if not self.fatigue:
            if need > u_max:
                raise InfeasibleTargetError(f"holding theta = {math.degrees(theta):.2f} deg needs "
                                            f"stimulation {need:.4f} > {u_max}")
            return need
        T_f, T_r, mu_min = self._p_tuple[T_F], self._p_tuple[T_R], self._p_tuple[MU_MIN]
        def held(a: Any) -> Any:
            return a * steady_fatigue(a, T_f, T_r, mu_min)

        grid = np.linspace(0.0, u_max, 2001)
        values = held(grid)
        k = int(np.argmax(values))
        if values[k] < need:
            raise InfeasibleTargetError(
                f"holding theta = {math.degrees(theta):.2f} deg at the fatigue steady state needs "
                f"a*mu = {need:.4f}; at most {values[k]:.4f} is reachable (at a = {grid[k]:.3f})")
        lo, hi = 0.0, float(grid[k])
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if held(mid) < need else (lo, mid)
        return 0.5 * (lo + hi)

    def equilibrium_angle(self, u: float = 0.0, i: float = 0.0, mu: float = 1.0,
                          bracket: tuple[float, float] | None = None) -> float:
        """Angle at which stimulation ``u`` and current ``i`` hold the shank at rest (rad).

        With ``u = i = 0`` this is the passive equilibrium. Solved by bisection on the static torque
        within ``bracket`` (default: the anatomical range, knee angle 0 to 120 deg).
        """
        def net(th: float) -> float:
            return (self.gravity_torque(th) + self.passive_torque(th)
                    + self.fes_gain(th) * u * mu + self.K_m * i)

        th_eq = self.p[THETA_EQ]
        lo, hi = bracket or (HALF_PI - th_eq - math.radians(120.0), HALF_PI - th_eq)
        f_lo, f_hi = net(lo), net(hi)
        if f_lo * f_hi > 0:
            raise InfeasibleTargetError(
                f"no static equilibrium for u = {u}, i = {i} A in theta range "
                f"[{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg")
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            f_mid = net(mid)
            if (f_mid > 0) == (f_lo > 0):
                lo, f_lo = mid, f_mid
            else:
                hi = mid
        return 0.5 * (lo + hi)
