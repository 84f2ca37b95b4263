"""The gait plant's force kernel (one MuJoCo step's generalized force), compiled with numba (or run
as Python on the ``numpy`` backend), and its compiled control step (:func:`gait_step_kernel`); one
loop over the columns so that a batch of one is bit for bit a column of a batch of many.

For each column it evaluates, from the hinge angles and rates, the joint moments of
:mod:`.gait_muscles` (compiled from the same source), the heel and toe positions, velocities and
height Jacobians, the ground forces of :mod:`.gait_contact` with the normal damping taken
implicitly (that module's docstring), and the knee clutch's one-way moment where a column's clutch
is ``locked`` (:mod:`.gait_actuators`; its ratchet angle ``lock_angle`` follows the knee while
unlocked and its extension while locked) and the orthosis' extension stop where the knee passes
it; it writes the generalized force MuJoCo applies over the next step and advances the fatigue states by
their exact solution.

Contact-point kinematics (spec sec. 2): with ``q = cumsum(theta) + [0, 0, 0, pi/2]`` the ankle is
``A = L_l (-sin q1, cos q1) + L_t (sin q2, -cos q2) + L_s (sin q3, -cos q3)`` and a foot point at
``s`` along the foot is ``A + s (sin q4, -cos q4)`` (heel ``s = -heel_m``, toe ``s = L_f``), the
same points as the tree's sites (``tests/test_gait_plant.py`` checks them against MuJoCo's).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ..physiology import make_torque_functions, steady_fatigue
from ..physiology.backend import MATH
from .gait_actuators import pulse_power_W
from .gait_muscles import make_passive_moment
from .gait_subject import GROUP_JOINT, GROUP_SIGN, MUSCLE_FORM
from .kernel_cache import kernel_factory

SIGNALS = ("fes_h", "fes_k", "fes_a", "passive_h", "passive_k", "passive_a", "heel_fx", "heel_fz", "toe_fx",
           "toe_fz", "penetration", "clutch_k", "stop_k")
"""Rows of the kernel's per-column signal output (joint moments N m, ground forces N, the deepest
penetration m, the knee clutch's and the orthosis' extension stop's moments N m)."""
GEOMETRY = ("L_stance", "L_thigh", "L_shank", "L_foot", "heel_m")
"""Rows of the geometry input (m)."""


def _identity(f: Callable) -> Callable:
    return f


def _numpy_solve(a: np.ndarray, rhs: np.ndarray, low: np.ndarray, x: np.ndarray) -> None:
    """:func:`.planar.kernels.solve_spd`'s contract on LAPACK, for the ``numpy`` backend (no numba)."""
    x[:] = np.linalg.solve(a, rhs)


