"""Augmented-state extended Kalman filter: a model's state plus unmodelled parameters.

Offset-free model predictive control (and any model-based law that cancels the model's torques)
needs an estimate of what its model leaves out. The filter runs on the controller's own casadi
prediction model ``x_dot = f(x, u, p)`` whose **last parameters** ``theta`` (one or more) are
estimated, each a random walk: an additive torque ``d`` (N m, e.g. the knee dynamics' ``tau_d``),
alone or after others (e.g. a muscle-gain ratio)::

    z = [x; theta],   x_dot = f(x, u, [p; theta]),   theta_dot = w   (w white, std disturbance_std)
    y = x[measured] + v                                              (v white, std measurement_std)

The discrete prediction integrates ``f`` over one control period with the input held (zero-order
hold, ``substeps`` RK4 steps) and propagates the covariance through the Jacobian of that step;
the process noise of each state is ``std^2 * dt`` (its continuous intensity over the period). One
predict/update is one casadi call of a packed input (the whole filter is a single SX graph built at
construction), so the filter costs tens of microseconds per control period.

Which states are corrected is set by their process noise: a state with zero process noise and
zero initial uncertainty whose own dynamics do not depend on the corrected states (the knee's
activation and fatigue, driven only by the stimulation) keeps a zero covariance row, so the filter
integrates it open loop, exactly as :class:`~fes_gym.estimation.MuscleObserver` does. Giving it
process noise lets the measured motion correct it, which the measurements can only do where it
is observable (fatigue only while the muscle is active, and then only apart from ``d`` through
how the torque changes with activation). A parameter with zero process noise and a nonzero
initial std is a constant the filter identifies while the measurements tell it apart from the
others (a muscle gain while the activation varies and the fatigue is still known) and then keeps.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np

__all__ = ["DisturbanceEKF"]


class DisturbanceEKF:
    """EKF of ``[x; theta]`` for a casadi model ``f(x, u, p)`` whose last parameters are ``theta``.

    Args:
        f: the prediction model, ``x_dot = f(x, u, p)`` with ``p[-1]`` the additive torque (N m)
            and, before it, any other estimated parameters (one per entry of ``disturbance_std``).
        measured: indices of the measured states (e.g. ``(0, 1)``: angle and angular velocity).
        dt: control period (s) between two :meth:`update` calls.
        process_std: per state of ``x``, the std of the white noise on its rate (state unit per
            sqrt(s)); 0 integrates that state open loop (module docstring).
        disturbance_std: random-walk intensity of ``d`` (N m per sqrt(s)): how fast the estimate
            may move; larger tracks faster and filters less. A sequence gives one intensity per
            estimated parameter (``theta``, the last ``len`` parameters of ``f``, ``d`` last), each in
            its parameter's unit per sqrt(s).
        measurement_std: per measured state, the std of its measurement noise (state units).
        initial_std: per entry of ``z = [x; theta]``, the std of the initial estimate.
        substeps: RK4 steps per control period of the prediction.

    ``z``, ``P`` hold the current estimate and covariance; :attr:`x`, :attr:`parameters` and
    :attr:`d` read them.
    """

    def __init__(self, f: ca.Function, measured: Sequence[int], dt: float, process_std: Sequence[float],
                 disturbance_std: float | Sequence[float], measurement_std: Sequence[float], initial_std: Sequence[float],
                 substeps: int = 2) -> None:
        nx, nu, n_p = f.size1_in(0), f.size1_in(1), f.size1_in(2)
        measured = [int(i) for i in measured]
        if not measured or any(not 0 <= i < nx for i in measured):
            raise ValueError(f"measured must index the {nx} states, got {measured!r}")
        w = np.asarray(disturbance_std, float).reshape(-1)
        n_est = w.size
        if not 1 <= n_est < n_p:
            raise ValueError(f"disturbance_std needs one entry per estimated parameter (1 to {n_p - 1}), "
                             f"got {n_est}")
        q = np.concatenate([np.asarray(process_std, float).reshape(-1), w])
        r = np.asarray(measurement_std, float).reshape(-1)
        s0 = np.asarray(initial_std, float).reshape(-1)
        nz = nx + n_est
        if q.shape != (nz,) or r.shape != (len(measured),) or s0.shape != (nz,):
            raise ValueError(f"process_std needs {nx}, measurement_std {len(measured)} and initial_std "
                             f"{nz} entries, got {q.size - n_est}, {r.size}, {s0.size}")
        if not (np.all(q >= 0) and np.all(r > 0) and np.all(s0 >= 0)):
            raise ValueError("noise stds must be >= 0 (measurement_std > 0)")
        if not (dt > 0 and substeps >= 1):
            raise ValueError(f"dt must be > 0 and substeps >= 1, got {dt!r}, {substeps!r}")
        self.nx, self.nu, self.n_params, self.n_estimated = nx, nu, n_p, n_est
        ny = len(measured)
        z, u, p = ca.SX.sym("z", nz), ca.SX.sym("u", nu), ca.SX.sym("p", n_p - n_est)
        P, y = ca.SX.sym("P", nz, nz), ca.SX.sym("y", ny)
        x, theta = z[:nx], z[nx:]
        p_full = ca.vertcat(p, theta)
        h = dt / substeps
        for _ in range(substeps):  # RK4, input and d held
            k1 = f(x, u, p_full)
            k2 = f(x + 0.5 * h * k1, u, p_full)
            k3 = f(x + 0.5 * h * k2, u, p_full)
            k4 = f(x + h * k3, u, p_full)
            x = x + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        z_pred = ca.vertcat(x, theta)
        F = ca.jacobian(z_pred, z)
        P_pred = ca.mtimes([F, P, F.T]) + ca.diag(ca.DM(q * q * dt))
        H = ca.DM.zeros(ny, nz)
        for row, i in enumerate(measured):
            H[row, i] = 1.0
        S = ca.mtimes([H, P_pred, H.T]) + ca.diag(ca.DM(r * r))
        K = ca.mtimes([P_pred, H.T, ca.inv(S)])
        z_post = z_pred + ca.mtimes(K, y - ca.mtimes(H, z_pred))
        I_KH = ca.DM.eye(nz) - ca.mtimes(K, H)
        # Joseph form: the covariance stays symmetric positive semi-definite in floating point.
        P_post = ca.mtimes([I_KH, P_pred, I_KH.T]) + ca.mtimes([K, ca.diag(ca.DM(r * r)), K.T])
        packed = ca.vertcat(z, ca.vec(P), u, y, p)
        self._step = ca.Function("disturbance_ekf_step", [packed], [ca.cse(ca.vertcat(z_post, ca.vec(P_post)))])
        self._measured = np.array(measured)
        self._P0 = np.diag(s0 * s0)
        self._nz, self._ny = nz, ny
        self.z = np.zeros(nz)
        self.P = self._P0.copy()

    def reset(self, x0: Sequence[float], d0: float | Sequence[float] = 0.0) -> None:
        """Start from the state estimate ``x0`` and ``d0`` with the initial covariance.

        ``d0`` is the torque when it is the only estimated parameter, else all of them in order.
        """
        theta0 = np.asarray(d0, float).reshape(-1)
        if theta0.size != self.n_estimated:
            raise ValueError(f"d0 needs {self.n_estimated} entries (the estimated parameters), got {theta0.size}")
        self.z = np.concatenate([np.asarray(x0, float).reshape(self.nx), theta0])
        self.P = self._P0.copy()

    def update(self, u: Any, y: Any, p: np.ndarray) -> None:
        """Predict over one period under the held input ``u``, then correct with the measurement ``y``.

        ``p`` are the model's parameters without the estimated ones (``n_params - n_estimated`` entries).
        """
        out = self._step(np.concatenate([self.z, self.P.ravel(order="F"), np.ravel(u), np.ravel(y),
                                         p])).full().ravel()
        nz = self._nz
        self.z = out[:nz]
        self.P = out[nz:].reshape(nz, nz, order="F")

    @property
    def x(self) -> np.ndarray:
        """The state estimate (a copy)."""
        return self.z[:self.nx].copy()

    @property
    def parameters(self) -> np.ndarray:
        """The estimated parameters ``theta`` in order, the torque last (a copy)."""
        return self.z[self.nx:].copy()

    @property
    def d(self) -> float:
        """The estimated unmodelled torque (N m)."""
        return float(self.z[-1])
