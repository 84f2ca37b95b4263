"""Ch. 5 adaptive admittance control of the split-crank FES cycle (seed 001).

Cousin 2019, ch. 5.1. Each side ``s`` in {R, L} of the split crank has its own admittance filter,
driven by its own power meter, and its own motor and muscles; the motors track the *average*
admitted trajectory of the two sides, which keeps the pedals 180 deg apart (ch. 5.3.2)::

    tau_s - tau_d = M_d q_a,s_ddot + B_d q_a,s_dot                                       (5-6)
    Xi = (q_a,L + q_a,R) / 2                                                              (ch. 5.3.2)
    xi_s = Xi + q_d,s - q_s,   psi_s = xi_s_dot + beta xi_s                              (5-7), (5-8)
    phi_s = [xi_s, psi_s, Xi_dot]
    u_e,s = (Y_s theta_hat_s + k5 psi_s + (k6 + k7 |phi_s| + k8 |u_M,s|) sgn(psi_s)) / B_e      (5-11)
    theta_hat_s_dot = proj(Gamma Y_s^T psi_s)                                             (5-12)
    e_s = q_d,s - q_s,   r_s = e_s_dot + alpha e_s,   z_s = [e_s, r_s]                   (5-1), (5-2)
    u_M,s = (k1 r_s + (k2 + k3 |z_s| + k4 |z_s|^2) sgn(r_s)) / B_M                        (5-4)

``q_d,R = q_d`` (the task's crank-angle reference) and ``q_d,L = q_d + pi`` (plus the whole turns
that match the left crank's unwrapped angle at reset). The muscles of side ``s`` (RQ, RH, RG or LQ,
LH, LG) take ``pw_m = k_m sigma_m u_M,s``.

Regression (Property 5.1; the text gives ``Y`` in R^{1x8} without its entries). With
``a = Xi_ddot + q_d_ddot + beta psi - beta^2 xi`` and ``v = Xi_dot + q_d_dot + beta xi``, (5-10)
is ``Y theta = M(q) a + V(q, q_dot) v + G(q) + b_c q_dot`` (``Xi_dot + q_d_dot - psi + beta xi =
q_dot``). One leg on its own crank has an inertia dominated by its second harmonic and a gravity
torque by its first (spec sec. 11), so the side's terms are expanded as

    M = m0 + m_c2 cos 2q + m_s2 sin 2q,   V = M'(q) q_dot / 2 (Property 2.7),
    G = g_c1 cos q + g_s1 sin q + g_c2 cos 2q + g_s2 sin 2q,
    theta = [m0, m_c2, m_s2, b_c, g_c1, g_s1, g_c2, g_s2],
    Y = [a, a cos 2q - q_dot v sin 2q, a sin 2q + q_dot v cos 2q, q_dot, cos q, sin q, cos 2q, sin 2q].

The harmonics of the (state-dependent) elastic passive torque ``P`` are the same functions of ``q``,
so the ``g`` entries absorb them too. ``Gamma = 0.1 diag(3.15, 3.15, 1.05, 2.10, 5.25, 5.25, 1.05,
0.63)`` (ch. 5.3.2) is applied in this order, so the largest gains act on the first gravity
harmonic. ``proj`` keeps each estimate in a box (:data:`THETA_BOUNDS`, physically generous bounds
from Properties 2.1-2.5 and spec sec. 11); for a box the projection of [119, sec. 4.4] reduces to
clipping the Euler-integrated estimate. ``theta_hat(0) = 0``, so Protocol B (``Gamma = 0``,
``adaptation=False``) is the same law without feedforward.

Gains default to ch. 5.3.2 (``k1 = 4`` and ``alpha = 2.5`` inside the text's ranges, ``k5 = 10``
and ``beta = 0.2`` at their upper ends). ``k8 |u_M|`` uses the (5-4) output as written, not the
saturated pulse width: it grows with the accumulated position error and then acts as a strong
switching term (with the saturated command instead Protocol B drifted, ``LEARNED.md``). Choices shared
with :mod:`baselines.admittance` (``B_M`` in N m/us, exact filter discretization, motor-only ramp
with ``Xi = 0`` and frozen estimates until the FES start, ``tau_d`` from the task else 0.5 N m,
P1's value) apply here too; ``pw_max`` defaults to P1's comfort saturation, 130 us (Fig. 5-2).

``stats`` reports the admitted cadence error ``xi_s_dot`` per side (RPM), whose standard deviation
adaptation reduced in Table 5-1. The admitted cadence first sags below the desired one: the time
average of one leg's power-meter torque is pulled down when the cadence ripples with the leg's
gravity (slow while lifting), and the gravity feedforward learned by (5-12) removes most of that
ripple. Results against Table 5-1: ``REPRODUCTION.md``, "Cousin ch. 5".
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.units import RPM_PER_RAD_S
from fes_gym.validation import check_number

from .admittance import (
    AdmittanceFilter,
    AdmittancePolicy,
    check_vector,
    desired_torque,
    fes_enabled,
    robust_cadence_law,
    sgn,
    stimulation_regions,
    task_admittance,
)

GAMMA_CH5 = (0.315, 0.315, 0.105, 0.210, 0.525, 0.525, 0.105, 0.063)
"""``Gamma`` of ch. 5.3.2, ``0.1 diag(3.15, 3.15, 1.05, 2.10, 5.25, 5.25, 1.05, 0.63)``."""
THETA_NAMES = ("m0", "m_c2", "m_s2", "b_c", "g_c1", "g_s1", "g_c2", "g_s2")
THETA_BOUNDS = ((0.0, 2.0), (-1.0, 1.0), (-1.0, 1.0), (0.0, 2.0),
                (-30.0, 30.0), (-30.0, 30.0), (-30.0, 30.0), (-30.0, 30.0))
"""Projection box of each estimate (kg m^2, kg m^2, kg m^2, N m s/rad, then N m)."""


def split_regressor(q: float, q_dot: float, a: float, v: float) -> np.ndarray:
    """``Y`` of one side (module docstring), shape (8,)."""
    c1, s1 = math.cos(q), math.sin(q)
    c2, s2 = c1 * c1 - s1 * s1, 2.0 * s1 * c1
    return np.array([a, a * c2 - q_dot * v * s2, a * s2 + q_dot * v * c2, q_dot, c1, s1, c2, s2])


class AdaptiveAdmittance(AdmittancePolicy):
    """Ch. 5 adaptive admittance (5-6)-(5-12) with per-side cadence control (5-4), split crank.

    For ``fes_gym/SplitCrankCycle-v0``. See the module docstring for the laws and choices.

    Args:
        B_d, M_d: admittance damping (N m s/rad) and inertia (N m s^2/rad); ``None``: the task's,
            else ch. 5.3.2's 1 and 2.
        tau_d: desired interaction torque per side (N m); ``None``: the task's, else 0.5.
        k1, k2, k3, k4, alpha: muscle law (5-4), ch. 5.3.2: k1 in [3, 5.5], 0.1, 0.1, 0.1,
            alpha in [2, 3.5].
        k5, k6, k7, k8, beta: motor law (5-11), ch. 5.3.2: k5 in [5, 10], 0.001 (x3),
            beta in [0.1, 0.2].
        gamma: the 8 diagonal entries of ``Gamma`` (order :data:`THETA_NAMES`).
        adaptation: ``False`` sets ``Gamma = 0`` (Protocol B of ch. 5.3.2).
        theta_bounds: projection box, 8 pairs ``(low, high)``.
        B_M: lumped muscle control effectiveness (N m/us), as in :mod:`baselines.admittance`.
        k_m: muscle gains of (2-5) (scalar or 6 values).
        pw_max: comfort saturation of the pulse width (us); default 130, P1's (Fig. 5-2).
        b_e: motor constant per side (N m/A); ``None``: the env's ``K_m``, else 0.93.

    ``stats`` (arrays, one entry per :meth:`act`): ``time``, ``cadence_error_rpm_R/_L``
    (``q_d_dot - q_s_dot``), ``admitted_cadence_rpm`` (``q_d_dot + Xi_dot``, common to both sides),
    ``admitted_cadence_error_rpm_R/_L`` (``xi_s_dot``), ``motor_current_R/_L`` (A, commands before
    saturation), ``u_M_R/_L`` (us, before saturation), ``theta_hat_R/_L`` (shape (n, 8)),
    ``phase_deg`` (``q_L - q_R``, deg), ``fes``.
    """

    name = "adaptive_admittance"
    motors = (2,)

    def __init__(self, B_d: float | None = None, M_d: float | None = None, tau_d: float | None = None,
                 k1: float = 4.0, k2: float = 0.1, k3: float = 0.1, k4: float = 0.1, alpha: float = 2.5,
                 k5: float = 10.0, k6: float = 0.001, k7: float = 0.001, k8: float = 0.001, beta: float = 0.2,
                 gamma: Sequence[float] = GAMMA_CH5, adaptation: bool = True,
                 theta_bounds: Sequence[Sequence[float]] = THETA_BOUNDS, B_M: float = 1.0,
                 k_m: Any = 1.0, pw_max: float = 130.0, b_e: float | None = None) -> None:
        self._check_muscle_config(M_d, tau_d, B_M, k_m, pw_max, b_e)
        self.B_d = None if B_d is None else check_number(B_d, "B_d", 0.0, low_open=True)
        self.k1, self.alpha = check_number(k1, "k1", 0.0, low_open=True), check_number(alpha, "alpha", 0.0, low_open=True)
        self.k2, self.k3, self.k4 = (check_number(v, n, 0.0) for n, v in (("k2", k2), ("k3", k3), ("k4", k4)))
        self.k5, self.beta = check_number(k5, "k5", 0.0, low_open=True), check_number(beta, "beta", 0.0, low_open=True)
        self.k6, self.k7, self.k8 = (check_number(v, n, 0.0) for n, v in (("k6", k6), ("k7", k7), ("k8", k8)))
        self.gamma = check_vector("gamma", gamma, len(THETA_NAMES))
        self._check_adaptation(adaptation, theta_bounds, len(THETA_NAMES))

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        M_d, B_d, _ = task_admittance(description, self.M_d, self.B_d, 0.0, (2.0, 1.0, 0.0))
        self.filters = (AdmittanceFilter(M_d, B_d, self.dt), AdmittanceFilter(M_d, B_d, self.dt))
        self.theta_hat = [np.zeros(len(THETA_NAMES)), np.zeros(len(THETA_NAMES))]
        self._Gamma = self.gamma if self.adaptation else np.zeros(len(THETA_NAMES))
        self._offset_L: float | None = None
        self._log: dict[str, list] = {k: [] for k in (
            "time", "cadence_error_rpm_R", "cadence_error_rpm_L", "admitted_cadence_rpm",
            "admitted_cadence_error_rpm_R", "admitted_cadence_error_rpm_L", "motor_current_R",
            "motor_current_L", "u_M_R", "u_M_L", "theta_hat_R", "theta_hat_L", "phase_deg", "fes")}

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        q_d, q_d_dot = float(info["crank_angle_reference"]), float(info["cadence_reference"])
        q_d_ddot = float(info.get("cadence_reference_dot", 0.0))
        qs = (float(info["crank_angle_R"]), float(info["crank_angle_L"]))
        qds = (float(info["cadence_R"]), float(info["cadence_L"]))
        taus = (float(info["rider_torque_R"]), float(info["rider_torque_L"]))
        if self._offset_L is None:
            # left reference q_d + pi plus the whole turns of the left crank's unwrapped angle
            self._offset_L = math.pi + 2.0 * math.pi * round((qs[1] - qs[0] - math.pi) / (2.0 * math.pi))
        fes = fes_enabled(info, self.description)
        tau_d = desired_torque(self.tau_d, info)
        e_taus = [tau - tau_d for tau in taus]                                         # (5-6)
        fR, fL = self.filters
        if fes:
            Xi = 0.5 * (fR.q_a + fL.q_a)
            Xi_dot = 0.5 * (fR.q_a_dot + fL.q_a_dot)
            Xi_ddot = 0.5 * (fR.acceleration(e_taus[0]) + fL.acceleration(e_taus[1]))
        else:
            Xi = Xi_dot = Xi_ddot = 0.0
        sigma = stimulation_regions(info)
        pw = np.zeros(6)
        currents, xi_dots, u_Ms = [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]
        for s in (0, 1):
            qd_s = q_d + (self._offset_L if s else 0.0)
            q, q_dot = qs[s], qds[s]
            u_M = 0.0
            if fes:
                bracket, _ = robust_cadence_law(qd_s - q, q_d_dot - q_dot, self.alpha, self.k1, self.k2,
                                                self.k3, self.k4)
                u_M = bracket / self.B_M                                               # (5-4)
            xi = Xi + qd_s - q                                                         # (5-7)
            xi_dot = Xi_dot + q_d_dot - q_dot
            psi = xi_dot + self.beta * xi                                              # (5-8)
            a = Xi_ddot + q_d_ddot + self.beta * psi - self.beta ** 2 * xi
            v = Xi_dot + q_d_dot + self.beta * xi
            Y = split_regressor(q, q_dot, a, v)
            n_phi = math.sqrt(xi * xi + psi * psi + Xi_dot * Xi_dot)
            torque = float(Y @ self.theta_hat[s]) + self.k5 * psi + \
                (self.k6 + self.k7 * n_phi + self.k8 * abs(u_M)) * sgn(psi)
            currents[s] = torque / self.be                                             # (5-11)
            if fes:                                                                    # (5-12)
                th = self.theta_hat[s] + self.dt * self._Gamma * Y * psi
                self.theta_hat[s] = np.minimum(np.maximum(th, self.theta_low), self.theta_high)
            pw[3 * s:3 * s + 3] = self.k_m[3 * s:3 * s + 3] * sigma[3 * s:3 * s + 3] * u_M
            xi_dots[s], u_Ms[s] = xi_dot, u_M
        if fes:
            fR.advance(e_taus[0])
            fL.advance(e_taus[1])
        log = self._log
        log["time"].append(float(info["time"]))
        for s, side in enumerate("RL"):
            log[f"cadence_error_rpm_{side}"].append((q_d_dot - qds[s]) * RPM_PER_RAD_S)
            log[f"admitted_cadence_error_rpm_{side}"].append(xi_dots[s] * RPM_PER_RAD_S)
            log[f"motor_current_{side}"].append(currents[s])
            log[f"u_M_{side}"].append(u_Ms[s])
            log[f"theta_hat_{side}"].append(self.theta_hat[s].copy())
        log["admitted_cadence_rpm"].append((q_d_dot + Xi_dot) * RPM_PER_RAD_S)
        log["phase_deg"].append(math.degrees(qs[1] - qs[0]))
        log["fes"].append(fes)
        return self.to_physical_action(np.clip(pw, 0.0, self.pw_max), currents)

    @property
    def stats(self) -> dict[str, Any]:
        return {k: np.asarray(v) for k, v in getattr(self, "_log", {}).items()}
