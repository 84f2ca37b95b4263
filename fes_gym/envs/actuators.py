"""Actuator descriptions and the affine map between normalized and physical commands."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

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


class ActionMap:
    """The normalized action for physical commands given by actuator kind, saturated at the ranges.

    Controllers command physical values (normalized stimulation or pulse widths in us, motor
    currents in A) and saturate them themselves, as the dissertations' controllers do (the env
    never clips); this is the one map from those commands to the agent-side action in [-1, 1]:
    each value is clipped to its actuator's ``[low, high]`` and mapped with the actuator's affine
    :meth:`Actuator.to_normalized`.

    Args:
        actuators: the action channels in action order (``description.actuators``).
    """

    def __init__(self, actuators: Sequence[Actuator]) -> None:
        self.actuators = tuple(actuators)
        self.stimulation_index = np.array([i for i, a in enumerate(self.actuators) if a.kind == "stimulation"],
                                          dtype=int)
        self.motor_index = np.array([i for i, a in enumerate(self.actuators) if a.kind == "motor"], dtype=int)
        self.low = np.array([a.low for a in self.actuators], dtype=float)
        self.high = np.array([a.high for a in self.actuators], dtype=float)
        self._span = self.high - self.low

    def physical(self, stimulation: Any, motor: Any = 0.0) -> np.ndarray:
        """The saturated physical command in actuator order; each kind's value(s) broadcast over
        its channels."""
        value = np.empty(len(self.actuators))
        value[self.stimulation_index] = stimulation
        value[self.motor_index] = motor
        # minimum/maximum rather than np.clip: the same values, a fraction of the call overhead
        return np.minimum(np.maximum(value, self.low), self.high)

    def normalized(self, physical: Any) -> np.ndarray:
        """Normalized action (float32 in [-1, 1]) for a physical command in actuator order."""
        a = 2.0 * (np.asarray(physical, dtype=float) - self.low) / self._span - 1.0
        return np.minimum(np.maximum(a, -1.0), 1.0).astype(np.float32)

    def __call__(self, stimulation: Any, motor: Any = 0.0) -> np.ndarray:
        """Normalized action for stimulation and motor commands (saturated first)."""
        return self.normalized(self.physical(stimulation, motor))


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
    K_m: float | None = None

    @property
    def hybrid(self) -> bool:
        return any(a.kind == "motor" for a in self.actuators)
