"""RNNILSC: the robust neural-network iterative learning switching controller of seed 002 ch. 4.

Per leg and per joint (knee, hip) the top level (eqs. 4.16-4.18, in ch. 5's sign convention,
eqs. 5.13-5.15, with the error ``e = y_d - y`` of the anatomical flexion angle):

* sliding variable ``s = lambda_1 e + lambda_2 e'`` and integral term ``v' = -beta_1 s - beta_2 v``;
* virtual input (acceleration) ``U = y_d'' + (lambda_1 / lambda_2) e' + alpha_3 s + 4/3 alpha_2
  sgn(s) - v - sigma_hat f_1 - f2_hat``, so that ``s' = lambda_2 (-alpha_3 s - 4/3 alpha_2 sgn(s)
  + v + ...)`` (eq. 4.28); ``sgn`` is ``tanh(s / s_smooth)`` (chattering-free, stated);
* the learned terms: ``sigma_hat`` on the regressor ``f_1 = 1``, updated *between iterations* at
  each trial time, ``sigma_hat_k(t) = sigma_hat_{k-1}(t) - b_q f_1 gamma s_k(t)`` (eq. 4.34), and
  ``f2_hat = W^T tanh(V X)`` (eq. 4.14) on ``X = [1, x]``, trained after each iteration by gradient
  steps on ``E_b = 1/2 (f2_hat_k - f2_hat_{k-1} + xi gamma s_k)^2`` (eqs. 4.29-4.31);
* allocation with fixed ratios (eqs. 4.19-4.23): the knee's FES share ``iota`` and motor share
  ``varsigma = 1 - iota``; ``u_F = iota U / (b psi)`` with ``psi = Omega_hat + |Omega_hat| + beta``
  (eq. 4.20: never singular), ``Omega_hat = R^T phi(X)`` the FES torque per unit stimulation
  learned online by ``R' = phi(X) u_F s`` (eq. 4.33), with ``Omega_hat`` projected onto
  ``omega_bounds`` before each use (the nearest ``R`` along ``phi(X)``; default ``[0, inf)``: a
  muscle only pulls); ``|u_F| <= 1`` (eq. 4.23) by saturation.
  The motor takes ``varsigma U / b`` (eq. 4.21) with ``b = (M^{-1})_jj`` of the policy's own twin
  model of the subject (the known motor gain ``v_g`` of ch. 4). The hip has motors only.
  ``iota`` may be one value or one per iteration (ch. 4 Fig. 21: 0.3 -> 0.2 -> 0.1 between sets).

Robustification of the iteration update (not in ch. 4, which has none). Eq. 4.34 learns
``sigma_hat`` per sample with no forgetting, no filter and no bound; ch. 4's convergence argument
(eqs. 4.43-4.46, 4.55) needs ``sigma`` state-independent and the update exact, which a sampled,
fatiguing plant does not give. Three standard ILC remedies are offered, applied to ``sigma_hat``
and, as a forgetting of the old output in the NN's target, to ``f2_hat``; the first two are on by
default (``forgetting=0.05``, ``q_cutoff_hz=0.5``: the measured trade-off in docs/sit_to_stand.md):

* ``forgetting`` ``a``: ``sigma_hat_k = (1 - a) sigma_hat_{k-1} - b_q gamma s_k`` (leakage: the
  error then converges to a bounded neighbourhood, not to zero);
* ``q_cutoff_hz``: the new ``sigma_hat_k`` passed through a zero-phase (forward-backward)
  2nd-order Butterworth low-pass over the trial time, the Q-filter of ``u_{k+1} = Q(u_k + L e_k)``
  (``0``: no filter). 0.5 Hz: the rise (10 s) is learned below it; a 2 Hz filter passes a
  standing-phase oscillation near 0.5 Hz at which the iteration update does not contract;
* ``sigma_bound``: ``sigma_hat`` projected onto ``[-bound, bound]`` (rad/s^2) after each update,
  the saturated learning of ch. 4's reference [88] (Xu, Tan, Lee 2004): if the true ``sigma``
  lies inside the bound, the projection does not increase ``|sigma - sigma_hat|``, so eq. 4.44
  becomes an inequality and eq. 4.55 still holds (``inf``: no bound).

Legs are controlled separately on the shared trajectory (M20 sec. 5.5): each leg's controller
commands half the lumped joint's torque with its own FES gain estimate.

Gain of the sliding surface. The torque per unit virtual acceleration is ``1 / b`` with ``b =
(M^-1)_jj`` of the whole chain, ankle included: that is the right gain at the loop's crossover
(the orthosis-held shank yields above its ~36 rad/s corner), but near standing a knee torque then
mostly turns the light shank, ``b`` grows ~14x from sitting to standing, and the knee's static
stiffness per leg is ``(alpha3 + beta1 / beta2) lambda1 / (2 b)``. The straight leg's gravity
stiffness (thighs and HAT about the knee, ~200 N m/rad per leg) needs ``lambda1 >= 22``; the
default 30 gives ~280 N m/rad per leg; below it the standing knee is statically unstable unless
a passive hyperextension stop holds it. ``b`` of the ankle-locked chain instead would be right at
low frequency but makes the sampled loop chatter (docs/sit_to_stand.md has the measurements).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from scipy.signal import butter, filtfilt

from fes_gym.envs.actuators import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.plants.planar import SymbolicTree
from fes_gym.plants.sit_to_stand import body_tree, hinge_from_anatomical
from fes_gym.validation import check_int, check_number, check_numbers, check_window

from .base import Policy

JOINTS = ("knee", "hip")
LEGS = ("L", "R")


class _Net:
    """``f2_hat = W^T tanh(V X)`` (one hidden layer, eq. 4.14) with a bias neuron; numpy."""

    def __init__(self, n_in: int, n_hidden: int, rng: np.random.Generator) -> None:
        self.V = rng.normal(0.0, 1.0 / np.sqrt(n_in), (n_hidden, n_in))
        self.W = np.zeros(n_hidden + 1)

    def hidden(self, X: np.ndarray) -> np.ndarray:
        H = np.tanh(X @ self.V.T)
        return np.concatenate([np.ones((len(H), 1)), H], axis=1)

    def __call__(self, X: np.ndarray) -> np.ndarray:
        return self.hidden(X) @ self.W

    def fit(self, X: np.ndarray, target: np.ndarray, rate: float, epochs: int) -> None:
        """Gradient steps on ``1/2 mean (f2_hat - target)^2`` over ``W`` and ``V`` (eqs. 4.29-4.30)."""
        for _ in range(epochs):
            Z = np.tanh(X @ self.V.T)
            H = np.concatenate([np.ones((len(Z), 1)), Z], axis=1)
            err = H @ self.W - target
            gW = H.T @ err / len(X)
            gZ = np.outer(err, self.W[1:]) * (1.0 - Z * Z)
            gV = gZ.T @ X / len(X)
            self.W -= rate * gW
            self.V -= rate * gV


class RNNILSC(Policy):
    """Robust NN iterative learning switching controller (seed 002 ch. 4) for the sit-to-stand envs.

    Args:
        iota: FES share of the knee's virtual input, one value or one per iteration (``0.1``: M20
            Tables 1-2); the motor share is ``1 - iota`` (eq. 4.22). Without FES (motor-only env)
            iota is 0, without knee motors (FES-only knee) it is 1.
        lambda1, lambda2: sliding-variable weights (1/s, 1); ``lambda1`` sets the standing knee's
            stiffness (see above).
        alpha2, alpha3: robust and linear gains of ``F`` (rad/s^2, 1/s).
        beta1, beta2: gains of the integral term ``v``.
        b_q_gamma: learning gain of ``sigma_hat`` per iteration (``b_q gamma``, 1/s^2 per unit s).
        xi_gamma: the NN's target step ``xi gamma`` (1/s^2 per unit s).
        nn_hidden, nn_rate, nn_epochs: hidden neurons, gradient step and epochs of the NN update.
        omega0: initial FES torque per unit stimulation of one leg's quadriceps (N m).
        omega_rate: learning rate of ``R`` (eq. 4.33).
        omega_bounds: ``(low, high)`` interval of ``Omega_hat`` (N m, ``high`` may be ``inf``) onto which
            ``R`` is projected at the current regressor; if the true gain lies in it, the projection does
            not increase ``|R - R_hat|`` (the standard parameter projection of adaptive control).
        beta: the singularity guard of ``psi`` (eq. 4.20), N m.
        s_smooth: width of the smooth sign (rad/s).
        forgetting: leakage ``a`` in ``[0, 1)`` of ``sigma_hat`` and of the NN's target per iteration
            (default 0.05; ``0``: eq. 4.34 as written).
        q_cutoff_hz: cut-off of the zero-phase low-pass Q-filter on ``sigma_hat`` across trial time
            (Hz, default 0.5; ``0``: none; below the Nyquist frequency of the env's control step).
        sigma_bound: projection bound of ``sigma_hat`` (rad/s^2, ``inf``: none).
        seed: NN initialization.
    """

    name = "rnnilsc"
    plants: ClassVar[tuple[str, ...]] = ("sit_to_stand",)

    def __init__(self, iota: float | Sequence[float] = 0.1, lambda1: float = 30.0, lambda2: float = 1.0,
                 alpha2: float = 0.5, alpha3: float = 60.0, beta1: float = 10.0, beta2: float = 5.0,
                 b_q_gamma: float = 10.0, xi_gamma: float = 2.0, nn_hidden: int = 10, nn_rate: float = 0.2,
                 nn_epochs: int = 60, omega0: float = 30.0, omega_rate: float = 0.02, beta: float = 5.0,
                 s_smooth: float = 0.05, forgetting: float = 0.05, q_cutoff_hz: float = 0.5,
                 sigma_bound: float = float("inf"), seed: int = 0,
                 omega_bounds: tuple[float, float] = (0.0, float("inf"))) -> None:
        iotas = check_numbers(iota, "iota", (0, 1))
        if not np.all((iotas >= 0.0) & (iotas <= 1.0)):
            raise ValueError(f"iota must be in [0, 1] (FES share; varsigma = 1 - iota), got {iota!r}")
        self.iotas = np.atleast_1d(iotas)
        self.lambda1 = check_number(lambda1, "lambda1", 0.0, low_open=True)
        self.lambda2 = check_number(lambda2, "lambda2", 0.0, low_open=True)
        self.alpha2, self.alpha3 = check_number(alpha2, "alpha2", 0.0), check_number(alpha3, "alpha3", 0.0)
        self.beta1, self.beta2 = check_number(beta1, "beta1", 0.0), check_number(beta2, "beta2", 0.0)
        self.b_q_gamma = check_number(b_q_gamma, "b_q_gamma", 0.0)
        self.xi_gamma = check_number(xi_gamma, "xi_gamma", 0.0)
        self.nn_hidden = check_int(nn_hidden, "nn_hidden", 1, 200)
        self.nn_rate = check_number(nn_rate, "nn_rate", 0.0)
        self.nn_epochs = check_int(nn_epochs, "nn_epochs", 0, 10000)
        self.omega0 = check_number(omega0, "omega0", 0.0, low_open=True, unit="N m")
        self.omega_rate = check_number(omega_rate, "omega_rate", 0.0)
        self.beta = check_number(beta, "beta", 0.0, low_open=True, unit="N m")
        self.s_smooth = check_number(s_smooth, "s_smooth", 0.0, low_open=True, unit="rad/s")
        self.forgetting = check_number(forgetting, "forgetting", 0.0, 1.0, high_open=True)
        self.q_cutoff_hz = check_number(q_cutoff_hz, "q_cutoff_hz", 0.0, unit="Hz")
        self.sigma_bound = check_number(sigma_bound, "sigma_bound", 0.0, low_open=True, unit="rad/s^2") \
            if sigma_bound != float("inf") else float("inf")
        self.seed = check_int(seed, "seed", 0)
        self.omega_bounds = check_window(omega_bounds, "omega_bounds", unit="N m")

    # --- episode ---------------------------------------------------------------------------------
    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        names = [a.name for a in description.actuators]
        self._index = {n: i for i, n in enumerate(names)}
        self.has_fes = "stimulation_L" in self._index
        self.has_knee_motor = "knee_motor_L" in self._index
        if description.K_m is None:
            raise ValueError("rnnilsc: the env description gives no hip motor constant K_m")
        self._K_m = float(description.K_m)
        subject = description.subject
        self._twin = SymbolicTree(body_tree(subject.values))
        task = description.task
        self.dt = float(description.dt)
        self.trial_steps = max(int(round(task.trial_s / self.dt)), 1)
        t = np.arange(self.trial_steps + 1) * self.dt
        ref = task.trial_reference(t)  # (2, steps + 1), one trial, ending standing
        self._ref_d = np.gradient(ref, self.dt, axis=1)
        self._ref_dd = np.gradient(self._ref_d, self.dt, axis=1)
        nyquist_hz = 0.5 / self.dt
        if self.q_cutoff_hz >= nyquist_hz:
            raise ConfigError(f"q_cutoff_hz must be below the control step's Nyquist frequency {nyquist_hz:g} Hz "
                              f"(or 0: no filter), got {self.q_cutoff_hz!r}")
        self._q_filter = butter(2, self.q_cutoff_hz / nyquist_hz) if self.q_cutoff_hz > 0.0 else None
        rng = np.random.default_rng(self.seed)
        shape = (2, 2, self.trial_steps + 1)  # leg, joint, trial step
        self.sigma = np.zeros(shape)
        self.nets = [[_Net(7, self.nn_hidden, rng) for _ in JOINTS] for _ in LEGS]
        self.R = np.zeros((2, 7))
        self.R[:, 0] = 0.5 * self.omega0  # psi = R.phi + |R.phi| + beta ~ omega0 at the start
        self.v = np.zeros((2, 2))
        self.trial = 0
        self._X: list[np.ndarray] = []
        self._s: list[np.ndarray] = []
        self._k: list[int] = []
        self._iota_trace: list[float] = []
        self._last_u = 0.0

    def _iota(self) -> float:
        if not self.has_fes:
            return 0.0
        if not self.has_knee_motor:
            return 1.0
        return float(self.iotas[min(self.trial, len(self.iotas) - 1)])

    def _learn(self) -> None:
        """The iteration update at a trial boundary (eqs. 4.29-4.31, 4.34)."""
        if not self._s:
            return
        S, X, K = np.array(self._s), np.array(self._X), np.array(self._k)
        keep = 1.0 - self.forgetting
        self.sigma *= keep
        for leg in range(2):
            for j in range(2):
                self.sigma[leg, j, K] -= self.b_q_gamma * S[:, leg, j]  # f_1 = 1
                net = self.nets[leg][j]
                target = keep * net(X) - self.xi_gamma * S[:, leg, j]
                net.fit(X, target, self.nn_rate, self.nn_epochs)
        if self._q_filter is not None:
            self.sigma = filtfilt(*self._q_filter, self.sigma, axis=-1)
        np.clip(self.sigma, -self.sigma_bound, self.sigma_bound, out=self.sigma)
        self._X, self._s, self._k = [], [], []
        self.v[:] = 0.0

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        trial = int(info["trial"])
        if trial != self.trial:
            self._learn()
            self.trial = trial
        k = min(int(round(float(info["trial_time"]) / self.dt)), self.trial_steps)
        phi = np.asarray(info["angle"], dtype=float)
        dphi = np.asarray(info["angular_velocity"], dtype=float)
        y, yd = phi[1:], dphi[1:]
        e = np.asarray(info["reference"], dtype=float) - y
        ed = self._ref_d[:, k] - yd
        s = self.lambda1 * e + self.lambda2 * ed  # same for both legs: the lumped chain
        X = np.concatenate([[1.0], phi, 0.3 * dphi])
        q = hinge_from_anatomical(phi)
        b = np.diag(np.linalg.inv(np.array(self._twin.mass_matrix(q))))[1:]  # (M^-1)_jj, knee and hip
        sgn = np.tanh(s / self.s_smooth)
        U = np.zeros((2, 2))
        for leg in range(2):
            f2 = np.array([self.nets[leg][j](X[None, :])[0] for j in range(2)])
            U[leg] = (self._ref_dd[:, k] + (self.lambda1 / self.lambda2) * ed + self.alpha3 * s
                      + (4.0 / 3.0) * self.alpha2 * sgn - self.v[leg] - self.sigma[leg, :, k] - f2)
            self.v[leg] += self.dt * (-self.beta1 * s - self.beta2 * self.v[leg])
        self._X.append(X)
        self._s.append(np.stack([s, s]))
        self._k.append(k)
        iota = self._iota()
        self._iota_trace.append(iota)
        torque = 0.5 * U / b  # per leg: half the lumped joint's torque (N m, flexion positive)
        action = np.zeros(len(self._index))
        for leg, side in enumerate(LEGS):
            self._knee(leg, side, float(torque[leg, 0]), iota, X, float(s[0]), phi, dphi, action)
            i_hip = torque[leg, 1] / self._K_m
            i_max = self.action_map.high[self._index[f"hip_motor_{side}"]]
            action[self._index[f"hip_motor_{side}"]] = np.clip(i_hip / i_max, -1.0, 1.0)
        return action.astype(np.float32)

    def _knee(self, leg: int, side: str, knee: float, iota: float, X: np.ndarray, s: float, phi: np.ndarray,
              dphi: np.ndarray, action: np.ndarray) -> None:
        """Allocate one leg's knee torque ``knee`` (N m, flexion positive) between its quadriceps and
        its knee motor with the fixed ratio ``iota`` (eqs. 4.19-4.23), writing ``action``."""
        if self.has_fes:
            omega = self._projected_gain(leg, X)
            psi = omega + abs(omega) + self.beta
            u_f = float(np.clip(iota * (-knee) / psi, 0.0, 1.0))  # the quadriceps extend the knee
            self.R[leg] += self.omega_rate * self.dt * X * u_f * s  # eq. 4.33
            action[self._index[f"stimulation_{side}"]] = 2.0 * u_f - 1.0
        if self.has_knee_motor:
            tau_max = self.action_map.high[self._index[f"knee_motor_{side}"]]
            action[self._index[f"knee_motor_{side}"]] = np.clip((1.0 - iota) * knee / tau_max, -1.0, 1.0)

    def _projected_gain(self, leg: int, X: np.ndarray) -> float:
        """``Omega_hat = R^T X`` after projecting ``R`` onto ``{R : low <= R^T X <= high}`` (the nearest
        point, a step along ``X``)."""
        omega = float(self.R[leg] @ X)
        low, high = self.omega_bounds
        if omega < low or omega > high:
            target = min(max(omega, low), high)
            self.R[leg] += (target - omega) * X / float(X @ X)
            omega = target
        return omega

    @property
    def stats(self) -> dict[str, Any]:
        return {"iota": np.array(self._iota_trace)}
