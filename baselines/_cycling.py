"""Shared pieces of the FES-cycling controllers (seed 001, Cousin 2019): measurements, actions, errors.

Small and stable on purpose: the cadence/power controllers (:mod:`baselines.cadence_power`) and the
admittance controllers import these helpers. Everything here uses only what a real trike measures
(encoder, cadence, power meter, applied pulse widths and motor current, the a-priori stimulation
regions) and never ``info["activation"]`` or ``info["fatigue"]``.

* :class:`CycleMeasurement` / :func:`measure`: the ``info`` signals of the cycle env in SI units.
* :class:`CycleActionMap`: the action map of :mod:`fes_gym.envs.actuators` checked for six pulse
  widths (us) and one motor current (A), or two on the split crank.
* :func:`cadence_errors`: ``e1 = q_d - q`` (3-1), ``e2 = e1_dot + alpha e1`` (3-2).
* :func:`robust_cadence_torque`: the bracket of the robust cadence law (3-7), a torque in N m.
* :class:`PassiveTorqueFit`: the eighth-order Fourier fit of the passive rider's power-meter torque
  recorded while the motor alone drives the crank at the desired cadence (ch. 3.3.2, Assumption 2.2).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np

from fes_gym.envs.actuators import ActionMap, Actuator
from fes_gym.errors import ConfigError
from fes_gym.validation import check_number

N_MUSCLES = 6
"""Stimulation channels, order RQ, RH, RG, LQ, LH, LG (:data:`fes_gym.plants.cycle.MUSCLES`)."""


class CycleMeasurement(NamedTuple):
    """The measured signals of one cycle-env ``info`` (SI units, angles in rad)."""

    time: float
    q: float
    """Crank angle (unwrapped)."""
    q_dot: float
    """Cadence (rad/s)."""
    q_d: float
    """Desired crank angle: the integral of the cadence reference."""
    q_dot_d: float
    """Cadence reference (rad/s)."""
    q_ddot_d: float
    """Its derivative (rad/s^2)."""
    rider_torque: float
    """Power-meter torque ``tau_pm`` (N m, positive driving the crank forward)."""
    region: np.ndarray
    """``sigma_m(q_stim)`` of the six muscles (bool, order :data:`N_MUSCLES`), seed 001 (2-7)."""
    fes_enabled: bool
    """Whether the task lets stimulation through (False during the motor-only ramp)."""
    power_reference: float
    """Rider power target (W), ``nan`` when the task has none (or before FES starts)."""
    pulse_width: np.ndarray
    """Pulse widths that left the stimulator after gating (us)."""
    motor_current: float
    """Applied motor current (A)."""


def measure(info: Mapping[str, Any], fes_start: float = 0.0) -> CycleMeasurement:
    """Read a coupled-crank ``info`` dict (contract of ``fes_gym/envs/cycle.py``).

    ``fes_enabled`` falls back to ``time >= fes_start`` where the env does not report it.
    """
    t = float(info["time"])
    return CycleMeasurement(
        time=t, q=float(info["crank_angle"]), q_dot=float(info["cadence"]),
        q_d=float(info["crank_angle_reference"]), q_dot_d=float(info["cadence_reference"]),
        q_ddot_d=float(info["cadence_reference_dot"]), rider_torque=float(info["rider_torque"]),
        region=np.asarray(info["stimulation_region"], dtype=bool),
        fes_enabled=bool(info.get("fes_enabled", t >= fes_start)),
        power_reference=float(info.get("rider_power_reference_W", math.nan)),
        pulse_width=np.asarray(info["pulse_width"], dtype=float),
        motor_current=float(info["motor_current"]))


def cadence_errors(m: CycleMeasurement, alpha: float) -> tuple[float, float, float]:
    """``(e1, e1_dot, e2)`` of (3-1)-(3-2): ``e1 = q_d - q``, ``e2 = e1_dot + alpha e1``."""
    e1 = m.q_d - m.q
    e1_dot = m.q_dot_d - m.q_dot
    return e1, e1_dot, e1_dot + alpha * e1


def robust_cadence_torque(e1: float, e2: float, k1: float, k2: float, k3: float, k4: float,
                          k5_u: float = 0.0) -> float:
    """``(k2 + k3 ||z|| + k4 ||z||^2 + k5 |u_M|) sgn(e2) + k1 e2`` of (3-7), ``z = [e1, e2]``.

    ``k5_u`` is the product ``k5 |u_M|`` (zero in the KDZ, Theorem 3.1). The result is the torque
    ``B_e u_e`` (N m) the actuator is asked for; divide by its effectiveness for the input.
    """
    nz = math.hypot(e1, e2)
    return (k2 + k3 * nz + k4 * nz * nz + k5_u) * float(np.sign(e2)) + k1 * e2


class CycleActionMap(ActionMap):
    """The action map (:class:`fes_gym.envs.actuators.ActionMap`) of a cycle: six pulse-width
    channels (us) and one motor (two on the split crank, A), with their limits at hand.

    Args:
        actuators: ``description.actuators``.
        n_motors: motors expected (1 coupled, 2 split crank); ``None`` accepts either.
    """

    def __init__(self, actuators: Sequence[Actuator], n_motors: int | None = None) -> None:
        super().__init__(actuators)
        if self.stimulation_index.size != N_MUSCLES:
            raise ConfigError(f"description.actuators: a cycle needs {N_MUSCLES} stimulation channels, "
                              f"got {self.stimulation_index.size}")
        if self.motor_index.size not in (1, 2) or (n_motors is not None and self.motor_index.size != n_motors):
            want = "1 or 2" if n_motors is None else str(n_motors)
            raise ConfigError(f"description.actuators: expected {want} motor channel(s), got {self.motor_index.size}")
        self.pw_max = self.high[self.stimulation_index]
        """Per-muscle pulse-width limit (us): the stimulator's or the rider's comfort saturation."""
        self.current_limits = (self.low[self.motor_index], self.high[self.motor_index])
        """``(low, high)`` motor current limits (A), arrays of one entry per motor."""

    @property
    def n_motors(self) -> int:
        return int(self.motor_index.size)


class PassiveTorqueFit:
    """Fourier-series estimate of the passive rider's power-meter torque against crank angle.

    Ch. 3.3.2: the cycle is run by the motor at the desired cadence with the rider passive, the
    power-meter torque is recorded and an eighth-order Fourier fit is applied (Assumption 2.2's
    continuously differentiable estimate). The estimated muscle torque is then the power-meter
    torque minus this fit, the analogue of (2-15)-(2-16) with the power meter as the sensor.

    Usage: :meth:`record` every motor-only sample, :meth:`fit` once (it uses the samples of the
    last ``revolutions`` crank revolutions), then call the object with a crank angle.

    Args:
        order: number of harmonics (8 in ch. 3.3.2).
        revolutions: crank revolutions of data used, ending at the last sample (>= 1).
    """

    def __init__(self, order: int = 8, revolutions: float = 2.0) -> None:
        if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or not 0 <= order <= 32:
            raise ConfigError(f"fourier_order must be an integer in [0, 32], got {order!r}")
        self.order = int(order)
        self.revolutions = check_number(revolutions, "fit_revolutions", 1.0, 100.0)
        self._k = np.arange(1, self.order + 1, dtype=float)
        self.coefficients: np.ndarray | None = None
        """``[c0, a_1..a_n, b_1..b_n]`` of ``c0 + sum a_k cos(k q) + b_k sin(k q)`` once fitted."""
        self.rms_residual = math.nan
        """RMS of the fit residual over the samples used (N m)."""
        self.clear()

    def clear(self) -> None:
        """Forget the samples and the fit."""
        self._q: list[float] = []
        self._tau: list[float] = []
        self.coefficients = None
        self.rms_residual = math.nan

    def record(self, q: float, tau: float) -> None:
        """Store one sample (crank angle rad, torque N m)."""
        self._q.append(float(q))
        self._tau.append(float(tau))

    def _basis(self, q: np.ndarray) -> np.ndarray:
        kq = np.outer(q, self._k)
        return np.hstack([np.ones((q.size, 1)), np.cos(kq), np.sin(kq)])

    def fit(self) -> None:
        """Least-squares fit over the last ``revolutions`` revolutions of recorded samples.

        Raises ``RuntimeError`` if the samples cover less than one revolution (the task's
        motor-only phase is too short for this estimate).
        """
        q, tau = np.asarray(self._q), np.asarray(self._tau)
        if q.size == 0 or abs(q[-1] - q[0]) < 2.0 * math.pi:
            span = 0.0 if q.size == 0 else abs(q[-1] - q[0]) / (2.0 * math.pi)
            raise RuntimeError(f"passive torque fit: the motor-only samples cover {span:.2f} crank "
                               f"revolutions, at least 1 is needed (lengthen the task's motor-only "
                               f"phase or disable the passive estimate)")
        keep = np.abs(q[-1] - q) <= 2.0 * math.pi * self.revolutions
        A = self._basis(q[keep])
        self.coefficients, *_ = np.linalg.lstsq(A, tau[keep], rcond=None)
        self.rms_residual = float(np.sqrt(np.mean((A @ self.coefficients - tau[keep]) ** 2)))
        self._q, self._tau = [], []

    def __call__(self, q: float) -> float:
        """The fitted torque at crank angle ``q`` (N m); 0 before :meth:`fit`."""
        if self.coefficients is None:
            return 0.0
        kq = self._k * q
        c = self.coefficients
        n = self.order
        return float(c[0] + np.dot(c[1:n + 1], np.cos(kq)) + np.dot(c[n + 1:], np.sin(kq)))
