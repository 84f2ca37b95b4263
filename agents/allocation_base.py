"""What every plant's allocation mode shares, and the dispatch to a plant's allocation.

A plant offers allocation mode through its registry record: ``PlantRecord.allocator`` is the entry
point of an :class:`AllocationKind` (its config class, batched allocator class and single-env
wrapper class), e.g. ``"agents.allocation:KNEE_ALLOCATION"``. :func:`allocation_config_for`,
:func:`make_allocator` and :func:`make_allocation_wrapper` read it, so nothing here names a plant
or an env id, and the plant modules (:mod:`agents.allocation`, :mod:`agents.cycle_allocation`)
import this module, never each other.

An allocator (batched over ``num_envs``) has ``action_space``, ``observation_space(env_space)``,
``observation_names``, ``start(obs, info)``, ``command(action) -> (env_action, diagnostics)``,
``update(obs, info)`` and the observer estimates ``a_hat``, ``mu_hat``. An allocator whose model
follows each episode's subject also has ``use_subjects(subjects, indices)``, which the wrapper and the
SB3 adapter call with the plant subjects before ``start``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any, Protocol, Self, SupportsFloat, cast

import gymnasium as gym
import numpy as np

from baselines.base import Policy
from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.registry import load_entry, plant_of_env
from fes_gym.validation import check_keys

LIMIT_STIM, LIMIT_MOTOR = "stimulation_max", "motor_current_max"
"""Values of ``info["allocation_limit"]`` (joined by ``"+"`` when both bind)."""


def _description(env: gym.Env) -> EnvDescription:
    """The description of a fes-gym env (below any wrappers)."""
    return cast(Any, env.unwrapped).description


class AllocationSettings(Protocol):
    """An allocation config: built from a YAML mapping, written back as a dict."""

    def to_dict(self) -> dict[str, Any]: ...


AnyAllocationConfig = AllocationSettings


def check_measured(description: EnvDescription) -> None:
    """Refuse an env that observes its hidden states: an allocator runs its own observers of them."""
    if description.observe != "measured":
        raise ConfigError("allocation mode estimates fatigue itself: the env must use observe='measured', "
                          f"got {description.observe!r}")

def checked_action(action: Any, num_envs: int, size: int) -> np.ndarray:
    """The agent's batched action as a ``(num_envs, size)`` float array, refused unless every entry
    is finite and in [-1, 1] (an allocator never clips the agent's action)."""
    A = np.asarray(action, dtype=np.float64).reshape(num_envs, -1)
    if A.shape[1] != size:
        raise ValueError(f"allocation action must have {size} entries per env, got shape {A.shape}")
    if not np.all(np.abs(A) <= 1.0):  # also false for NaN
        raise ValueError(f"allocation action must be finite and in [-1, 1], got {A.tolist()}")
    return A

class AllocationConfigBase:
    """``from_mapping`` and ``to_dict`` of a plant's allocation config, a dataclass with a
    ``model_subject`` field (a subject id, ``None`` or a loaded subject, written back as its id)."""

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any] | None) -> Self:
        """Build from a YAML mapping; unknown keys raise naming the allowed ones."""
        return cls(**check_keys(values or {}, "allocation", [f.name for f in fields(cast(Any, cls))]))

    def to_dict(self) -> dict[str, Any]:
        d = asdict(cast(Any, self))
        if not isinstance(d["model_subject"], (str, type(None))):
            subject = cast(Any, self).model_subject
            d["model_subject"] = getattr(subject, "id", str(subject))
        return d


