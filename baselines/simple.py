"""Trivial reference policies: no actuation, and a motor-only PD loop (the "no FES" baseline)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .base import Policy


class ZeroPolicy(Policy):
    """Applies nothing: zero stimulation and zero motor current (the passive leg)."""

    name = "zero"

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        return self.to_action(0.0, 0.0)


class MotorOnlyPD(Policy):
    """Motor-only PD with gravity/passive feedforward from the model: the hybrid env without FES.

    ``i = (tau_hold(r) + kp e + kd e_dot) / K_m``; the holding torque comes from the model
    instance given at reset (the controller's own subject). Gains in N m/rad and N m s/rad.
    """

    name = "motor_only"
    plants = ("knee",)
    motors = (1,)
    model_based = True

    def __init__(self, kp: float = 60.0, kd: float = 6.0) -> None:
        self.kp, self.kd = float(kp), float(kd)

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        e = info["reference"] - info["angle"]
        e_dot = info["reference_dot"] - info["angular_velocity"]
        tau = self.model.holding_torque(info["reference"]) + self.kp * e + self.kd * e_dot
        return self.to_action(0.0, tau / self.model.K_m)
