"""Switching iterative-learning sliding-mode control of the walker's virtual constraints (seed 002 ch. 3).

Each step is an iteration ``k``. The output dynamics are split as in eq. 3.17,
``y'' = sigma^T v_f + v_f2 + v_g T + v_d``: ``v_f2 = Lf^2 h`` and ``v_g = LgLf h`` of the nominal
model, and ``sigma^T v_f`` the unknown remainder, learned from step to step. The regressor is a
phase indicator (``v_f`` = 1 in the bin of the phase ``w`` the walker is in, of ``bins`` bins), so
``sigma_hat(w)`` is a phase-indexed estimate of what the nominal model misses. With the error
``e = y_d - y = -y`` (eq. 3.18):

    s = lambda1 e + lambda2 e'
    lambda2 y''_des = -lambda1 y' + alpha1 |s|^(2/3) sgn(s) + 4/3 alpha2 sgn(s) + alpha3 s - v   (3.19)
    v' = -beta1 s - beta2 |s|^(1/3) sgn(s)                                                     (3.21)
    T = v_g^-1 (y''_des - v_f2 - sigma_hat_k(w))
    sigma_hat_k(w) = sigma_hat_(k-1)(w) - q xi mean_w(4 eta / 3 |s|^(1/3) sgn(s) + gamma s)     (3.20)

The update (3.20) is applied at the end of each step from the mean over the samples that fell in
each bin (a previous-iteration ILC: the step's own error teaches the next step), and ``v`` is
reset at each impact. Then the fatigue-switched FES/motor allocation of :mod:`baselines._walker_vc`.
Seed 002 prints no gains; the defaults are chosen for 100 Hz sampling. ``stats["rms_per_iteration"]``
holds the output RMS (rad) of every completed step (seed 002 Fig. 9).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.validation import check_int, check_number

from ._walker_vc import WalkerVCPolicy


def _pow_sign(s: np.ndarray, p: float) -> np.ndarray:
    return np.sign(s) * np.abs(s) ** p


class SwitchingILCVC(WalkerVCPolicy):
    """Phase-indexed ILC + continuous integral sliding mode on the outputs, fatigue-switched FES/motor."""

    name = "switching_ilc_vc"
    motors = (2, 4)

    def __init__(self, lambda1: float = 10.0, lambda2: float = 1.0, alpha1: float = 1.0, alpha2: float = 0.1,
                 alpha3: float = 10.0, beta1: float = 2.0, beta2: float = 0.5, learning_rate: float = 0.5,
                 eta: float = 0.1, gamma: float = 1.0, bins: int = 40, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.lambda1 = check_number(lambda1, "lambda1", 0.0, low_open=True)
        self.lambda2 = check_number(lambda2, "lambda2", 0.0, low_open=True)
        self.alpha1, self.alpha2, self.alpha3 = (check_number(v, n, 0.0) for v, n in
                                                 ((alpha1, "alpha1"), (alpha2, "alpha2"), (alpha3, "alpha3")))
        self.beta1, self.beta2 = check_number(beta1, "beta1", 0.0), check_number(beta2, "beta2", 0.0)
        self.learning_rate = check_number(learning_rate, "learning_rate", 0.0)
        self.eta, self.gamma = check_number(eta, "eta", 0.0), check_number(gamma, "gamma", 0.0)
        self.bins = check_int(bins, "bins", 2, 1000)

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        n_out = self.walker.layout.nq - 1
        self.sigma_hat = np.zeros((self.bins, n_out))
        self.v = np.zeros(n_out)
        self._step_sum, self._step_count = np.zeros((self.bins, n_out)), np.zeros(self.bins)
        self._sq_sum, self._samples = 0.0, 0
        self.rms_per_iteration: list[float] = []

    def _end_iteration(self) -> None:
        seen = self._step_count > 0
        self.sigma_hat[seen] -= self.learning_rate * self._step_sum[seen] / self._step_count[seen, None]
        if self._samples:
            self.rms_per_iteration.append(float(np.sqrt(self._sq_sum / self._samples)))
        self._step_sum[:], self._step_count[:] = 0.0, 0.0
        self._sq_sum, self._samples = 0.0, 0
        self.v[:] = 0.0

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        q, qd = np.asarray(info["q"], dtype=float), np.asarray(info["qd"], dtype=float)
        self.observe_fatigue(info)
        self.update_modes(float(info["time"]))
        if info["impact"]:
            self._end_iteration()
        y, yd, LgLf, Lf2 = self.linearization(q, qd)
        s = -(self.lambda1 * y + self.lambda2 * yd)
        b = min(max(int(self.vc.w(q) * self.bins), 0), self.bins - 1)
        ydd = (-self.lambda1 * yd + self.alpha1 * _pow_sign(s, 2.0 / 3.0) + 4.0 / 3.0 * self.alpha2 * np.sign(s)
               + self.alpha3 * s - self.v) / self.lambda2
        tau = np.linalg.solve(LgLf, ydd - Lf2 - self.sigma_hat[b])
        self.v = self.v + self.dt * (-self.beta1 * s - self.beta2 * _pow_sign(s, 1.0 / 3.0))
        self._step_sum[b] += 4.0 * self.eta / 3.0 * _pow_sign(s, 1.0 / 3.0) + self.gamma * s
        self._step_count[b] += 1
        self._sq_sum += float(y @ y) / len(y)
        self._samples += 1
        return self.allocate(tau, q, qd)

    @property
    def stats(self) -> dict[str, Any]:
        return {**super().stats, "rms_per_iteration": list(self.rms_per_iteration)}