class AllocationWrapperBase(gym.Wrapper):
    """Allocation mode for one env: the agent's action goes through the plant's allocator.

    ``info`` of ``step`` gains the allocator's diagnostics (scalars; ``allocation_limit`` a string)
    and every ``info`` the observer estimates (:meth:`_add_estimates`). Subclasses name the
    ``allocator_class`` and ``config_class``.
    """

    allocator_class: type
    config_class: type

    def __init__(self, env: gym.Env, config: Any | None = None, model: Any | None = None) -> None:
        super().__init__(env)
        self.allocator = self.allocator_class(config or self.config_class(), _description(env), 1, model)
        self.action_space = self.allocator.action_space
        self.observation_space = self.allocator.observation_space(env.observation_space)

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        if hasattr(self.allocator, "use_subjects"):
            self.allocator.use_subjects([cast(Any, self.env.unwrapped).subject], [0])
        aug = self.allocator.start(obs[None], info)
        self._add_estimates(info)
        return aug[0], info

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        env_action, diag = self.allocator.command(np.asarray(action)[None])
        obs, reward, terminated, truncated, info = self.env.step(env_action[0])
        aug = self.allocator.update(obs[None], info)
        info.update({k: (v[0] if k == "allocation_limit" else float(v[0])) for k, v in diag.items()})
        self._add_estimates(info)
        return aug[0], reward, terminated, truncated, info

    def _add_estimates(self, info: dict) -> None:
        """Add the observers' ``fatigue_estimate`` and ``activation_estimate`` of the one env."""
        raise NotImplementedError


@dataclass(frozen=True)
class AllocationKind:
    """A plant's allocation mode: the classes a registry record's ``allocator`` names."""

    config_class: Any
    allocator_class: Any
    wrapper_class: type[AllocationWrapperBase]

    def config(self, values: Mapping[str, Any] | None) -> Any:
        """The config from a YAML mapping (unknown keys raise)."""
        return self.config_class.from_mapping(values)


def allocation_kind(env_id: str) -> AllocationKind:
    """The allocation mode of the plant behind ``env_id`` (its record's ``allocator``)."""
    record = plant_of_env(env_id)
    if record.allocator is None:
        raise ConfigError(f"env {env_id!r}: plant {record.name!r} has no allocation mode")
    kind = load_entry(record.allocator)
    if not isinstance(kind, AllocationKind):
        raise ConfigError(f"plant {record.name!r}: allocator {record.allocator!r} is not an AllocationKind")
    return kind


def _checked(config: Any, env_id: str) -> AllocationKind:
    kind = allocation_kind(env_id)
    if not isinstance(config, kind.config_class):
        raise ConfigError(f"allocation for {env_id} must be a {kind.config_class.__name__}, got {config!r}")
    return kind


def allocation_config_for(env_id: str, values: Mapping[str, Any] | None) -> Any:
    """The allocation settings of ``env_id``'s plant from a YAML mapping."""
    return allocation_kind(env_id).config(values)


def make_allocator(config: Any, description: EnvDescription, num_envs: int = 1, model: Any = None) -> Any:
    """The allocator of the env ``description`` for ``config`` (which must be its plant's kind)."""
    return _checked(config, description.env_id).allocator_class(config, description, num_envs, model)


def make_allocation_wrapper(env: gym.Env, config: Any, model: Any = None) -> gym.Wrapper:
    """The single-env allocation wrapper of ``env``'s plant."""
    return _checked(config, _description(env).env_id).wrapper_class(env, config, model)


class FixedShareBase(Policy):
    """A plant's allocation mode with a constant FES share instead of a learned one: the
    baseline beside the learned allocation. A leaf sets ``allocator_class`` and, in its
    ``__init__``, the checked ``share`` (one value or one per share group, in [0, 1]), its
    allocation ``config`` and ``_limits = {}``."""

    model_based = True  # the allocator's muscle and outer law come from the model given at reset
    allocator: Any = None  # built at reset, with the model given there
    allocator_class: Any
    share: Any
    config: Any
    _limits: dict[str, int]

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        self.allocator = self.allocator_class(self.config, description, 1, model)
        self._fresh = True
        self._limits = {}

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        if self.allocator is None:
            raise RuntimeError("call reset() before act()")
        batch = np.asarray(obs, dtype=np.float32)[None]
        if self._fresh:
            self.allocator.start(batch, info)
            self._fresh = False
        else:
            self.allocator.update(batch, info)
        env_action, diag = self.allocator.command(np.atleast_1d(2.0 * self.share - 1.0)[None])
        limit = diag["allocation_limit"][0]
        if limit:
            self._limits[limit] = self._limits.get(limit, 0) + 1
        return env_action[0]

    @property
    def stats(self) -> dict[str, Any]:
        """The number of steps each allocation limit bound."""
        return {"allocation_limit_steps": dict(self._limits)}
