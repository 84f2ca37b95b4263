"""The one policy protocol shared by paper controllers and trained agents.

A policy is created from a config (keyword arguments), reset at the start of each episode with the
environment's description (:class:`fes_gym.envs.EnvDescription`) and, for model-based
controllers, a model instance (a :class:`fes_gym.plants.KneePlant` whose subject may differ from
the plant's), then maps ``(obs, info)`` to a normalized action in ``[-1, 1]``.

The ``info`` passed to :meth:`Policy.act` is the one returned by the previous ``reset``/``step``;
it holds the measured physical signals (angle, reference and its derivatives, applied inputs).
A policy must not read ``info["fatigue"]`` or ``info["activation"]`` (the plant's true hidden
states) unless it declares ``needs_full_state = True``.
"""

from __future__ import annotations

from typing import Any, ClassVar, Mapping, Optional

import numpy as np


class Policy:
    """Base class: subclasses implement :meth:`act` and usually :meth:`reset`."""

    name: ClassVar[str] = "policy"
    env_ids: ClassVar[tuple[str, ...]] = ()
    """Env ids the policy applies to (empty: any)."""
    model_based: ClassVar[bool] = False
    """Whether :meth:`reset` expects a model instance."""
    needs_full_state: ClassVar[bool] = False
    """Whether the policy reads the true activation/fatigue (oracle baselines only)."""

    def reset(self, description: Any, model: Optional[Any] = None) -> None:
        """Prepare for a new episode on an env described by ``description``."""
        self.description = description
        self.model = model

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """Normalized action for the current observation."""
        raise NotImplementedError

    def to_action(self, stimulation: float = 0.0, motor_current: float = 0.0) -> np.ndarray:
        """Normalized action for a physical command, saturated at the actuator limits.

        Controllers saturate their own commands (as the dissertations' do); the env itself never
        clips. ``stimulation`` is normalized in [0, 1], ``motor_current`` in A (ignored without motor).
        """
        out = []
        for act in self.description.actuators:
            value = stimulation if act.kind == "stimulation" else motor_current
            value = min(max(float(value), act.low), act.high)
            out.append(act.to_normalized(value))
        return np.clip(np.array(out, dtype=np.float32), -1.0, 1.0)

    @property
    def stats(self) -> dict[str, Any]:
        """Per-episode diagnostics (e.g. ``solve_ms`` list for optimizing controllers)."""
        return {}
