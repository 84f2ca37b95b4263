"""Ch. 4 admittance control of the cycle's motor with a robust FES cadence controller (seed 001).

Cousin 2019, ch. 4.1. The motor renders a virtual mass-damper to the rider: the measured
interaction torque (the power meter, ``info["rider_torque"]``) drives the admittance filter, whose
admitted trajectory the motor tracks, while the muscles regulate the cadence in their stimulation
regions::

    e_tau = tau_int - tau_d = M_d q_a_ddot + B_d q_a_dot                               (4-1), (4-2)
    xi  = q_a + q_d - q,   psi = xi_dot + beta xi                                      (4-3), (4-4)
    phi = [xi, psi, q_a_dot, q_a_ddot]
    u_e = (k1 psi + (k2 + k3 |phi| + k4 |phi|^2) sgn(psi)) / B_e                       (4-6)
    e = q_d - q,   r = e_dot + alpha e,   z = [e, r]                                    (4-8), (4-9)
    u_M = (k5 r + (k6 + k7 |z| + k8 |z|^2 + k9 |u_e|) sgn(r)) / B_M                     (4-11)
    pw_m = k_m sigma_m u_M   (2-5),  motor current = k_e u_e (2-6)

With ``B_e = b_e k_e`` (2-10) the scaling ``k_e`` cancels, so the current is ``(k1 psi + ...) /
b_e``. Gains default to ch. 4.3.3 (k1 = 6, k2 = k3 = k4 = 0.01, k5 in [2, 4], k6 = k7 = k8 = 0.1,
k9 = 0.5, alpha in [1, 8], beta in [0.8, 1.2]); ``M_d = 2`` N m s^2/rad and the damping presets
low / medium / high = 1 / 2.5 / 5 N m s/rad are Protocols A / B / C (ch. 4.3.2).

Choices where the text is silent:

* ``B_M`` (Property 2.8's lumped muscle control effectiveness) is a constant in N m/us, so that
  ``u_M`` is a pulse width in us (with ``k_m = 1``). Its value sets how fast stimulation builds up
  with the accumulated position error; the default 1.0 makes stimulation ramp over tens of seconds
  after activation, as in Figs. 4-2 and 6-2.
* Protocol timing (ch. 4.3.2): a motor-only ramp, then both controllers switch on. Before the FES
  start (``info["fes_enabled"]``, else ``task.fes_start``) the motor runs (4-6) with the filter
  held at ``q_a = 0`` (plain position tracking of ``q_d``) and no stimulation is commanded; the
  filter integrates from the FES start on.
* ``tau_d``: the task's ``info["interaction_torque_reference"]`` when finite, else 0.5 N m (the
  able-bodied Protocols A-C).
* The filter is integrated exactly under a zero-order hold of ``e_tau`` over each control period.
* The env gates stimulation with its regions; the controller also multiplies by
  ``info["stimulation_region"]`` (``sigma_m``, measured from the encoder), which changes nothing
  when the env gates and keeps (2-5) when it does not.

Only encoder, power-meter and commanded signals are read: never ``info["activation"]`` or
``info["fatigue"]``.

The simulated rider reaches ``tau_d`` in every protocol, so the damping changes the transient (how
fast stimulation builds up) rather than the steady state, and the coupled legs' inertia/gravity
ripple (spec sec. 14) meets the text's soft ``k1 = 6``. Results against Tables 4-2/4-3:
``REPRODUCTION.md``, "Cousin ch. 4".
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.linalg import expm

from fes_gym.envs import EnvDescription
from fes_gym.envs.actuators import ActionMap
from fes_gym.errors import ConfigError
from fes_gym.units import RPM_PER_RAD_S
from fes_gym.validation import check_bool, check_number

from .base import Policy

DAMPING_PRESETS: dict[str, float] = {"low": 1.0, "medium": 2.5, "high": 5.0}
"""``B_d`` (N m s/rad) of ch. 4.3.2 Protocols A, B, C."""
DEFAULT_TAU_D = 0.5  # N m, ch. 4.3.2 able-bodied Protocols A-C
DEFAULT_B_E = 0.93  # N m/A, spec sec. 9 (fit to Tables 4-2/4-3)
N_MUSCLES = 6


# --- validation ---------------------------------------------------------------------------------
def check_muscle_gains(field: str, value: Any) -> np.ndarray:
    """``k_m`` of (2-5): a scalar or 6 values >= 0 (order RQ, RH, RG, LQ, LH, LG)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = np.array([np.nan])
    if arr.ndim == 0:
        arr = np.full(N_MUSCLES, float(arr))
    if arr.shape != (N_MUSCLES,) or not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ConfigError(f"{field} must be a number >= 0 or 6 numbers >= 0 (RQ, RH, RG, LQ, LH, LG), "
                         f"got {value!r}")
    return arr.copy()


