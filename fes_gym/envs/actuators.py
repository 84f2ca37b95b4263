"""Actuator descriptions and the affine map between normalized and physical commands."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

import numpy as np


@dataclass(frozen=True)
class Actuator:
    """One action channel.

    The agent acts in ``[-1, 1]``; the plant receives ``low + (a + 1) / 2 * (high - low)``.

    Attributes:
        name: e.g. ``"stimulation"``, ``"motor"``.
        kind: ``"stimulation"`` or ``"motor"``.
        unit: unit of the physical value (``"1"`` for normalized stimulation, ``"A"``).
        low, high: physical range.
    """

    name: str
    kind: str
    unit: str
    low: float
    high: float

    def to_physical(self, a: Any) -> Any:
        """Physical command for normalized ``a`` in [-1, 1]."""
        return self.low + (np.asarray(a) + 1.0) * (0.5 * (self.high - self.low))

    def to_normalized(self, value: Any) -> Any:
        """Normalized command producing the physical ``value`` (inverse of :meth:`to_physical`)."""
        return 2.0 * (np.asarray(value) - self.low) / (self.high - self.low) - 1.0


@dataclass(frozen=True)
class EnvDescription:
    """What a policy may know about an environment before the episode starts.

    Attributes:
        env_id: registered id.
        dt: control period (s).
        actuators: the action channels, in action order.
        observation_names: names of the observation entries, in order.
        observe: ``"measured"`` or ``"full"``.
        subject: the plant's subject (a model-based controller should build its *own* model,
            possibly of another subject, rather than use this one).
        task: the task (reference, duration, disturbances).
        K_m: motor torque constant (N m/A), ``None`` without motor.
    """

    env_id: str
    dt: float
    actuators: tuple[Actuator, ...]
    observation_names: tuple[str, ...]
    observe: str
    subject: Any
    task: Any
    K_m: Optional[float] = None

    @property
    def hybrid(self) -> bool:
        return any(a.kind == "motor" for a in self.actuators)

    def to_normalized(self, physical: Any) -> np.ndarray:
        """Normalized action for physical commands given in actuator order."""
        return np.array([act.to_normalized(v) for act, v in zip(self.actuators, physical)], dtype=np.float32)
