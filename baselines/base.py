"""The one policy protocol shared by paper controllers and trained agents.

A policy is created from a config (keyword arguments), reset at the start of each episode with the
environment's description (:class:`fes_gym.envs.EnvDescription`) and, for model-based
controllers, a model instance (a plant core such as :class:`fes_gym.plants.KneePlant` whose
subject may differ from the plant's), then maps ``(obs, info)`` to a normalized action in
``[-1, 1]``.

The ``info`` passed to :meth:`Policy.act` is the one returned by the previous ``reset``/``step``;
it holds the measured physical signals (angle, reference and its derivatives, applied inputs).
A policy must not read ``info["fatigue"]`` or ``info["activation"]`` (the plant's true hidden
states) unless it declares ``needs_full_state = True``.

Applicability is declared, not discovered by a crash: ``plants`` names the registry plants a
policy runs on and ``motors`` the numbers of motor actuators it needs; :meth:`Policy.check_applicable`
(a classmethod, so the harness can ask before building the policy) raises
:class:`~fes_gym.errors.ConfigError` naming the env and the envs the policy supports.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from typing import Any, ClassVar, cast

import gymnasium as gym
import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.envs.actuators import ActionMap
from fes_gym.errors import ConfigError
from fes_gym.registry import env_ids, plant_of_env


@cache
def default_description(env_id: str) -> EnvDescription:
    """The description of ``env_id`` built with its default kwargs (for applicability listings)."""
    env = gym.make(env_id)
    try:
        return cast(Any, env.unwrapped).description
    finally:
        env.close()


class Policy:
    """Base class: subclasses implement :meth:`act` and usually :meth:`reset`."""

    name: ClassVar[str] = "policy"
    plants: ClassVar[tuple[str, ...]] = ()
    """Registry plant names the policy runs on (empty: every plant)."""
    motors: ClassVar[tuple[int, ...] | None] = None
    """Numbers of ``motor`` actuators the env may have (``None``: any; ``(1,)``: exactly one)."""
    model_based: ClassVar[bool] = False
    """Whether :meth:`reset` expects a model instance."""
    needs_full_state: bool = False
    """Whether the policy reads the true activation/fatigue (oracle baselines only; a class default
    that an instance may override, e.g. a trained agent from its training config)."""

    description: EnvDescription
    model: Any
    action_map: ActionMap
    """Physical commands -> normalized action for the env of the episode (set by :meth:`reset`)."""

    @classmethod
    def applicable(cls, description: EnvDescription) -> bool:
        """Whether the policy runs on the env described by ``description``."""
        if cls.plants and plant_of_env(description.env_id).name not in cls.plants:
            return False
        n_motors = sum(a.kind == "motor" for a in description.actuators)
        return cls.motors is None or n_motors in cls.motors

    @classmethod
    def check_applicable(cls, description: EnvDescription) -> None:
        """Raise :class:`ConfigError` naming the env and the supported ones unless :meth:`applicable`."""
        if not cls.applicable(description):
            raise ConfigError(f"description: policy {cls.name!r} does not run on {description.env_id}; it runs on "
                              f"{cls.supported_text()}")

    @classmethod
    def supported_env_ids(cls) -> tuple[str, ...]:
        """The registered env ids the policy runs on with their default kwargs."""
        return tuple(i for i in env_ids() if cls.applicable(default_description(i)))

    @classmethod
    def supported_text(cls) -> str:
        """The declared applicability in words, with the registered envs that satisfy it."""
        plants = f"plant(s) {list(cls.plants)}" if cls.plants else "any plant"
        motors = "" if cls.motors is None else f" with {' or '.join(str(m) for m in cls.motors)} motor(s)"
        return f"{plants}{motors}: {list(cls.supported_env_ids())}"

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        """Prepare for a new episode on an env described by ``description`` (checked applicable)."""
        type(self).check_applicable(description)
        self.description = description
        self.model = model
        self.action_map = ActionMap(description.actuators)

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        """Normalized action for the current observation."""
        raise NotImplementedError

    def to_action(self, stimulation: float = 0.0, motor_current: float = 0.0) -> np.ndarray:
        """Normalized action for a physical command, saturated at the actuator limits.

        Controllers saturate their own commands (as the dissertations' do); the env itself never
        clips. ``stimulation`` is normalized in [0, 1], ``motor_current`` in A (ignored without motor).
        """
        return self.action_map(stimulation, motor_current)

    @property
    def stats(self) -> dict[str, Any]:
        """Per-episode diagnostics (e.g. ``solve_ms`` list for optimizing controllers)."""
        return {}
