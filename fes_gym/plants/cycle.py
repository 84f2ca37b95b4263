"""Motorized recumbent FES cycle: a rider's legs on a coupled or split crank.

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

Stimulation (spec sec. 7, 8): the plant's muscle input is the pulse width (us) that *reaches* the
muscle, i.e. already gated and delayed. The env gates the commanded pulse width with the regions
``sigma_m(q + t_lead q_dot)`` (:meth:`CyclePlant.gate`) and delays it by the electromechanical
delay ``t_emd`` (:class:`DelayLine`). Regions are ``T_m > eps_m`` with ``eps_m = region_fraction *
max_q T_m``, computed for the rider's geometry at construction (seed 001 eq. 2-4, line 373).

Layouts (module constants): coupled state ``x = [q, q_dot, a_1..a_6, mu_1..mu_6]``, input
``u = [pw_1..pw_6 (us), i (A)]``; split state ``x = [q_R, q_dot_R, q_L, q_dot_L, a_1..a_6,
mu_1..mu_6]``, input ``u = [pw_1..pw_6, i_R, i_L]``, ``tau_d = [tau_d_R, tau_d_L]``. Muscle order
:data:`MUSCLES`. The dynamics are one generic function per variant (:func:`make_cycle_model`)
evaluated on Python floats, numpy batches, casadi symbols and numba.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from ..physiology import CASADI, MATH, NUMPY, Ops, fatigue_rate
from ..physiology.recruitment import make_ding_recruitment
from ..subjects import Subject, SubjectLike, load_subject
from ..units import DEG_PER_RAD

MUSCLES = ("RQ", "RH", "RG", "LQ", "LH", "LG")
"""Muscle groups: right/left quadriceps, hamstrings, gluteals (seed 001 eq. 2-2's set)."""
N_MUSCLES = 6

STATE_NAMES = ("q", "q_dot", *(f"activation_{m}" for m in MUSCLES), *(f"fatigue_{m}" for m in MUSCLES))
STATE_UNITS = ("rad", "rad/s", *("1",) * 12)
INPUT_NAMES = (*(f"pw_{m}" for m in MUSCLES), "motor_current")
INPUT_UNITS = (*("us",) * 6, "A")
SPLIT_STATE_NAMES = ("q_R", "q_dot_R", "q_L", "q_dot_L", *STATE_NAMES[2:])
SPLIT_STATE_UNITS = ("rad", "rad/s", "rad", "rad/s", *("1",) * 12)
SPLIT_INPUT_NAMES = (*INPUT_NAMES[:6], "motor_current_R", "motor_current_L")
SPLIT_INPUT_UNITS = (*("us",) * 6, "A", "A")
N_X, N_U = len(STATE_NAMES), len(INPUT_NAMES)
N_X_SPLIT, N_U_SPLIT = len(SPLIT_STATE_NAMES), len(SPLIT_INPUT_NAMES)
A0, MU0 = 2, 8  # first activation / fatigue index, coupled state
A0_SPLIT, MU0_SPLIT = 4, 10

# Layout of the parameter vector ``p``: module constants, so numba sees them as literals.
PARAM_NAMES = (
    "l_t", "l_s", "l_c", "x_c", "y_c", "psi",
    "m_t", "r_t", "I_t", "m_s", "r_s", "I_s", "g",
    "J_c", "b_c", "b_e",
    "b_h", "b_k", "k_P", "p_el_mean",
    "kappa_H", "c_v", "f_v_max",
    "theta_opt_Q", "width_Q", "theta_opt_H", "width_H", "theta_opt_G", "width_G",
    "T_act", "T_deact", "T_f", "T_r", "mu_min", "fatigue_on", "t_lead",
    *(f"tau_max_{m}" for m in MUSCLES), *(f"pd0_{m}" for m in MUSCLES),
    *(f"pdt_{m}" for m in MUSCLES), *(f"eps_{m}" for m in MUSCLES),
)
L_T, L_S, L_C, X_C, Y_C, PSI = range(6)
M_T, R_T, I_T, M_S, R_S, I_S, GRAV = range(6, 13)
J_C, B_C, B_E = range(13, 16)
B_H, B_K, K_P, P_EL_MEAN = range(16, 20)
KAPPA_H, C_V, F_V_MAX = range(20, 23)
Q_OPT, Q_W, H_OPT, H_W, G_OPT, G_W = range(23, 29)
T_ACT, T_DEACT, T_F, T_R, MU_MIN, FATIGUE_ON, T_LEAD = range(29, 36)
TAU_MAX, PD0, PDT, EPS = 36, 42, 48, 54  # first of six entries each, order MUSCLES
N_PARAMS = len(PARAM_NAMES)
assert N_PARAMS == EPS + 6

GRAVITY = 9.81  # m/s^2
PW_LIMIT = 500.0  # us, Rehastim hard limit (seed 001 lines 1234-1239; spec sec. 7)
DEFAULT_T_LEAD = 0.1  # s, q_stim = q + 0.1 q_dot (seed 001 line 760)
DEFAULT_REGION_FRACTION = 0.6  # eps_m = 0.6 max T_m [A] (spec sec. 8)
PI = math.pi
_GRID = 3600  # crank samples per revolution for means, maxima and bounds (0.1 deg)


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


@cache
def cycle_model(backend: str = "math", split: bool = False) -> CycleModel:
    """Cached :class:`CycleModel` for ``backend`` in {"math", "numpy", "casadi", "numba"}."""
    if backend == "numba":
        from ._jit import NUMBA_OPS, njit
        return make_cycle_model(NUMBA_OPS, split, njit)
    ops = {"math": MATH, "numpy": NUMPY, "casadi": CASADI}.get(backend)
    if ops is None:
        raise ValueError(f"backend must be 'math', 'numpy', 'casadi' or 'numba', got {backend!r}")
    return make_cycle_model(ops, split)


@cache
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
class CyclePlant:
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