def make_force_kernel(ops: Any, compile: Callable, solve: Callable[..., None] = _numpy_solve
                      ) -> tuple[Callable[..., None], Callable[..., None]]:
    """``(forces, forces_into)`` on backend ``ops``: ``forces_into`` takes its scratch from the
    caller (a compiled loop), ``forces`` allocates it; ``solve(a, rhs, scratch, x)`` writes
    ``a^-1 rhs`` into ``x``."""
    gain = make_torque_functions(MUSCLE_FORM, ops, compile).gain
    passive = make_passive_moment(ops, compile)
    joint_of = np.array(GROUP_JOINT, dtype=np.int64)
    sign_of = np.array(GROUP_SIGN)
    half_pi = 0.5 * math.pi

    def forces_into(theta, thetad, M, bias, active, tau_w, T_motor, u, mu, tau_d, P, C, geo, ground, h,
                    mu_inf, decay, decay_stance, mu_stance, fatigue, efficiency, locked, lock_angle, clutch, qfrc,
                    sig, motor_e, work, mat):
        """:func:`forces` on scratch the caller holds (``work`` :data:`FORCE_WORK` numbers, ``mat`` ``(4, 4, 4)``)."""
        n = theta.shape[1]
        phi, phid, T, pz, vx, vz = work[0:3], work[3:6], work[6:9], work[9:11], work[11:13], work[13:15]
        g0, g1, r, x0, x1, y = work[15:19], work[19:23], work[23:27], work[27:31], work[31:35], work[35:39]
        Jy, Jx, Mj, low = mat[0, 0:2], mat[1, 0:2], mat[2], mat[3]
        for j in range(n):
            q1 = theta[0, j]
            q2 = q1 + theta[1, j]
            q3 = q2 + theta[2, j]
            q4 = q3 + theta[3, j] + half_pi
            phi[0], phi[1], phi[2] = q2, -theta[2, j], theta[3, j]
            phid[0], phid[1], phid[2] = thetad[0, j] + thetad[1, j], -thetad[2, j], thetad[3, j]
            for i in range(3):
                tau_p = passive(phi[i], phid[i], P[i, :, j])
                T[i] = T_motor[i, j] - tau_p
                sig[3 + i, j] = tau_p
                sig[i, j] = 0.0
            for g in range(6):
                i = joint_of[g]
                m = sign_of[g] * gain(phi[i], -sign_of[g] * phid[i], C[g, :, j]) * mu[g, j] * u[g, j]
                sig[i, j] += m
                T[i] += m
            T[0] += tau_d[j]
            sig[11, j] = 0.0
            if locked[j]:  # the wrap spring clutch: a ratchet that follows extension and stops flexion
                if active[j]:
                    lock_angle[j] = min(lock_angle[j], phi[1])
                tc = min(max(clutch[0] * (phi[1] - lock_angle[j]) + clutch[1] * phid[1], 0.0), clutch[2])
                T[1] -= tc
                sig[11, j] = -tc
            elif active[j]:
                lock_angle[j] = phi[1]
            sig[12, j] = 0.0
            if phi[1] < clutch[3]:  # the orthosis' knee extension stop (-inf: none)
                ts = min(max(clutch[0] * (clutch[3] - phi[1]) - clutch[1] * phid[1], 0.0), clutch[2])
                T[1] += ts
                sig[12, j] = ts
            Q0, Q1, Q2, Q3 = tau_w[j] + T[0], T[0], -T[1], T[2]
            # contact points: positions, Jacobians (d(x, z)/dtheta) and velocities
            L_l, L_t, L_s, L_f, heel = geo[0, j], geo[1, j], geo[2, j], geo[3, j], geo[4, j]
            az = L_l * math.cos(q1) - L_t * math.cos(q2) - L_s * math.cos(q3)
            jq = ((-L_l * math.cos(q1), -L_l * math.sin(q1)), (L_t * math.cos(q2), L_t * math.sin(q2)),
                  (L_s * math.cos(q3), L_s * math.sin(q3)))
            pen = 0.0
            for k in range(2):
                s = -heel if k == 0 else L_f
                pz[k] = az - s * math.cos(q4)
                cx, cz = s * math.cos(q4), s * math.sin(q4)
                # d/dtheta_i = sum over q_m, m >= i (q = S theta)
                Jx[k, 3], Jy[k, 3] = cx, cz
                Jx[k, 2], Jy[k, 2] = cx + jq[2][0], cz + jq[2][1]
                Jx[k, 1], Jy[k, 1] = Jx[k, 2] + jq[1][0], Jy[k, 2] + jq[1][1]
                Jx[k, 0], Jy[k, 0] = Jx[k, 1] + jq[0][0], Jy[k, 1] + jq[0][1]
                vx[k] = Jx[k, 0] * thetad[0, j] + Jx[k, 1] * thetad[1, j] + Jx[k, 2] * thetad[2, j] \
                    + Jx[k, 3] * thetad[3, j]
                vz[k] = Jy[k, 0] * thetad[0, j] + Jy[k, 1] * thetad[1, j] + Jy[k, 2] * thetad[2, j] \
                    + Jy[k, 3] * thetad[3, j]
                pen = max(pen, -pz[k])
            sig[10, j] = pen
            fz0, fz1 = 0.0, 0.0
            mu_g = ground[2, j]
            s0 = -mu_g * (1.0 if vx[0] > 0.0 else (-1.0 if vx[0] < 0.0 else 0.0))  # friction per unit F_z
            s1 = -mu_g * (1.0 if vx[1] > 0.0 else (-1.0 if vx[1] < 0.0 else 0.0))
            if pen > 0.0:
                k_g, v_g = ground[0, j], ground[1, j]
                # force directions g = J_y^T + s J_x^T, x = M^-1 g, A = J_y x, a0 = J_y M^-1 (Q - b)
                for i in range(4):
                    g0[i] = Jy[0, i] + s0 * Jx[0, i]
                    g1[i] = Jy[1, i] + s1 * Jx[1, i]
                    Mj[i, 0], Mj[i, 1], Mj[i, 2], Mj[i, 3] = M[i, 0, j], M[i, 1, j], M[i, 2, j], M[i, 3, j]
                r[0], r[1], r[2], r[3] = Q0 - bias[0, j], Q1 - bias[1, j], Q2 - bias[2, j], Q3 - bias[3, j]
                solve(Mj, g0, low, x0)
                solve(Mj, g1, low, x1)
                solve(Mj, r, low, y)
                a0 = Jy[0, 0] * y[0] + Jy[0, 1] * y[1] + Jy[0, 2] * y[2] + Jy[0, 3] * y[3]
                a1 = Jy[1, 0] * y[0] + Jy[1, 1] * y[1] + Jy[1, 2] * y[2] + Jy[1, 3] * y[3]
                A00 = Jy[0, 0] * x0[0] + Jy[0, 1] * x0[1] + Jy[0, 2] * x0[2] + Jy[0, 3] * x0[3]
                A01 = Jy[0, 0] * x1[0] + Jy[0, 1] * x1[1] + Jy[0, 2] * x1[2] + Jy[0, 3] * x1[3]
                A10 = Jy[1, 0] * x0[0] + Jy[1, 1] * x0[1] + Jy[1, 2] * x0[2] + Jy[1, 3] * x0[3]
                A11 = Jy[1, 0] * x1[0] + Jy[1, 1] * x1[1] + Jy[1, 2] * x1[2] + Jy[1, 3] * x1[3]
                d0, d1 = max(-pz[0], 0.0), max(-pz[1], 0.0)
                c0, c1 = k_g * d0 / v_g, k_g * d1 / v_g
                b0 = k_g * d0 - c0 * (vz[0] + h * a0)
                b1 = k_g * d1 - c1 * (vz[1] + h * a1)
                on0, on1 = d0 > 0.0, d1 > 0.0
                f0, f1 = 0.0, 0.0
                for _ in range(2):  # drop a point that would pull, then solve again
                    if on0 and on1:
                        m00, m01 = 1.0 + h * c0 * A00, h * c0 * A01
                        m10, m11 = h * c1 * A10, 1.0 + h * c1 * A11
                        det = m00 * m11 - m01 * m10
                        f0, f1 = (m11 * b0 - m01 * b1) / det, (m00 * b1 - m10 * b0) / det
                    elif on0:
                        f0, f1 = b0 / (1.0 + h * c0 * A00), 0.0
                    elif on1:
                        f0, f1 = 0.0, b1 / (1.0 + h * c1 * A11)
                    else:
                        f0, f1 = 0.0, 0.0
                    if f0 >= 0.0 and f1 >= 0.0:
                        break
                    on0, on1 = on0 and f0 >= 0.0, on1 and f1 >= 0.0
                fz0, fz1 = max(f0, 0.0), max(f1, 0.0)
            fx0, fx1 = s0 * fz0, s1 * fz1
            sig[6, j], sig[7, j], sig[8, j], sig[9, j] = fx0, fz0, fx1, fz1
            qfrc[0, j] = Q0 + Jx[0, 0] * fx0 + Jy[0, 0] * fz0 + Jx[1, 0] * fx1 + Jy[1, 0] * fz1
            qfrc[1, j] = Q1 + Jx[0, 1] * fx0 + Jy[0, 1] * fz0 + Jx[1, 1] * fx1 + Jy[1, 1] * fz1
            qfrc[2, j] = Q2 + Jx[0, 2] * fx0 + Jy[0, 2] * fz0 + Jx[1, 2] * fx1 + Jy[1, 2] * fz1
            qfrc[3, j] = Q3 + Jx[0, 3] * fx0 + Jy[0, 3] * fz0 + Jx[1, 3] * fx1 + Jy[1, 3] * fz1
            if active[j]:
                for i in range(3):
                    motor_e[i, j] += h * abs(T_motor[i, j] * phid[i]) / efficiency
                for g in range(6 if fatigue else 0):
                    mu[g, j] = mu_inf[g, j] + (mu[g, j] - mu_inf[g, j]) * decay[g, j]
                    mu_stance[g, j] = 1.0 + (mu_stance[g, j] - 1.0) * decay_stance[g, j]

    forces_into = compile(forces_into)

    def forces(theta, thetad, M, bias, active, tau_w, T_motor, u, mu, tau_d, P, C, geo, ground, h,
               mu_inf, decay, decay_stance, mu_stance, fatigue, efficiency, locked, lock_angle, clutch, qfrc, sig,
               motor_e):
        forces_into(theta, thetad, M, bias, active, tau_w, T_motor, u, mu, tau_d, P, C, geo, ground, h, mu_inf,
                    decay, decay_stance, mu_stance, fatigue, efficiency, locked, lock_angle, clutch, qfrc, sig,
                    motor_e, np.empty(FORCE_WORK), np.empty((4, 4, 4)))

    return compile(forces), forces_into