def check_vector(field: str, value: Any, n: int, nonnegative: bool = True) -> np.ndarray:
    """``n`` finite numbers (>= 0 when ``nonnegative``), else ConfigError naming ``field``."""
    arr = np.asarray(value, dtype=float) if not isinstance(value, str) else np.array([])
    if arr.shape != (n,) or not np.all(np.isfinite(arr)) or (nonnegative and np.any(arr < 0)):
        raise ConfigError(f"{field} must be {n} finite numbers{' >= 0' if nonnegative else ''}, got {value!r}")
    return arr.copy()


def check_bounds(field: str, value: Any, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` pairs ``(low, high)`` with ``low <= high`` (finite), else ConfigError."""
    arr = np.asarray(value, dtype=float) if not isinstance(value, str) else np.array([])
    if arr.shape != (n, 2) or not np.all(np.isfinite(arr)) or np.any(arr[:, 0] > arr[:, 1]):
        raise ConfigError(f"{field} must be {n} pairs (low, high) of finite numbers with low <= high, "
                         f"got {value!r}")
    return arr[:, 0].copy(), arr[:, 1].copy()


def resolve_damping(damping: Any) -> float | None:
    """``B_d`` from a preset name (``low``/``medium``/``high``), an explicit value (N m s/rad) or
    ``None`` (the task's)."""
    if damping is None:
        return None
    if isinstance(damping, str):
        if damping not in DAMPING_PRESETS:
            raise ConfigError(f"damping must be one of {sorted(DAMPING_PRESETS)} or a number > 0 "
                             f"(N m s/rad), got {damping!r}")
        return DAMPING_PRESETS[damping]
    return check_number(damping, "damping", 0.0, low_open=True)


# --- the admittance filter ------------------------------------------------------------------
class AdmittanceFilter:
    """``M_d q_a_ddot + B_d q_a_dot + K_d q_a = e_tau`` ((4-2), (5-6); (6-7) with ``K_d``).

    Integrated exactly over a period ``h`` with ``e_tau`` held (matrix exponential computed
    once). With ``M_d, B_d > 0`` and ``K_d >= 0`` the filter is passive (ch. 4.1.1), so the
    admitted trajectory stays bounded for a bounded torque error.
    """

    def __init__(self, M_d: float, B_d: float, h: float, K_d: float = 0.0) -> None:
        self.M_d, self.B_d, self.K_d, self.h = float(M_d), float(B_d), float(K_d), float(h)
        aug = np.zeros((3, 3))
        aug[0, 1] = 1.0
        aug[1, 0], aug[1, 1], aug[1, 2] = -self.K_d / self.M_d, -self.B_d / self.M_d, 1.0 / self.M_d
        E = expm(aug * self.h)
        # Python floats: the filter runs once per control step on scalars
        self._Phi = tuple(float(v) for v in E[:2, :2].ravel())
        self._Gam = (float(E[0, 2]), float(E[1, 2]))
        self.reset()

    def reset(self) -> None:
        self.q_a, self.q_a_dot = 0.0, 0.0

    def acceleration(self, e_tau: float) -> float:
        """``q_a_ddot`` at the current state for torque error ``e_tau``."""
        return (e_tau - self.B_d * self.q_a_dot - self.K_d * self.q_a) / self.M_d

    def advance(self, e_tau: float) -> None:
        """Integrate one period ``h`` under constant ``e_tau``."""
        P, G = self._Phi, self._Gam
        q, v = self.q_a, self.q_a_dot
        self.q_a = P[0] * q + P[1] * v + G[0] * e_tau
        self.q_a_dot = P[2] * q + P[3] * v + G[1] * e_tau


# --- signals of the cycle envs ----------------------------------------------------------------------
def sgn(x: float) -> float:
    """``sgn(x)`` with ``sgn(0) = 0``."""
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


def fes_enabled(info: Mapping[str, Any], description: EnvDescription) -> bool:
    """Whether the task has started stimulation (``info["fes_enabled"]``, else ``task.fes_start``)."""
    if "fes_enabled" in info:
        return bool(info["fes_enabled"])
    return float(info["time"]) >= float(getattr(description.task, "fes_start", 0.0))


def stimulation_regions(info: Mapping[str, Any]) -> np.ndarray:
    """``sigma_m`` (2-7) as 0/1 floats from ``info["stimulation_region"]`` (all ones if absent)."""
    sigma = info.get("stimulation_region")
    return np.ones(N_MUSCLES) if sigma is None else np.asarray(sigma, dtype=float)


def desired_torque(tau_d: float | None, info: Mapping[str, Any], default: float = DEFAULT_TAU_D) -> float:
    """``tau_d``: the configured value, else the task's finite reference, else ``default`` (N m)."""
    if tau_d is not None:
        return tau_d
    ref = info.get("interaction_torque_reference", math.nan)
    return float(ref) if ref is not None and math.isfinite(float(ref)) else default


def task_admittance(description: EnvDescription, M_d: float | None, B_d: float | None, K_d: float | None,
                    defaults: tuple[float, float, float]) -> tuple[float, float, float]:
    """``(M_d, B_d, K_d)``: configured values, else the task's ``admittance``, else ``defaults``."""
    task_adm = getattr(getattr(description, "task", None), "admittance", None)
    out = []
    for value, name, default in zip((M_d, B_d, K_d), ("M_d", "B_d", "K_d"), defaults):
        if value is None:
            value = float(getattr(task_adm, name)) if task_adm is not None else default
        out.append(value)
    return out[0], out[1], out[2]


def motor_constant(b_e: float | None, description: EnvDescription) -> float:
    """``b_e`` (N m/A): the configured value, else the env's published ``K_m``, else 0.93."""
    if b_e is not None:
        return b_e
    k = getattr(description, "K_m", None)
    return float(k) if k is not None else DEFAULT_B_E


def robust_cadence_law(e: float, e_dot: float, alpha: float, k_lin: float, k_const: float, k_z: float,
                       k_z2: float, extra: float = 0.0) -> tuple[float, float]:
    """``(k_lin r + (k_const + k_z |z| + k_z2 |z|^2 + extra) sgn(r), r)`` of (4-11)/(5-4)/(6-4).

    ``r = e_dot + alpha e``, ``z = [e, r]``; ``extra`` is ``k9 |u_e|`` in (4-11), 0 in ch. 5-6.
    Returns the bracket (a torque, N m) and ``r``.
    """
    r = e_dot + alpha * e
    nz = math.hypot(e, r)
    return k_lin * r + (k_const + k_z * nz + k_z2 * nz * nz + extra) * sgn(r), r


class AdmittancePolicy(Policy):
    """What the admittance controllers of ch. 4-6 share: the cycle, the muscle and motor config
    checks, the adaptation settings and the reset preamble (period, motor constant, action map)."""

    plants = ("cycle",)

    def _check_muscle_config(self, M_d: float | None, tau_d: float | None, B_M: float, k_m: Any,
                             pw_max: float, b_e: float | None) -> None:
        self.M_d = None if M_d is None else check_number(M_d, "M_d", 0.0, low_open=True)
        self.tau_d = None if tau_d is None else check_number(tau_d, "tau_d")
        self.B_M = check_number(B_M, "B_M", 0.0, low_open=True)
        self.k_m = check_muscle_gains("k_m", k_m)
        self.pw_max = check_number(pw_max, "pw_max", 0.0, 500.0, low_open=True)
        self.b_e = None if b_e is None else check_number(b_e, "b_e", 0.0, low_open=True)

    def _check_adaptation(self, adaptation: bool, theta_bounds: Any, n: int) -> None:
        """``adaptation`` and the projection box of ``theta_hat`` (``n`` pairs around 0)."""
        self.adaptation = check_bool(adaptation, "adaptation")
        self.theta_low, self.theta_high = check_bounds("theta_bounds", theta_bounds, n)
        if np.any(self.theta_low > 0.0) or np.any(self.theta_high < 0.0):
            raise ConfigError(f"theta_bounds must contain theta_hat(0) = 0 in every entry, got {theta_bounds!r}")

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        n_stim = sum(a.kind == "stimulation" for a in description.actuators)
        if n_stim != N_MUSCLES:
            raise ConfigError(f"description: {type(self).__name__} needs {N_MUSCLES} pulse widths, "
                              f"{description.env_id!r} has {n_stim}")
        self.dt = float(description.dt)
        self.be = motor_constant(self.b_e, description)
        self.to_physical_action = ActionMap(description.actuators)


class AdmittanceController(AdmittancePolicy):
    """Ch. 4 admittance-controlled motor (4-6) and robust cadence-controlled muscles (4-11).

    For ``fes_gym/Cycle-v0``. See the module docstring for the laws and the choices made.

    Args:
        damping: ``B_d``: ``"low"`` (1), ``"medium"`` (2.5), ``"high"`` (5) N m s/rad (ch. 4.3.2
            Protocols A-C), an explicit value > 0, or ``None``: the task's ``admittance.B_d``, else
            medium.
        M_d: virtual inertia (N m s^2/rad); ``None``: the task's, else 2 (ch. 4.3.2).
        tau_d: desired interaction torque (N m); ``None``: the task's, else 0.5.
        k1, k2, k3, k4: motor gains of (4-6) (ch. 4.3.3: 6, 0.01, 0.01, 0.01).
        beta: admittance error gain of (4-4) (ch. 4.3.3: [0.8, 1.2]).
        k5, k6, k7, k8, k9: muscle gains of (4-11) (ch. 4.3.3: [2, 4], 0.1, 0.1, 0.1, 0.5).
        alpha: cadence error gain of (4-9) (ch. 4.3.3: [1, 8]).
        B_M: lumped muscle control effectiveness of Property 2.8 (N m/us): scales ``u_M`` to us.
        k_m: muscle gains of (2-5) (scalar or 6 values, order RQ, RH, RG, LQ, LH, LG).
        pw_max: comfort saturation of the pulse width (us; ch. 4.3.2 "saturated based on
            participant comfort"); default 110, the able-bodied P3's (Fig. 4-2); the actuator
            range applies on top.
        b_e: motor constant (N m/A); ``None``: the env's ``K_m``, else 0.93.

    ``stats`` (one entry per :meth:`act`, arrays): ``time``, ``cadence_error_rpm`` (``q_d_dot -
    q_dot``), ``admitted_cadence_rpm`` (``q_d_dot + q_a_dot``), ``admitted_cadence_error_rpm``
    (``xi_dot``), ``q_a`` (rad), ``u_M`` (us, before saturation), ``motor_current`` (A, the (4-6)
    command before saturation), ``rider_torque`` (N m), ``fes`` (whether the FES phase had started).
    """

    name = "admittance"
    motors = (1,)

    def __init__(self, damping: Any = None, M_d: float | None = None, tau_d: float | None = None,
                 k1: float = 6.0, k2: float = 0.01, k3: float = 0.01, k4: float = 0.01, beta: float = 1.0,
                 k5: float = 3.0, k6: float = 0.1, k7: float = 0.1, k8: float = 0.1, k9: float = 0.5,
                 alpha: float = 2.0, B_M: float = 1.0, k_m: Any = 1.0, pw_max: float = 110.0,
                 b_e: float | None = None) -> None:
        self.B_d = resolve_damping(damping)
        self._check_muscle_config(M_d, tau_d, B_M, k_m, pw_max, b_e)
        self.k1, self.beta = check_number(k1, "k1", 0.0, low_open=True), check_number(beta, "beta", 0.0, low_open=True)
        self.k2, self.k3, self.k4 = (check_number(v, n, 0.0) for n, v in (("k2", k2), ("k3", k3), ("k4", k4)))
        self.k5, self.alpha = check_number(k5, "k5", 0.0, low_open=True), check_number(alpha, "alpha", 0.0, low_open=True)
        self.k6, self.k7, self.k8, self.k9 = (check_number(v, n, 0.0) for n, v in
                                              (("k6", k6), ("k7", k7), ("k8", k8), ("k9", k9)))

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        M_d, B_d, _ = task_admittance(description, self.M_d, self.B_d, 0.0, (2.0, DAMPING_PRESETS["medium"], 0.0))
        self.filter = AdmittanceFilter(M_d, B_d, self.dt)
        self._log: dict[str, list] = {k: [] for k in (
            "time", "cadence_error_rpm", "admitted_cadence_rpm", "admitted_cadence_error_rpm", "q_a",
            "u_M", "motor_current", "rider_torque", "fes")}

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        q, q_dot = float(info["crank_angle"]), float(info["cadence"])
        q_d, q_d_dot = float(info["crank_angle_reference"]), float(info["cadence_reference"])
        tau_int = float(info["rider_torque"])
        fes = fes_enabled(info, self.description)
        f = self.filter
        e_tau = tau_int - desired_torque(self.tau_d, info)                             # (4-1)
        q_a_ddot = f.acceleration(e_tau) if fes else 0.0
        xi = f.q_a + q_d - q                                                           # (4-3)
        xi_dot = f.q_a_dot + q_d_dot - q_dot
        psi = xi_dot + self.beta * xi                                                  # (4-4)
        n_phi = math.sqrt(xi * xi + psi * psi + f.q_a_dot ** 2 + q_a_ddot ** 2)
        torque = self.k1 * psi + (self.k2 + self.k3 * n_phi + self.k4 * n_phi ** 2) * sgn(psi)
        current = torque / self.be                                                     # (4-6)
        u_M = 0.0
        log = self._log
        log["admitted_cadence_rpm"].append((q_d_dot + f.q_a_dot) * RPM_PER_RAD_S)
        log["q_a"].append(f.q_a)
        if fes:
            bracket, _ = robust_cadence_law(q_d - q, q_d_dot - q_dot, self.alpha, self.k5, self.k6,
                                            self.k7, self.k8, self.k9 * abs(current))
            u_M = bracket / self.B_M                                                   # (4-11)
            f.advance(e_tau)
        pw = np.clip(self.k_m * stimulation_regions(info) * u_M, 0.0, self.pw_max)     # (2-5)
        log["time"].append(float(info["time"]))
        log["cadence_error_rpm"].append((q_d_dot - q_dot) * RPM_PER_RAD_S)
        log["admitted_cadence_error_rpm"].append(xi_dot * RPM_PER_RAD_S)
        log["u_M"].append(u_M)
        log["motor_current"].append(current)
        log["rider_torque"].append(tau_int)
        log["fes"].append(fes)
        return self.to_physical_action(pw, (current,))

    @property
    def stats(self) -> dict[str, Any]:
        return {k: np.asarray(v) for k, v in getattr(self, "_log", {}).items()}
