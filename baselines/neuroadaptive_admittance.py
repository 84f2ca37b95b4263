"""Ch. 6 neuroadaptive admittance control of the coupled FES cycle (seed 001).

Cousin 2019, ch. 6.1 (experiments on the single-crank cycle, ch. 6.4: ``fes_gym/Cycle-v0``). The
motor tracks the admitted trajectory with a gradient-adaptive feedforward ``Y theta_hat`` and a
neural-network estimate ``f_m_hat`` of the muscle control effectiveness, which lets the motor
compensate the torque the stimulation adds; the muscles run the robust cadence law::

    e = q_d - q,  r = e_dot + alpha e,  z = [e, r]
    u_M = (k1 r + (k2 + k3 |z| + k4 |z|^2) sgn(r)) / B_M                              (6-1)-(6-4)
    e_tau = tau - tau_d = M_d q_a_ddot + B_d q_a_dot + K_d q_a                         (6-6), (6-7)
    xi = q_a + q_d - q,  psi = xi_dot + beta xi,  zeta = [xi, psi],  phi = [xi, psi, q_a_dot]
    x_d = [1, sin^2(q_d + q_a), q_d_dot + q_a_dot]
    f_m_hat = W_hat^T rho(V_hat^T x_d),  rho = [1, softplus(.)_1..L],  L = 5             (6-13), (6-14)
    u_e = (Y theta_hat + k5 psi - f_m_hat u_M
           + (k6 + k7 |phi| + (k8 + k9 |zeta|) |u_M|) sgn(psi)) / B_e                    (6-16)
    theta_hat_dot = proj(Gamma_1 Y^T psi)                                              (6-19)
    W_hat_dot = proj(-Gamma_2 rho_hat u_M psi)                                         (6-20)
    V_hat_dot = proj(-Gamma_3 x_d u_M psi W_hat^T rho_hat')                            (6-21)

with ``|u_M| = (k1 |r| + k2 + k3 |z| + k4 |z|^2) / B_M`` (below 6-16). Defaults are ch. 6.3.2's:
``K_d = 0``, ``B_d = 2``, ``M_d = 2`` (used when the task publishes no admittance parameters),
``k1 in [2, 6]``, ``k2 = k3 = k4 = 0.1``, ``k5 = 4``, ``k6 = k7 = 0.01``, ``k8 = k9 = 0.001``,
``alpha in [1, 6]``, ``beta = 0.1``, ``Gamma_1 = gamma diag(0.175, 0.25, 0.125, 0.5, 1.25, 1.25,
0.05)``, ``gamma in [1, 2]``, ``Gamma_2 = 1e-6 diag(1.5, 1.0, 0.9, 0.75, 0.5, 2.0)``,
``Gamma_3 = diag(0.8, 4, 0.8)``, softplus activations, ``L = 5``. Protocol B (feedforward off)
is ``adaptation=False`` (all learning gains zero, estimates at their initial values).

Timing (ch. 6.3.2): the admittance filter and the motor law (6-16) run from ``t = 0`` ("enabled
for all time", so the passive rider's drag lowers the admitted cadence during the ramp); the
muscle law and the update laws (6-19)-(6-21) start with the FES (``info["fes_enabled"]``).

Choices where the text is silent:

* Regression ``Y`` (R^{1x7}, Property 5.1): with ``a = q_a_ddot + q_d_ddot + beta psi - beta^2 xi``
  and ``v = q_a_dot + q_d_dot + beta xi``, ``Y theta = M a + C v + G + b_c q_dot + f_c sgn(q_dot)``
  with ``M = m0 + m_c2 cos 2q + m_s2 sin 2q`` (the two legs half a turn apart leave only even
  harmonics), ``C = M'(q) q_dot / 2``, ``G = g_c2 cos 2q + g_s2 sin 2q`` and a Coulomb friction
  ``f_c`` of the trainer (spec sec. 9: "Coulomb-like at low speed") as the seventh parameter;
  ``theta = [m0, m_c2, m_s2, b_c, g_c2, g_s2, f_c]`` takes ``Gamma_1`` in this order.
* ``u_M`` in the NN terms of (6-16), (6-20), (6-21) is the command that can act, ``clip(u_M, 0,
  pw_max)`` in us (stimulation cannot be negative and is saturated for comfort), so ``f_m_hat``
  estimates N m of crank torque per us of pulse width; the robust term keeps the text's
  ``|u_M|``.
* Initial weights: ``W_hat(0) = 0`` (no compensation until learned; then also ``V_hat_dot = 0``
  until ``W_hat`` moves) and ``V_hat(0)`` with neuron ``i`` = ``softplus(6 (sin^2 - i/4))``,
  ``i = 0..4``: a softplus spline over the ``sin^2`` input, zero weight on the cadence input.
* ``proj``: each estimate is kept in a box (``theta_bounds``, ``w_max``, ``v_max``) by clipping the
  Euler-integrated update, the box form of the projection of [119, sec. 4.4].
* ``B_M`` in N m/us, exact filter discretization, ``tau_d`` from the task else 0.2 N m (P1).

``info["activation"]`` and ``info["fatigue"]`` are never read.

Results against Table 6-1: ``REPRODUCTION.md``, "Cousin ch. 6". ``f_m_hat`` drifts slightly
*negative*: stimulation raises the measured interaction torque, which advances the admitted trajectory, so
the tracking error ``psi`` correlates positively with ``u_M`` and (6-20) learns that stimulation
calls for more motor torque, not the muscles' true (positive) effectiveness; the text notes that
the estimates need not converge to true values.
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

N_NEURONS = 5  # L of ch. 6.3.2
GAMMA1_CH6 = (0.175, 0.25, 0.125, 0.5, 1.25, 1.25, 0.05)
"""``Gamma_1 / gamma`` of ch. 6.3.2."""
GAMMA2_CH6 = (1.5e-6, 1.0e-6, 0.9e-6, 0.75e-6, 0.5e-6, 2.0e-6)
GAMMA3_CH6 = (0.8, 4.0, 0.8)
THETA_NAMES = ("m0", "m_c2", "m_s2", "b_c", "g_c2", "g_s2", "f_c")
THETA_BOUNDS = ((0.0, 3.0), (-1.0, 1.0), (-1.0, 1.0), (0.0, 2.0), (-20.0, 20.0), (-20.0, 20.0), (0.0, 10.0))
"""Projection box (kg m^2 x3, N m s/rad, N m x3)."""
DEFAULT_TAU_D = 0.2  # N m, ch. 6.3.2 (P1, Table 6-1)


def coupled_regressor(q: float, q_dot: float, a: float, v: float) -> np.ndarray:
    """``Y`` of the coupled crank (module docstring), shape (7,)."""
    c2, s2 = math.cos(2.0 * q), math.sin(2.0 * q)
    return np.array([a, a * c2 - q_dot * v * s2, a * s2 + q_dot * v * c2, q_dot, c2, s2,
                     sgn(q_dot)])


def initial_hidden_weights() -> np.ndarray:
    """``V_hat(0)`` (3 x L): neuron ``i`` is ``softplus(6 (sin^2 - i/(L-1)))``."""
    centers = np.linspace(0.0, 1.0, N_NEURONS)
    return np.vstack([-6.0 * centers, np.full(N_NEURONS, 6.0), np.zeros(N_NEURONS)])


def softplus(x: np.ndarray) -> np.ndarray:
    """``ln(1 + exp(x))`` without overflow."""
    return np.logaddexp(0.0, x)


class NeuroadaptiveAdmittance(AdmittancePolicy):
    """Ch. 6 NN-adaptive admittance motor control (6-16)-(6-21) with cadence-controlled muscles (6-4).

    For ``fes_gym/Cycle-v0``. See the module docstring for the laws and the choices made.

    Args:
        M_d, B_d, K_d: admittance filter (6-7); ``None``: the task's, else 2, 2, 0 (ch. 6.3.2).
        tau_d: desired interaction torque (N m); ``None``: the task's, else 0.2.
        k1, k2, k3, k4, alpha: muscle law (6-4).
        k5, k6, k7, k8, k9, beta: motor law (6-16).
        gamma: scale of ``Gamma_1`` (ch. 6.3.2: [1, 2]).
        gamma1, gamma2, gamma3: diagonals of ``Gamma_1 / gamma`` (7), ``Gamma_2`` (6), ``Gamma_3`` (3).
        adaptation: ``False`` zeroes all learning gains (Protocol B).
        theta_bounds: projection box of ``theta_hat`` (7 pairs).
        w_max, v_max: bounds of ``|W_hat|`` (N m/us) and ``|V_hat|`` entries.
        B_M: lumped muscle control effectiveness (N m/us).
        k_m: muscle gains of (2-5).
        pw_max: comfort saturation of the pulse width (us).
        b_e: motor constant (N m/A); ``None``: the env's ``K_m``, else 0.93.

    ``stats`` (arrays, one entry per :meth:`act`): ``time``, ``cadence_error_rpm``,
    ``admitted_cadence_rpm`` (``q_d_dot + q_a_dot``), ``admitted_cadence_error_rpm`` (``xi_dot``),
    ``u_M`` (us, before saturation), ``motor_current`` (A, command before saturation), ``f_m_hat``
    (N m/us), ``theta_hat`` ((n, 7)), ``fes``.
    """

    name = "neuroadaptive_admittance"
    motors = (1,)

    def __init__(self, M_d: float | None = None, B_d: float | None = None, K_d: float | None = None,
                 tau_d: float | None = None, k1: float = 4.0, k2: float = 0.1, k3: float = 0.1,
                 k4: float = 0.1, alpha: float = 2.0, k5: float = 4.0, k6: float = 0.01, k7: float = 0.01,
                 k8: float = 0.001, k9: float = 0.001, beta: float = 0.1, gamma: float = 1.0,
                 gamma1: Sequence[float] = GAMMA1_CH6, gamma2: Sequence[float] = GAMMA2_CH6,
                 gamma3: Sequence[float] = GAMMA3_CH6, adaptation: bool = True,
                 theta_bounds: Sequence[Sequence[float]] = THETA_BOUNDS, w_max: float = 0.5,
                 v_max: float = 20.0, B_M: float = 1.0, k_m: Any = 1.0, pw_max: float = 110.0,
                 b_e: float | None = None) -> None:
        self._check_muscle_config(M_d, tau_d, B_M, k_m, pw_max, b_e)
        self.B_d = None if B_d is None else check_number(B_d, "B_d", 0.0, low_open=True)
        self.K_d = None if K_d is None else check_number(K_d, "K_d", 0.0)
        self.k1, self.alpha = check_number(k1, "k1", 0.0, low_open=True), check_number(alpha, "alpha", 0.0, low_open=True)
        self.k2, self.k3, self.k4 = (check_number(v, n, 0.0) for n, v in (("k2", k2), ("k3", k3), ("k4", k4)))
        self.k5, self.beta = check_number(k5, "k5", 0.0, low_open=True), check_number(beta, "beta", 0.0, low_open=True)
        self.k6, self.k7, self.k8, self.k9 = (check_number(v, n, 0.0) for n, v in
                                              (("k6", k6), ("k7", k7), ("k8", k8), ("k9", k9)))
        self.gamma = check_number(gamma, "gamma", 0.0)
        self.gamma1 = check_vector("gamma1", gamma1, len(THETA_NAMES))
        self.gamma2 = check_vector("gamma2", gamma2, N_NEURONS + 1)
        self.gamma3 = check_vector("gamma3", gamma3, 3)
        self._check_adaptation(adaptation, theta_bounds, len(THETA_NAMES))
        self.w_max = check_number(w_max, "w_max", 0.0, low_open=True)
        self.v_max = check_number(v_max, "v_max", 0.0, low_open=True)
        if np.abs(initial_hidden_weights()).max() > self.v_max:
            raise ValueError(f"v_max must be >= {np.abs(initial_hidden_weights()).max():g} (the initial "
                             f"hidden weights), got {v_max!r}")

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        M_d, B_d, K_d = task_admittance(description, self.M_d, self.B_d, self.K_d, (2.0, 2.0, 0.0))
        self.filter = AdmittanceFilter(M_d, B_d, self.dt, K_d)
        on = 1.0 if self.adaptation else 0.0
        self._G1 = on * self.gamma * self.gamma1
        self._G2, self._G3 = on * self.gamma2, on * self.gamma3
        self.theta_hat = np.zeros(len(THETA_NAMES))
        self.W_hat = np.zeros(N_NEURONS + 1)
        self.V_hat = initial_hidden_weights()
        self._log: dict[str, list] = {k: [] for k in (
            "time", "cadence_error_rpm", "admitted_cadence_rpm", "admitted_cadence_error_rpm", "u_M",
            "motor_current", "f_m_hat", "theta_hat", "fes")}

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        q, q_dot = float(info["crank_angle"]), float(info["cadence"])
        q_d, q_d_dot = float(info["crank_angle_reference"]), float(info["cadence_reference"])
        q_d_ddot = float(info.get("cadence_reference_dot", 0.0))
        fes = fes_enabled(info, self.description)
        f = self.filter
        e_tau = float(info["rider_torque"]) - desired_torque(self.tau_d, info, DEFAULT_TAU_D)  # (6-6)
        q_a_ddot = f.acceleration(e_tau)
        # muscles (6-4)
        u_M, abs_u_M = 0.0, 0.0
        if fes:
            e, e_dot = q_d - q, q_d_dot - q_dot
            bracket, r = robust_cadence_law(e, e_dot, self.alpha, self.k1, self.k2, self.k3, self.k4)
            u_M = bracket / self.B_M
            nz = math.hypot(e, r)
            abs_u_M = (self.k1 * abs(r) + self.k2 + self.k3 * nz + self.k4 * nz * nz) / self.B_M  # below (6-16)
        u_act = min(max(u_M, 0.0), self.pw_max)
        # admittance error system (6-8), (6-9)
        xi = f.q_a + q_d - q
        xi_dot = f.q_a_dot + q_d_dot - q_dot
        psi = xi_dot + self.beta * xi
        a = q_a_ddot + q_d_ddot + self.beta * psi - self.beta ** 2 * xi
        v = f.q_a_dot + q_d_dot + self.beta * xi
        Y = coupled_regressor(q, q_dot, a, v)
        # NN (6-13)-(6-14)
        x_d = np.array([1.0, math.sin(q_d + f.q_a) ** 2, q_d_dot + f.q_a_dot])
        n = self.V_hat.T @ x_d
        rho = np.concatenate(([1.0], softplus(n)))
        f_m = float(self.W_hat @ rho)
        n_phi = math.sqrt(xi * xi + psi * psi + f.q_a_dot ** 2)
        n_zeta = math.hypot(xi, psi)
        torque = (float(Y @ self.theta_hat) + self.k5 * psi - f_m * u_act
                  + (self.k6 + self.k7 * n_phi + (self.k8 + self.k9 * n_zeta) * abs_u_M) * sgn(psi))
        current = torque / self.be                                                      # (6-16)
        if fes:                                                                         # (6-19)-(6-21)
            h = self.dt
            dW = -self._G2 * rho * (u_act * psi)
            sig = 1.0 / (1.0 + np.exp(-n))  # softplus' = logistic
            dV = -(self._G3 * x_d)[:, None] * (u_act * psi) * (self.W_hat[1:] * sig)[None, :]
            self.theta_hat = np.clip(self.theta_hat + h * self._G1 * Y * psi, self.theta_low, self.theta_high)
            self.W_hat = np.clip(self.W_hat + h * dW, -self.w_max, self.w_max)
            self.V_hat = np.clip(self.V_hat + h * dV, -self.v_max, self.v_max)
        log = self._log
        log["admitted_cadence_rpm"].append((q_d_dot + f.q_a_dot) * RPM_PER_RAD_S)
        f.advance(e_tau)
        pw = np.clip(self.k_m * stimulation_regions(info) * u_M, 0.0, self.pw_max)
        log["time"].append(float(info["time"]))
        log["cadence_error_rpm"].append((q_d_dot - q_dot) * RPM_PER_RAD_S)
        log["admitted_cadence_error_rpm"].append(xi_dot * RPM_PER_RAD_S)
        log["u_M"].append(u_M)
        log["motor_current"].append(current)
        log["f_m_hat"].append(f_m)
        log["theta_hat"].append(self.theta_hat.copy())
        log["fes"].append(fes)
        return self.to_physical_action(pw, (current,))

    @property
    def stats(self) -> dict[str, Any]:
        return {k: np.asarray(v) for k, v in getattr(self, "_log", {}).items()}