FORCE_WORK = 39
"""Scratch numbers :func:`make_force_kernel`'s ``forces_into`` uses."""


def foot_points(theta: np.ndarray, geo: np.ndarray) -> np.ndarray:
    """Heel and toe ``(x, z)`` (m) of hinge angles ``theta (4, N)``: ``(2, 2, N)``, the kernel's formula."""
    q = np.cumsum(theta, axis=0)
    ax = -geo[0] * np.sin(q[0]) + geo[1] * np.sin(q[1]) + geo[2] * np.sin(q[2])
    az = geo[0] * np.cos(q[0]) - geo[1] * np.cos(q[1]) - geo[2] * np.cos(q[2])
    q4 = q[3] + 0.5 * math.pi
    return np.stack([np.stack([ax + s * np.sin(q4), az - s * np.cos(q4)]) for s in (-geo[4], geo[3])])


MAX_ACCELERATION = 1e10
"""Bigger (or non-finite) accelerations count as unstable, MuJoCo's ``mjMAXVAL`` test (``mjWARN_BADQACC``)."""


def make_step_kernel(forces: Callable[..., None], mass_and_bias: Callable[..., None],
                     solve_spd: Callable[..., None], steady: Callable[..., float], power: Callable[..., float],
                     compile: Callable) -> Callable[..., None]:
    """The whole control step in one call: the stimulation's energy (``fes_e``, both conventions of
    :func:`.gait_actuators.fes_power_W`) and the fatigue targets and decay factors of the held
    stimulation, then ``substeps`` steps of MuJoCo's semi-implicit Euler (``qd += h qdd``, then
    ``q += h qd``), each evaluating ``M`` and ``C qd + G`` at its start from the column's segment
    table, the forces of :func:`make_force_kernel` from them, and ``qdd = M^-1 (qfrc - C qd - G)``.
    A column whose accelerations turn unstable stops where it is and is flagged in ``bad``."""

    def control_step(substeps, tables, gravity, theta, thetad, M, bias, active, tau_w, T_motor, u, mu, tau_d,
                     P, C, geo, ground, h, fat, stim, f_s, w_p, dt, mu_stance, fatigue, efficiency, locked,
                     lock_angle, clutch, qfrc, sig, motor_e, fes_e, pen_max, bad):
        n, nq, n_seg = theta.shape[1], theta.shape[0], tables.shape[1]
        ws = (np.zeros((6, n_seg)), np.zeros((2, nq)), np.zeros((nq, nq)), np.zeros(nq), np.zeros((nq, nq)),
              np.zeros(nq))
        q, qd, qdd = np.empty(nq), np.empty(nq), np.empty(nq)
        work, mat = np.empty(FORCE_WORK), np.empty((4, 4, 4))
        n_g = u.shape[0]
        mu_inf, decay, decay_stance = np.ones((n_g, n)), np.ones((n_g, n)), np.ones((n_g, n))
        for j in range(n):
            e_rest, e_floor = 0.0, 0.0
            for g in range(n_g):
                a, T_f, T_r = u[g, j], fat[g, 0, j], fat[g, 1, j]
                mu_inf[g, j] = steady(a, T_f, T_r, fat[g, 2, j])
                decay[g, j] = math.exp(-(a / T_f + (1.0 - a) / T_r) * h)
                decay_stance[g, j] = math.exp(-h / T_r)
                p = power(a, stim[0, j], stim[1, j], stim[2, j], f_s, w_p)
                e_floor += p
                e_rest += p if a > 0.0 else 0.0
            fes_e[0, j], fes_e[1, j] = dt * e_rest, dt * e_floor
        run = active.copy()
        for _ in range(substeps):
            for j in range(n):
                for a in range(nq):
                    q[a], qd[a] = theta[a, j], thetad[a, j]
                mass_and_bias(tables[j], False, gravity[j], q, qd, ws)
                for a in range(nq):
                    bias[a, j] = ws[3][a]
                    for b in range(nq):
                        M[a, b, j] = ws[2][a, b]
            forces(theta, thetad, M, bias, run, tau_w, T_motor, u, mu, tau_d, P, C, geo, ground, h, mu_inf,
                   decay, decay_stance, mu_stance, fatigue, efficiency, locked, lock_angle, clutch, qfrc, sig, motor_e,
                   work, mat)
            for j in range(n):
                if not run[j]:
                    continue
                pen_max[j] = max(pen_max[j], sig[10, j])
                for a in range(nq):
                    qd[a] = qfrc[a, j] - bias[a, j]
                    for b in range(nq):
                        ws[2][a, b] = M[a, b, j]
                solve_spd(ws[2], qd, ws[4], qdd)
                ok = True
                for a in range(nq):
                    ok = ok and abs(qdd[a]) < MAX_ACCELERATION  # False for NaN too
                if not ok:
                    bad[j], run[j] = True, False
                    continue
                for a in range(nq):
                    thetad[a, j] += h * qdd[a]
                    theta[a, j] += h * thetad[a, j]

    return compile(control_step)


@kernel_factory
def gait_step_kernel() -> Callable[..., None]:
    """The compiled control step (numba only: without it MuJoCo steps the plant)."""
    from ._jit import njit
    from .planar.kernels import mass_and_bias, solve_spd
    return make_step_kernel(make_kernels("numba")[1], mass_and_bias, solve_spd, njit(steady_fatigue),
                            njit(pulse_power_W), njit)


@kernel_factory
def make_kernels(backend: str = "numba") -> tuple[Callable[..., None], Callable[..., None]]:
    """``(forces, forces_into)`` of :func:`make_force_kernel`: numba-compiled (``"numba"``) or plain
    Python on ``math`` (``"numpy"``)."""
    if backend == "numba":
        from ._jit import NUMBA_OPS, njit
        from .planar.kernels import solve_spd
        return make_force_kernel(NUMBA_OPS, njit, solve_spd)
    return make_force_kernel(MATH, _identity)


def gait_force_kernel(backend: str = "numba") -> Callable[..., None]:
    """The force kernel (one MuJoCo step's generalized force of every column)."""
    return make_kernels(backend)[0]
