"""Force laws of the sit-to-stand plant, written once for floats (numba), numpy and casadi.

:func:`make_laws` builds them over an :class:`~fes_gym.physiology.Ops` backend: the numba kernel of
the envs (:data:`fes_gym.plants._jit.NUMBA_OPS`), numpy columns (the numpy backend) and casadi
symbols (the twin, optimizers and model-based controllers) all evaluate the same source, so MuJoCo
(which receives the result as ``qfrc_applied``) and the casadi twin see the same forces.

Anatomical angles follow ``shared/spec/sit_to_stand.md`` sec. 2 (ankle dorsiflexion, knee flexion,
hip flexion; positive from standing); a joint moment is positive in its angle's direction. The
laws (``p`` is a subject's parameter vector in :data:`~.sit_to_stand_params.NAMES` order, one leg's
values for the per-leg quantities):

* seat (spec sec. 5.2): ``F_n = max(k (h - z) (1 - z'/v), 0)`` while the hip point is below the seat
  surface ``h = h_seat - h_ankle``, friction ``F_t = -mu F_n tanh(x'/v_slip)``; ``F_n = 0`` is seat-off;
* handle (spec sec. 5.3 model b): a push-only spring-damper from the walker handle to the shoulder,
  ``F = clip(k (l0 - l) - c l', 0, cap)`` while ``l < l0``, along the handle -> shoulder line; ``cap``
  (N) is the handle-force bound;
* passive moments, per leg and doubled: the d-form of seed 002 eq. 4.2 (resisting); the ankle adds
  the orthosis ``k_afo phi_a + b_afo phi_a'`` (both legs);
* quadriceps per leg (spec sec. 6.2): ``psi(phi_k) eta(phi_k') a mu`` from
  :func:`fes_gym.physiology.make_torque_functions` (``quadratic_capped``), a knee *extension* moment;
* knee motor per leg: a torque source (N m); hip motor per leg: ``K_m i``, with no driving torque in
  the direction of motion beyond ``omega_max`` (30 rpm; saturation reported as ``hip_speed_limited``);
* muscle states per leg: activation ``a' = (u - a)/T_a`` (seed 000 eq. 2.6) and fatigue
  ``mu' = (mu_min - mu) a/T_f + (1 - mu)(1 - a)/T_r`` (seed 002 eq. 5.25 with the activation, as
  :func:`fes_gym.physiology.fatigue_rate`), each leg with its own ``T_f``, ``T_r`` (M20 Table 5).
  The simulation advances them over a substep ``h`` with the exact activation under held
  stimulation and the exact fatigue under the substep's mean activation (second order);
* electrical power (spec sec. 8): motors ``|tau omega| / eta``, stimulation ``(f w I)^2 R``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

from fes_gym.physiology import Ops, activation_rate, fatigue_rate, make_torque_functions, steady_fatigue
from fes_gym.units import A_PER_MA, S_PER_US

from .sit_to_stand_params import NAMES

I = {name: k for k, name in enumerate(NAMES)}  # noqa: E741  (row of each parameter)
SIGN = (-1.0, 1.0, -1.0)
"""Anatomical angle = ``SIGN * hinge`` (ankle, knee, hip): the core's hinges turn counter-clockwise
with x forward, so forward tilt of a link is a negative hinge angle."""
DIAGNOSTICS = ("seat_Fx", "seat_Fz", "handle_Fx", "handle_Fz", "fes_torque_L", "fes_torque_R",
               "knee_motor_torque_L", "knee_motor_torque_R", "hip_motor_torque_L", "hip_motor_torque_R",
               "passive_ankle", "passive_knee", "passive_hip", "com_x", "com_z", "com_vx", "com_vz")
"""What :func:`make_laws`'s ``forces`` reports beside the generalized force (N, N m; the centre of
mass in m and m/s relative to the ankle)."""


def _identity(f: Callable) -> Callable:
    return f


class Laws(NamedTuple):
    forces: Callable[..., tuple]
    """``forces(q, qd, X, U, d, p, cap)`` -> ``(Q0, Q1, Q2, *DIAGNOSTICS)``."""
    kinematics: Callable[..., tuple]
    """``kinematics(q, qd, p)`` -> hip ``(x, z, x', z')``, shoulder ``(x, z, x', z')``, their Jacobians
    (6 each, the x row then the z row) and the centre of mass ``(x, z, x', z')``."""
    muscle_step: Callable[..., tuple]
    """``muscle_step(X, U, h, p, fatigue)`` -> ``(a_L, a_R, mu_L, mu_R)`` after ``h`` s."""
    muscle_rates: Callable[..., tuple]
    """``muscle_rates(X, U, p, fatigue)`` -> time derivatives of ``(a_L, a_R, mu_L, mu_R)``."""
    motor_power: Callable[..., Any]
    """``motor_power(tau, omega, p)``: electrical power ``|tau omega| / eta`` (W; no regeneration
    credit, spec sec. 6.1)."""
    stimulation_power: Callable[..., Any]
    """``stimulation_power(u, p, floor)``: one channel's ``(f w I)^2 R`` (W, spec sec. 8) with ``I =
    I_t + u (I_s - I_t)`` mA for ``u > 0``; at ``u = 0`` the channel is off (0 W) unless ``floor``
    (the stimulator held at threshold, ``I = I_t``)."""


def make_laws(ops: Ops, compile: Callable = _identity) -> Laws:
    """The laws over backend ``ops``; ``compile`` (identity or numba's njit) is applied to each.

    Arguments of ``forces`` are indexable by position: ``q``, ``qd`` the hinge coordinates and
    rates (ankle, knee, hip); ``X = (a_L, a_R, mu_L, mu_R)``; ``U = (u_L, u_R, tau_knee_L,
    tau_knee_R, i_hip_L, i_hip_R)`` (stimulation in [0, 1], knee motor N m, hip current A);
    ``d`` the disturbance moments (N m, anatomical); ``p`` the parameters; ``cap`` the handle bound
    (N).

    The contact points' positions and Jacobians come from ``kinematics``, the closed form of the
    planar core's chain (:mod:`fes_gym.plants.planar.tree`: each link's "up" axis turned by its
    absolute angle, ``(-sin phi, cos phi)``), so that one compiled call per substep computes
    every force; the plant's tests hold it to the core's MuJoCo sites and casadi twin (1e-12).
    """
    sin, cos = ops.sin, ops.cos
    exp, tanh, fmax, fmin, where = ops.exp, ops.tanh, ops.fmax, ops.fmin, ops.where
    gain = make_torque_functions("quadratic_capped", ops, compile).gain
    steady = compile(steady_fatigue)
    act_rate, fat_rate = compile(activation_rate), compile(fatigue_rate)
    iK = {j: I[f"{j}_phi0"] for j in ("ankle", "knee", "hip")}
    k_ank, k_kne, k_hip = iK["ankle"], iK["knee"], iK["hip"]
    i_hs, i_ha, i_ks, i_kv, i_mus, i_vs = I["h_seat"], I["h_ankle"], I["k_seat"], I["v_seat"], I["mu_seat"], I["v_slip"]
    i_hx, i_hz, i_l0, i_ka, i_ca = I["handle_x"], I["handle_z"], I["arm_length"], I["k_arm"], I["c_arm"]
    i_c = I["c0"]
    i_afo_k, i_afo_b = I["k_afo"], I["b_afo"]
    i_km, i_wmax = I["hip_Km"], I["hip_omega_max"]
    i_ta, i_tfl, i_trl, i_tfr, i_trr, i_mumin = I["T_a"], I["T_f_L"], I["T_r_L"], I["T_f_R"], I["T_r_R"], I["mu_min"]

    def passive(phi, phid, p, k):
        return (p[k + 1] * (phi - p[k]) + p[k + 2] * phid + p[k + 3] * exp(p[k + 4] * phi)
                - p[k + 5] * exp(p[k + 6] * phi))

    passive = compile(passive)

    def hip_motor(i, omega, p):
        tau = p[i_km] * i
        over = (tau * omega > 0.0) * (omega * omega > p[i_wmax] * p[i_wmax])
        return where(over, 0.0 * tau, tau)

    hip_motor = compile(hip_motor)

    def quad(phi_k, phid_k, a, mu, p):
        c = (p[i_c], p[i_c + 1], p[i_c + 2], p[i_c + 3], p[i_c + 4])
        return gain(phi_k, phid_k, c) * a * mu

    quad = compile(quad)

    i_l1, i_l2, i_l3 = I["L_shank"], I["L_thigh"], I["L_hat"]
    i_c1, i_c2, i_c3 = I["com_shank"], I["com_thigh"], I["com_hat"]
    i_m1, i_m2, i_m3 = I["m_shank"], I["m_thigh"], I["m_hat"]

    def kinematics(q, qd, p):
        p1 = q[0]
        p2 = p1 + q[1]
        p3 = p2 + q[2]
        w1 = qd[0]
        w2 = w1 + qd[1]
        w3 = w2 + qd[2]
        s1, c1, s2, c2, s3, c3 = sin(p1), cos(p1), sin(p2), cos(p2), sin(p3), cos(p3)
        l1, l2, l3 = p[i_l1], p[i_l2], p[i_l3]
        # d(point)/d(phi_i) of each link's direction (-sin, cos) is (-cos, -sin)
        hx, hz = -l1 * s1 - l2 * s2, l1 * c1 + l2 * c2
        sx, sz = hx - l3 * s3, hz + l3 * c3
        jh = (-l1 * c1 - l2 * c2, -l2 * c2, 0.0 * c2, -l1 * s1 - l2 * s2, -l2 * s2, 0.0 * s2)
        js = (jh[0] - l3 * c3, jh[1] - l3 * c3, -l3 * c3, jh[3] - l3 * s3, jh[4] - l3 * s3, -l3 * s3)
        hip = (hx, hz, -l1 * c1 * w1 - l2 * c2 * w2, -l1 * s1 * w1 - l2 * s2 * w2)
        sh = (sx, sz, hip[2] - l3 * c3 * w3, hip[3] - l3 * s3 * w3)
        m1, m2, m3 = p[i_m1], p[i_m2], p[i_m3]
        a1, a2, a3 = p[i_c1], p[i_c2], p[i_c3]
        kx, kz = -l1 * s1, l1 * c1
        kvx, kvz = -l1 * c1 * w1, -l1 * s1 * w1
        mx = m1 * (-a1 * s1) + m2 * (kx - a2 * s2) + m3 * (hx - a3 * s3)
        mz = m1 * (a1 * c1) + m2 * (kz + a2 * c2) + m3 * (hz + a3 * c3)
        mvx = m1 * (-a1 * c1 * w1) + m2 * (kvx - a2 * c2 * w2) + m3 * (hip[2] - a3 * c3 * w3)
        mvz = m1 * (-a1 * s1 * w1) + m2 * (kvz - a2 * s2 * w2) + m3 * (hip[3] - a3 * s3 * w3)
        m = m1 + m2 + m3
        return hip, sh, jh, js, (mx / m, mz / m, mvx / m, mvz / m)

    kinematics = compile(kinematics)

    def forces(q, qd, X, U, d, p, cap):
        hip, sh, jh, js, com = kinematics(q, qd, p)
        pa, pk, ph = -q[0], q[1], -q[2]
        va, vk, vh = -qd[0], qd[1], -qd[2]
        # seat at the hip point
        depth = fmax(p[i_hs] - p[i_ha] - hip[1], 0.0)
        fzs = fmax(p[i_ks] * depth * (1.0 - hip[3] / p[i_kv]), 0.0)
        fxs = -p[i_mus] * fzs * tanh(hip[2] / p[i_vs])
        # handle on the shoulder
        dx, dz = sh[0] - p[i_hx], sh[1] - p[i_hz]
        length = (dx * dx + dz * dz) ** 0.5
        rate = (dx * sh[2] + dz * sh[3]) / length
        push = fmin(fmax(p[i_ka] * (p[i_l0] - length) - p[i_ca] * rate, 0.0), cap)
        push = where(length < p[i_l0], push, 0.0 * push)
        fxh, fzh = push * dx / length, push * dz / length
        # joint moments (anatomical directions)
        pas_a = 2.0 * passive(pa, va, p, k_ank) + p[i_afo_k] * pa + p[i_afo_b] * va
        pas_k = 2.0 * passive(pk, vk, p, k_kne)
        pas_h = 2.0 * passive(ph, vh, p, k_hip)
        fes_l, fes_r = quad(pk, vk, X[0], X[2], p), quad(pk, vk, X[1], X[3], p)
        knee_l, knee_r = U[2], U[3]
        hip_l, hip_r = hip_motor(U[4], vh, p), hip_motor(U[5], vh, p)
        m_a = -pas_a + d[0]
        m_k = -pas_k - fes_l - fes_r + knee_l + knee_r + d[1]
        m_h = -pas_h + hip_l + hip_r + d[2]
        q0 = -m_a + jh[0] * fxs + jh[3] * fzs + js[0] * fxh + js[3] * fzh
        q1 = m_k + jh[1] * fxs + jh[4] * fzs + js[1] * fxh + js[4] * fzh
        q2 = -m_h + jh[2] * fxs + jh[5] * fzs + js[2] * fxh + js[5] * fzh
        return (q0, q1, q2, fxs, fzs, fxh, fzh, fes_l, fes_r, knee_l, knee_r, hip_l, hip_r, pas_a, pas_k, pas_h,
                com[0], com[1], com[2], com[3])

    def fatigue_over(mu, a, h, p, i_tf, i_tr):
        """``mu`` after ``h`` s of activation ``a`` (exact for constant ``a``)."""
        inf = steady(a, p[i_tf], p[i_tr], p[i_mumin])
        return inf + (mu - inf) * exp(-(a / p[i_tf] + (1.0 - a) / p[i_tr]) * h)

    fatigue_over = compile(fatigue_over)

    def muscle_step(X, U, h, p, fatigue):
        e = exp(-h / p[i_ta])
        a_l, a_r = U[0] + (X[0] - U[0]) * e, U[1] + (X[1] - U[1]) * e
        if not fatigue:
            return a_l, a_r, X[2], X[3]
        return a_l, a_r, fatigue_over(X[2], 0.5 * (X[0] + a_l), h, p, i_tfl, i_trl), \
            fatigue_over(X[3], 0.5 * (X[1] + a_r), h, p, i_tfr, i_trr)

    def muscle_rates(X, U, p, fatigue):
        da_l, da_r = act_rate(X[0], U[0], p[i_ta]), act_rate(X[1], U[1], p[i_ta])
        if fatigue:
            dmu_l = fat_rate(X[2], X[0], p[i_tfl], p[i_trl], p[i_mumin])
            dmu_r = fat_rate(X[3], X[1], p[i_tfr], p[i_trr], p[i_mumin])
        else:
            dmu_l, dmu_r = 0.0 * X[2], 0.0 * X[3]
        return da_l, da_r, dmu_l, dmu_r

    i_eta, i_it, i_is = I["motor_efficiency"], I["I_t"], I["I_s"]
    i_f, i_w, i_r = I["stim_frequency"], I["stim_pulse_width"], I["skin_resistance"]

    def motor_power(tau, omega, p):
        w = tau * omega
        return fmax(w, -w) / p[i_eta]

    def stimulation_power(u, p, floor):
        current_A = (p[i_it] + u * (p[i_is] - p[i_it])) * A_PER_MA
        if not floor:
            current_A = where(u > 0.0, current_A, 0.0 * current_A)
        charge = p[i_f] * p[i_w] * S_PER_US * current_A
        return charge * charge * p[i_r]

    return Laws(compile(forces), kinematics, compile(muscle_step), compile(muscle_rates), compile(motor_power),
                compile(stimulation_power))
