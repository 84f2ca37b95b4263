"""Switching super-twisting control of the walker's virtual constraints (seed 002 ch. 2).

Feedback linearization on the nominal model (eq. 2.16: ``y'' = LgLf h T + Lf^2 h``) and the
variable-gain super-twisting algorithm on each output (eqs. 2.17-2.19, constant gains as in seed 000
ch. 5.4)::

    s = eta y + y'
    v = -eta y' - k1 phi1(s) - z,   z' = k2 phi2(s)
    phi1 = |s|^(1/2) sign(s) + k3 s,  phi2 = sign(s)/2 + 3/2 k3 |s|^(1/2) sign(s) + k3^2 s
    T = LgLf^-1 (v - Lf^2 h)

then the fatigue-switched FES/motor allocation of :mod:`baselines._walker_vc`. Sampled at the
env's control period with a forward-Euler integral ``z``, reset at each impact (a new step starts
from the post-impact output error). Seed 002 prints no gains; the defaults place the linear part
at ``s`` rate ``k1 k3`` and output rate ``eta`` (10 rad/s each), slow enough for 100 Hz sampling.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.validation import check_number

from ._walker_vc import WalkerVCPolicy


def phi1(s: np.ndarray, k3: float) -> np.ndarray:
    return np.sign(s) * np.sqrt(np.abs(s)) + k3 * s


def phi2(s: np.ndarray, k3: float) -> np.ndarray:
    return 0.5 * np.sign(s) + 1.5 * k3 * np.sign(s) * np.sqrt(np.abs(s)) + k3 * k3 * s


class SwitchingSTSMCVC(WalkerVCPolicy):
    """Feedback linearization + VGSTA on the virtual-constraint outputs, fatigue-switched FES/motor."""

    name = "switching_stsmc_vc"
    motors = (2, 4)

    def __init__(self, eta: float = 10.0, k1: float = 2.0, k2: float = 1.0, k3: float = 5.0, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.eta = check_number(eta, "eta", 0.0, low_open=True, unit="1/s")
        self.k1 = check_number(k1, "k1", 0.0, low_open=True)
        self.k2 = check_number(k2, "k2", 0.0)
        self.k3 = check_number(k3, "k3", 0.0)

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        self.z = np.zeros(self.walker.layout.nq - 1)

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        q, qd = np.asarray(info["q"], dtype=float), np.asarray(info["qd"], dtype=float)
        self.observe_fatigue(info)
        self.update_modes(float(info["time"]))
        if info["impact"]:
            self.z[:] = 0.0
        y, yd, LgLf, Lf2 = self.linearization(q, qd)
        s = self.eta * y + yd
        v = -self.eta * yd - self.k1 * phi1(s, self.k3) - self.z
        self.z = self.z + self.dt * self.k2 * phi2(s, self.k3)
        tau = np.linalg.solve(LgLf, v - Lf2)
        assert all(math.isfinite(t) for t in tau)
        return self.allocate(tau, q, qd)
