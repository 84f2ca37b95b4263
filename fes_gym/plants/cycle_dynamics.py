"""The FES cycle's dynamics, written once for every backend: a rider's legs on a coupled or split crank.

Seed 001 (Cousin 2019), ch. 2 eqs. (2-1)-(2-10), in the concrete form of ``shared/spec/cycle.md``
(sections cited as "spec sec."). Coupled crank, spec sec. 10::

    M(q) q_ddot = sum_m T_m tau_m + b_e i + tau_d - V(q, q_dot) q_dot - G(q) - P(q, q_dot) - b_c q_dot
    M = J_c + M_leg(q) + M_leg(q + pi),   V = M'(q) q_dot / 2   (Property 2.7: M_dot - 2 V = 0)
    tau_m = mu_m a_m tau_max,m f_L,m(theta_j) f_V(T_m q_dot)                       (spec sec. 7)
    a_dot_m  = (r_m - a_m) / (T_act if r_m > a_m else T_deact),  r_m = ding(pw_m)   (spec sec. 7)
    mu_dot_m = (mu_min - mu_m) a_m / T_f + (1 - mu_m)(1 - a_m) / T_r               (spec sec. 12, eq. 3.6)

``tau_d`` is an exogenous crank torque on the driving side (volitional effort, disturbance): the
``d(t)`` of (2-1) is ``-tau_d``. ``G``, ``P`` and ``b_c q_dot`` are on the resistive side as in (2-1).

Legs (spec sec. 3): the hip is the origin, x forward, y up; the right leg follows the crank angle
``theta = q`` and the left ``theta = q + pi`` (``q = 0``: right crank arm up, ``q`` grows with
forward pedalling). The closed chain hip-knee-pedal gives knee flexion ``theta_k`` and hip flexion
``theta_h = psi + phi_t`` and their derivatives along the crank, computed once per leg with a 2x2
solve of the differentiated loop equation ``p(theta) = l_t e(phi_t) + l_s e(phi_s)`` (first and
second derivatives, so ``M'`` is exact rather than a finite difference). Torque transfer ratios
(spec sec. 4): ``T_Q = -theta_k'``, ``T_G = -theta_h'``, ``T_H = theta_k' - kappa_H theta_h'``.

The activation time constant switches exactly at ``r_m = a_m`` (``ops.where``, casadi ``if_else``)
rather than through a smooth blend, so all backends compute the same function; casadi Jacobians are
one-sided at the switch, as they are at the kinks of ``f_V`` and of the recruitment threshold.

Passive rider (spec sec. 6): Riener-Edrich 1999 elastic moments reflected to the crank with their
cycle mean removed per leg (sec. 6.2: the fitted cross-coupling is not conservative), scaled by
``k_P``, plus joint damping ``b_h theta_h'^2 + b_k theta_k'^2`` times ``q_dot``.

Split crank (spec sec. 11; seed 001 line 279): two independent cranks, each with its own motor and
power meter; side ``s`` has inertia ``J_c/2 + M_leg(q_s)``, friction ``b_c/2`` and motor constant
``b_e``, and the left crank angle ``q_L`` is the left arm's own angle (in-phase pedalling:
``q_L = q_R + pi``).

The dynamics are one generic function per variant (:func:`make_cycle_model`) evaluated on Python
floats, numpy batches, casadi symbols and numba; :func:`cycle_step_kernel` is their RK4 step.
Vector layouts are in :mod:`fes_gym.plants.cycle_layout`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from ..physiology import CASADI, MATH, NUMPY, Ops, fatigue_rate
from ..physiology.recruitment import make_ding_recruitment
from ..units import DEG_PER_RAD
from .cycle_layout import (
    B_C,
    B_E,
    B_H,
    B_K,
    C_V,
    EPS,
    F_V_MAX,
    FATIGUE_ON,
    G_OPT,
    G_W,
    GRAV,
    H_OPT,
    H_W,
    I_S,
    I_T,
    J_C,
    K_P,
    KAPPA_H,
    L_C,
    L_S,
    L_T,
    M_S,
    M_T,
    MU_MIN,
    N_X,
    N_X_SPLIT,
    P_EL_MEAN,
    PD0,
    PDT,
    PI,
    PSI,
    Q_OPT,
    Q_W,
    R_S,
    R_T,
    T_ACT,
    T_DEACT,
    T_F,
    T_LEAD,
    T_R,
    TAU_MAX,
    X_C,
    Y_C,
)
from .kernel_cache import kernel_factory


def _identity(f: Callable) -> Callable:
    return f


def _sqrt_atan2(ops: Ops) -> tuple[Callable, Callable]:
    """The two elementary functions the chain needs beyond :class:`Ops`, per backend."""
    table: dict[str, tuple[Callable[..., Any], Callable[..., Any]]] = {"math": (math.sqrt, math.atan2), "numba": (math.sqrt, math.atan2),
             "numpy": (np.sqrt, np.arctan2), "casadi": (ca.sqrt, ca.atan2)}
    if ops.name not in table:
        raise ValueError(f"no sqrt/atan2 for backend {ops.name!r}; known: {sorted(table)}")
    return table[ops.name]


class CycleModel(NamedTuple):
    """The generic cycle functions of one backend and variant (see :func:`make_cycle_model`)."""

    leg: Callable[..., tuple]
    """``leg(theta, p) -> (theta_k, theta_h, dtheta_k, dtheta_h, M_leg, dM_leg, G_leg, P_el, c_visc,
    U_leg)``: one leg at leg crank angle ``theta``: knee/hip flexion (rad) and their derivatives
    along the crank (rad/rad), reflected inertia (kg m^2) and its derivative, gravity ``dU/dtheta``
    (N m), mean-removed elastic passive torque (N m, resistive), damping coefficient
    ``b_h theta_h'^2 + b_k theta_k'^2`` (N m s/rad) and the gravitational potential (J)."""
    transfer: Callable[..., tuple]
    """``transfer(theta, p) -> (T_Q, T_H, T_G)`` of one leg (spec sec. 4)."""
    sigma: Callable[..., tuple]
    """Stimulation regions at ``q_stim = q + t_lead q_dot``, six 0/1 values (spec sec. 8).
    Coupled ``sigma(q, q_dot, p)``; split ``sigma(q_R, q_dot_R, q_L, q_dot_L, p)``."""
    crank_terms: Callable[..., tuple]
    """Coupled ``(q, q_dot, p) -> (M, M', G, P)``; split ``(q_R, q_dot_R, q_L, q_dot_L, p) ->
    (M_R, M'_R, G_R, P_R, M_L, M'_L, G_L, P_L)``, with ``J_c`` (or ``J_c/2``) included in ``M``."""
    muscle_torques: Callable[..., tuple]
    """``muscle_torques(x, p)``: the six crank torques ``T_m tau_m`` (N m, order :data:`MUSCLES`)."""
    rhs: Callable[..., tuple]
    """``rhs(x, u, tau_d, p) -> x_dot`` as a tuple (indexable ``x``, ``u``; split ``tau_d`` of 2)."""
    power_meter: Callable[..., Any]
    """``power_meter(x, u, tau_d, p)``: torque the legs put on the crank spider (N m, spec sec. 9),
    ``sum_m T_m tau_m - [(M - J_c) q_ddot + V q_dot + G + P]``; split: a pair (R, L)."""


def make_cycle_model(ops: Ops, split: bool = False, compile: Callable = _identity) -> CycleModel:
    """The cycle dynamics for one backend, written once (spec sections 3-12).

    Scalars, numpy arrays over a batch (``p`` of shape ``(N_PARAMS,)`` or ``(N_PARAMS, N)``) and
    casadi symbols all work. ``compile`` is applied to every function involved (identity, or
    ``numba.njit``).
    """
    sin, cos, exp, fmax, fmin, where = ops.sin, ops.cos, ops.exp, ops.fmax, ops.fmin, ops.where
    sqrt, atan2 = _sqrt_atan2(ops)
    ding = make_ding_recruitment(ops, compile)
    fat_rate = compile(fatigue_rate)

    def leg(th, p):
        lt, ls, lc, xc, yc = p[L_T], p[L_S], p[L_C], p[X_C], p[Y_C]
        st, ct = sin(th), cos(th)
        px, py = xc + lc * st, yc + lc * ct          # pedal spindle, spec sec. 3
        dpx, dpy = lc * ct, -lc * st                 # p'
        ddpx, ddpy = -lc * st, -lc * ct              # p''
        rho2 = px * px + py * py
        rho = sqrt(rho2)
        ck = (rho2 - lt * lt - ls * ls) / (2.0 * lt * ls)   # cos theta_k (law of cosines)
        sk = sqrt(1.0 - ck * ck)                     # > 0 where the chain closes (schema check)
        # the thigh is the hip->pedal direction turned up by the hip angle gamma of the triangle
        cg, sg = (lt + ls * ck) / rho, ls * sk / rho
        etx, ety = (cg * px - sg * py) / rho, (sg * px + cg * py) / rho
        esx, esy = (px - lt * etx) / ls, (py - lt * ety) / ls   # knee -> pedal direction
        # continuous over the revolution: angle of C, angle from C to p (|p - C| < |C|), gamma
        phi_t = atan2(yc, xc) + atan2(xc * py - yc * px, xc * px + yc * py) + atan2(sg, cg)
        th_k = atan2(sk, ck)
        # p' = l_t phi_t' n_t + l_s phi_s' n_s solved by Cramer's rule (det = -l_t l_s sin theta_k)
        dphi_t = -(dpx * esx + dpy * esy) / (lt * sk)
        dphi_s = (dpx * etx + dpy * ety) / (ls * sk)
        r_es = (ddpx * esx + ddpy * esy) + lt * dphi_t * dphi_t * ck + ls * dphi_s * dphi_s
        r_et = (ddpx * etx + ddpy * ety) + lt * dphi_t * dphi_t + ls * dphi_s * dphi_s * ck
        ddphi_t = -r_es / (lt * sk)
        ddphi_s = r_et / (ls * sk)
        dth_k = dphi_t - dphi_s
        # kinetic energy of thigh (about the hip) and shank+foot, spec sec. 5
        A = p[M_T] * p[R_T] * p[R_T] + p[I_T] + p[M_S] * lt * lt
        B = p[M_S] * p[R_S] * p[R_S] + p[I_S]
        C = p[M_S] * lt * p[R_S]
        M = A * dphi_t * dphi_t + B * dphi_s * dphi_s + 2.0 * C * ck * dphi_t * dphi_s
        dM = (2.0 * A * dphi_t * ddphi_t + 2.0 * B * dphi_s * ddphi_s
              + 2.0 * C * (ck * (ddphi_t * dphi_s + dphi_t * ddphi_s) - sk * dth_k * dphi_t * dphi_s))
        K1 = p[M_T] * p[R_T] + p[M_S] * lt
        K2 = p[M_S] * p[R_S]
        G = p[GRAV] * (K1 * etx * dphi_t + K2 * esx * dphi_s)
        U = p[GRAV] * (K1 * ety + K2 * esy)
        # Riener & Edrich 1999 (spec sec. 6.1), degrees in, N m out, flexion positive, ankle locked
        k, h = th_k * DEG_PER_RAD, (p[PSI] + phi_t) * DEG_PER_RAD
        m_hip = exp(1.4655 - 0.0034 * k - 0.0750 * h) - exp(1.3403 - 0.0226 * k + 0.0305 * h) + 8.072
        m_knee = (exp(1.800 - 0.0352 * k + 0.0217 * h) - exp(-3.971 + 0.0495 * k - 0.0128 * h)
                  - 4.820 + exp(2.220 - 0.150 * k))
        P_el = p[K_P] * (-(m_hip * dphi_t + m_knee * dth_k) - p[P_EL_MEAN])   # spec sec. 6.2
        c_visc = p[B_H] * dphi_t * dphi_t + p[B_K] * dth_k * dth_k            # spec sec. 6.3
        return th_k, p[PSI] + phi_t, dth_k, dphi_t, M, dM, G, P_el, c_visc, U

    leg = compile(leg)

    def transfer_of(dth_k, dth_h, p):
        return -dth_k, dth_k - p[KAPPA_H] * dth_h, -dth_h

    transfer_of = compile(transfer_of)

    def transfer(th, p):
        K = leg(th, p)
        return transfer_of(K[2], K[3], p)

    transfer = compile(transfer)

    def f_len(th, opt, w):
        d = (th - opt) / w
        return exp(-d * d)

    def f_vel(omega, p):
        # joint shortening velocity omega = T_m q_dot (spec sec. 4); eccentric capped at f_v_max
        return where(omega >= 0.0, fmax(1.0 - p[C_V] * omega, 0.0),
                     fmin(1.0 - 0.5 * p[C_V] * omega, p[F_V_MAX]))

    f_len, f_vel = compile(f_len), compile(f_vel)

    def leg_muscle_torques(K, thd, aQ, aH, aG, muQ, muH, muG, p, off):
        """Crank torques ``T_m tau_m`` of one leg's Q, H, G (``off`` = 0 right, 3 left)."""
        tq, th_, tg = transfer_of(K[2], K[3], p)
        tauQ = muQ * aQ * p[TAU_MAX + off] * f_len(K[0], p[Q_OPT], p[Q_W]) * f_vel(tq * thd, p)
        tauH = muH * aH * p[TAU_MAX + off + 1] * f_len(K[0], p[H_OPT], p[H_W]) * f_vel(th_ * thd, p)
        tauG = muG * aG * p[TAU_MAX + off + 2] * f_len(K[1], p[G_OPT], p[G_W]) * f_vel(tg * thd, p)
        return tq * tauQ, th_ * tauH, tg * tauG

    leg_muscle_torques = compile(leg_muscle_torques)

    def act(a, pw, m, p):
        r = ding(pw, p[PD0 + m], p[PDT + m])
        return (r - a) / where(r > a, p[T_ACT], p[T_DEACT])

    def fat(mu, a, p):
        return p[FATIGUE_ON] * fat_rate(mu, a, p[T_F], p[T_R], p[MU_MIN])

    act, fat = compile(act), compile(fat)

    def leg_sigma(q, qd, p, off):
        tq, th_, tg = transfer(q + p[T_LEAD] * qd, p)
        return (where(tq > p[EPS + off], 1.0, 0.0), where(th_ > p[EPS + off + 1], 1.0, 0.0),
                where(tg > p[EPS + off + 2], 1.0, 0.0))

    leg_sigma = compile(leg_sigma)

    # the two variants' crank terms and regions take different arguments
    crank_terms: Callable[..., tuple]
    sigma: Callable[..., tuple]
    if not split:
        def coupled_crank_terms(q, qd, p):
            R, L = leg(q, p), leg(q + PI, p)
            return (p[J_C] + R[4] + L[4], R[5] + L[5], R[6] + L[6],
                    R[7] + L[7] + (R[8] + L[8]) * qd)

        crank_terms = compile(coupled_crank_terms)

        def coupled_sigma(q, qd, p):
            sR, sL = leg_sigma(q, qd, p, 0), leg_sigma(q + PI, qd, p, 3)
            return sR[0], sR[1], sR[2], sL[0], sL[1], sL[2]

        sigma = coupled_sigma

        def legs(x, p):
            R, L = leg(x[0], p), leg(x[0] + PI, p)
            cR = leg_muscle_torques(R, x[1], x[2], x[3], x[4], x[8], x[9], x[10], p, 0)
            cL = leg_muscle_torques(L, x[1], x[5], x[6], x[7], x[11], x[12], x[13], p, 3)
            return R, L, cR, cL

        legs = compile(legs)

        def accel(x, u, tau_d, p):
            qd = x[1]
            R, L, cR, cL = legs(x, p)
            tau_mus = cR[0] + cR[1] + cR[2] + cL[0] + cL[1] + cL[2]
            M_leg, dM = R[4] + L[4], R[5] + L[5]
            bias = 0.5 * dM * qd * qd + R[6] + L[6] + R[7] + L[7] + (R[8] + L[8]) * qd
            qdd = (tau_mus + p[B_E] * u[6] + tau_d - bias - p[B_C] * qd) / (p[J_C] + M_leg)
            return qdd, tau_mus - (M_leg * qdd + bias)

        accel = compile(accel)

        def rhs(x, u, tau_d, p):
            qdd = accel(x, u, tau_d, p)[0]
            return (x[1], qdd,
                    act(x[2], u[0], 0, p), act(x[3], u[1], 1, p), act(x[4], u[2], 2, p),
                    act(x[5], u[3], 3, p), act(x[6], u[4], 4, p), act(x[7], u[5], 5, p),
                    fat(x[8], x[2], p), fat(x[9], x[3], p), fat(x[10], x[4], p),
                    fat(x[11], x[5], p), fat(x[12], x[6], p), fat(x[13], x[7], p))

        def power_meter(x, u, tau_d, p):
            return accel(x, u, tau_d, p)[1]
    else:
        def split_crank_terms(qR, qdR, qL, qdL, p):
            R, L = leg(qR, p), leg(qL, p)
            return (0.5 * p[J_C] + R[4], R[5], R[6], R[7] + R[8] * qdR,
                    0.5 * p[J_C] + L[4], L[5], L[6], L[7] + L[8] * qdL)

        crank_terms = compile(split_crank_terms)

        def split_sigma(qR, qdR, qL, qdL, p):
            sR, sL = leg_sigma(qR, qdR, p, 0), leg_sigma(qL, qdL, p, 3)
            return sR[0], sR[1], sR[2], sL[0], sL[1], sL[2]

        sigma = split_sigma

        def side_accel(K, qd, tau_mus, i, tau_d, p):
            # spec sec. 11: J_c/2, b_c/2 and the full motor constant per side [A]
            bias = 0.5 * K[5] * qd * qd + K[6] + K[7] + K[8] * qd
            qdd = (tau_mus + p[B_E] * i + tau_d - bias - 0.5 * p[B_C] * qd) / (0.5 * p[J_C] + K[4])
            return qdd, tau_mus - (K[4] * qdd + bias)

        side_accel = compile(side_accel)

        def legs(x, p):
            R, L = leg(x[0], p), leg(x[2], p)
            cR = leg_muscle_torques(R, x[1], x[4], x[5], x[6], x[10], x[11], x[12], p, 0)
            cL = leg_muscle_torques(L, x[3], x[7], x[8], x[9], x[13], x[14], x[15], p, 3)
            return R, L, cR, cL

        legs = compile(legs)

        def accel(x, u, tau_d, p):
            R, L, cR, cL = legs(x, p)
            aR = side_accel(R, x[1], cR[0] + cR[1] + cR[2], u[6], tau_d[0], p)
            aL = side_accel(L, x[3], cL[0] + cL[1] + cL[2], u[7], tau_d[1], p)
            return aR[0], aL[0], aR[1], aL[1]

        accel = compile(accel)

        def rhs(x, u, tau_d, p):
            qddR, qddL, _, _ = accel(x, u, tau_d, p)
            return (x[1], qddR, x[3], qddL,
                    act(x[4], u[0], 0, p), act(x[5], u[1], 1, p), act(x[6], u[2], 2, p),
                    act(x[7], u[3], 3, p), act(x[8], u[4], 4, p), act(x[9], u[5], 5, p),
                    fat(x[10], x[4], p), fat(x[11], x[5], p), fat(x[12], x[6], p),
                    fat(x[13], x[7], p), fat(x[14], x[8], p), fat(x[15], x[9], p))

        def power_meter(x, u, tau_d, p):
            out = accel(x, u, tau_d, p)
            return out[2], out[3]

    def muscle_torques(x, p):
        _, _, cR, cL = legs(x, p)
        return cR[0], cR[1], cR[2], cL[0], cL[1], cL[2]

    return CycleModel(leg, transfer, compile(sigma), crank_terms, compile(muscle_torques), compile(rhs),
                      compile(power_meter))


def make_cycle_rk4(rhs: Callable[..., tuple], n_x: int, alloc: Callable[[Any], Any]) -> Callable[..., Any]:
    """Classic RK4 over ``n`` substeps of ``h`` with inputs held (zero-order hold).

    Returns ``step(x, u, tau_d, p, h, n) -> x_next``; ``alloc`` copies a state into a mutable
    container of the backend (a list for floats and symbols, an array for numpy and numba).
    """

    def step(x, u, tau_d, p, h, n):
        h2, h6 = 0.5 * h, h / 6.0
        x = alloc(x)
        xt, acc = alloc(x), alloc(x)
        for _ in range(n):
            k = rhs(x, u, tau_d, p)
            for j in range(n_x):
                acc[j] = k[j]
                xt[j] = x[j] + h2 * k[j]
            k = rhs(xt, u, tau_d, p)
            for j in range(n_x):
                acc[j] = acc[j] + 2.0 * k[j]
                xt[j] = x[j] + h2 * k[j]
            k = rhs(xt, u, tau_d, p)
            for j in range(n_x):
                acc[j] = acc[j] + 2.0 * k[j]
                xt[j] = x[j] + h * k[j]
            k = rhs(xt, u, tau_d, p)
            for j in range(n_x):
                x[j] = x[j] + h6 * (acc[j] + k[j])
        return x

    return step


def _list_of(n: int) -> Callable[[Any], list]:
    return lambda x: [x[j] for j in range(n)]


def _array_copy(x):
    return np.array(x, dtype=np.float64)


def _numba_copy(x):
    return x.copy()


@kernel_factory
def cycle_model(backend: str = "math", split: bool = False) -> CycleModel:
    """Cached :class:`CycleModel` for ``backend`` in {"math", "numpy", "casadi", "numba"}."""
    if backend == "numba":
        from ._jit import NUMBA_OPS, njit
        return make_cycle_model(NUMBA_OPS, split, njit)
    ops = {"math": MATH, "numpy": NUMPY, "casadi": CASADI}.get(backend)
    if ops is None:
        raise ValueError(f"backend must be 'math', 'numpy', 'casadi' or 'numba', got {backend!r}")
    return make_cycle_model(ops, split)


@kernel_factory
def cycle_step_kernel(split: bool = False, backend: str = "math") -> Callable[..., Any]:
    """The RK4 step ``step(x, u, tau_d, p, h, n) -> x_next`` for ``backend``.

    ``"math"``: sequences of floats in, a list out; ``"numpy"``: ``x`` of shape ``(n_x, N)``,
    ``u`` ``(n_u, N)``, ``p`` ``(N_PARAMS,)`` or ``(N_PARAMS, N)``; ``"numba"``: 1-D float64 arrays
    (``tau_d`` a float, or an array of 2 when ``split``); ``"casadi"``: symbols in, a list out.
    """
    n_x = N_X_SPLIT if split else N_X
    rhs = cycle_model(backend, split).rhs
    if backend == "numba":
        from ._jit import njit
        return njit(make_cycle_rk4(rhs, n_x, njit(_numba_copy)))
    alloc = _array_copy if backend == "numpy" else _list_of(n_x)
    return make_cycle_rk4(rhs, n_x, alloc)

