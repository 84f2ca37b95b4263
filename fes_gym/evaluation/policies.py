"""Policy specs, the pluggable policy factory and the controllers' model instances.

A policy spec is a registered name of :data:`baselines.POLICIES` (``"pd"``), a prefixed spec
``"PREFIX:ARG"`` resolved by a loader registered with :func:`register_policy_prefix` (the
:mod:`agents` package registers ``ppo`` and ``sac`` so that ``"ppo:runs/knee/model.zip"`` loads a
trained agent), or a mapping ``{name, config, label}``.

Model-based controllers (``Policy.model_based``) get a model instance built by the ``model_factory``
of the env's plant record (:mod:`fes_gym.registry`); its subject may differ from the plant's
(parameter mismatch).

Applicability: :func:`inapplicable_reason` asks a policy class whether it runs on an env before
any run, through its declared ``check_applicable(description)`` (raising ``ConfigError``), else its
``plants`` (registry plant names; empty or absent: any) and ``env_ids`` (empty or absent: any).
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import ConfigError
from ..registry import env_ids, load_entry, plant_of_env, policy_library

PolicyLoader = Callable[..., Any]
"""``loader(arg: str, **config) -> Policy`` for a prefixed spec ``"PREFIX:ARG"`` (``config`` is the
spec's ``config`` mapping, usually empty)."""

POLICY_PREFIXES: dict[str, PolicyLoader] = {}
"""Registered spec prefixes (``"ppo"`` -> loader)."""

PREFIX_PROVIDERS: list[str] = ["agents.policy:register_with_harness", "agents.knee_fixed_share:register_with_harness"]
"""``"module:function"`` hooks called (once each, on demand) when a spec names a prefix that is not
registered yet; each function registers its prefixes. A missing module is ignored."""

_POLICY_KEYS = ("name", "config", "label")
_providers_done: set[str] = set()


def register_policy_prefix(prefix: str, loader: PolicyLoader) -> None:
    """Resolve specs ``"<prefix>:<arg>"`` with ``loader(arg, **config)``, which returns a Policy.

    Re-registering a prefix replaces its loader (e.g. on module reload).
    """
    if not (isinstance(prefix, str) and prefix.isidentifier()):
        raise ValueError(f"policy prefix must be an identifier such as 'ppo', got {prefix!r}")
    if not callable(loader):
        raise ValueError(f"loader for prefix {prefix!r} must be callable, got {type(loader).__name__}")
    POLICY_PREFIXES[prefix] = loader


def _known_names() -> list[str]:
    return sorted(policy_library().POLICIES)


def _allowed_specs() -> str:
    prefixes = [f"{p}:PATH" for p in sorted(POLICY_PREFIXES)]
    return f"registered policies {_known_names()}" + (f" or prefixed specs {prefixes}" if prefixes else "")


def load_prefix_providers() -> None:
    """Call every :data:`PREFIX_PROVIDERS` hook not called yet (missing modules are skipped)."""
    for hook in PREFIX_PROVIDERS:
        if hook in _providers_done:
            continue
        module, _, func = hook.partition(":")
        try:
            mod = importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name is not None and module.startswith(exc.name):
                _providers_done.add(hook)  # the providing package is not installed
                continue
            raise ConfigError(f"importing {module} (provider of policy prefixes) failed: {exc}") from exc
        except Exception as exc:
            raise ConfigError(f"importing {module} (provider of policy prefixes) failed: "
                              f"{type(exc).__name__}: {exc}") from exc
        _providers_done.add(hook)
        if func:
            getattr(mod, func)()


def _loader_for(prefix: str) -> PolicyLoader:
    if prefix not in POLICY_PREFIXES:
        load_prefix_providers()
    if prefix not in POLICY_PREFIXES:
        raise ConfigError(f"policy: unknown prefix {prefix!r}; use {_allowed_specs()}")
    return POLICY_PREFIXES[prefix]


@dataclass(frozen=True)
class PolicySpec:
    """One policy of a sweep.

    Attributes:
        name: a registered name (``"pd"``) or a prefixed spec (``"ppo:PATH"``).
        config: keyword arguments of the policy (YAML ``config``).
        label: how results, tables and plots name it (default: ``name``).
    """

    name: str
    config: Mapping[str, Any] = field(default_factory=dict)
    label: str = ""

    def __post_init__(self) -> None:
        if not self.label:
            object.__setattr__(self, "label", self.name)

    @property
    def prefix(self) -> str | None:
        """The loader prefix of a ``"PREFIX:ARG"`` spec, else ``None``."""
        return self.name.split(":", 1)[0] if ":" in self.name else None

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "config": dict(self.config), "label": self.label}


def parse_policy_spec(spec: Any, where: str = "policy") -> PolicySpec:
    """Validate a spec (string or ``{name, config, label}``) without importing the policy."""
    if isinstance(spec, str):
        spec = {"name": spec}
    if not isinstance(spec, Mapping):
        raise ConfigError(f"{where}: expected a policy name or a mapping {{name, config, label}}, got {spec!r}")
    unknown = sorted(set(spec) - set(_POLICY_KEYS))
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; allowed: {list(_POLICY_KEYS)}")
    name = spec.get("name")
    if not isinstance(name, str) or not name:
        raise ConfigError(f"{where}: 'name' must be one of {_allowed_specs()}, got {name!r}")
    config = spec.get("config") or {}
    if not isinstance(config, Mapping):
        raise ConfigError(f"{where}: 'config' must be a mapping of keyword arguments, got {config!r}")
    label = spec.get("label", name)
    if not isinstance(label, str) or not label:
        raise ConfigError(f"{where}: 'label' must be a non-empty string, got {label!r}")
    if ":" in name:
        _loader_for(name.split(":", 1)[0])
    elif name not in _known_names():
        raise ConfigError(f"{where}: unknown policy {name!r}; use {_allowed_specs()}")
    return PolicySpec(name=name, config=dict(config), label=label)


def policy_class(spec: PolicySpec) -> type | None:
    """The class of a registered-name spec (imports its module); ``None`` for prefixed specs.

    Raises whatever the import raises (a module that does not exist yet raises ``ImportError``).
    """
    if spec.prefix is not None:
        return None
    return policy_library().policy_class(spec.name)


def unavailable_reason(spec: PolicySpec) -> str | None:
    """Why the policy cannot be built now (its module is missing or broken), or ``None``.

    Bad config keys of an importable policy raise :class:`ConfigError` instead: that is a
    mistake in the config, not a missing controller.
    """
    try:
        cls = policy_class(spec)
    except Exception as exc:  # a controller still being written may fail to import in any way
        return f"policy {spec.name!r} is not importable yet ({type(exc).__name__}: {exc})"
    if cls is not None:
        _check_config_keys(cls, spec)
    return None


def _check_config_keys(cls: type[Any], spec: PolicySpec) -> None:
    params = inspect.signature(cls.__init__).parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return
    allowed = [n for n, p in params.items() if n != "self" and p.kind is not inspect.Parameter.VAR_POSITIONAL]
    unknown = sorted(set(spec.config) - set(allowed))
    if unknown:
        raise ConfigError(f"policy {spec.label!r}: unknown config key(s) {unknown}; allowed: {allowed}")


def inapplicable_reason(policy: Any, env_id: str, description: Any) -> str | None:
    """Why ``policy`` (a policy class or instance) does not run on ``env_id``, or ``None`` if it does.

    Asks, in order: the declared ``env_ids`` (empty or absent: any env), the declared ``plants``
    (registry plant names; empty or absent: any plant) and ``check_applicable(description)``
    (raising :class:`ConfigError`), each where the policy has it.
    """
    env_ids_ = tuple(getattr(policy, "env_ids", None) or ())
    if env_ids_ and env_id not in env_ids_:
        return f"declares env_ids {list(env_ids_)}"
    plants = tuple(getattr(policy, "plants", None) or ())
    plant = plant_of_env(env_id).name
    if plants and plant not in plants:
        return f"runs on the plants {list(plants)}, not on {plant!r}"
    check = getattr(policy, "check_applicable", None)
    if callable(check):
        try:
            check(description)
        except ConfigError as exc:
            return str(exc)
    return None


def build_policy(spec: PolicySpec) -> Any:
    """A fresh policy instance for one episode."""
    if spec.prefix is not None:
        return _loader_for(spec.prefix)(spec.name.split(":", 1)[1], **spec.config)
    return policy_library().make_policy(spec.name, **spec.config)


# --- model instances for model-based controllers --------------------------------------------------
ModelFactory = Callable[..., Any]
"""``factory(subject, description, env_kwargs, **model_kwargs) -> model`` (a plant record's ``model_factory``)."""


def model_factory(env_id: str, where: str = "") -> ModelFactory:
    """The model factory of the env's plant record; an env whose plant has none raises ``ConfigError``."""
    entry = plant_of_env(env_id).model_factory
    if entry is None:
        with_one = [e for e in env_ids() if plant_of_env(e).model_factory is not None]
        raise ConfigError(f"{where + ': ' if where else ''}env {env_id!r} has no model factory for model-based "
                          f"policies; envs with one: {with_one}")
    return load_entry(entry)


def check_model_kwargs(env_id: str, model_kwargs: Mapping[str, Any], where: str) -> None:
    """Validate ``model_kwargs`` against the env's model factory signature."""
    if not model_kwargs:
        return
    params = list(inspect.signature(model_factory(env_id, where)).parameters)[3:]
    unknown = sorted(set(model_kwargs) - set(params))
    if unknown:
        raise ConfigError(f"{where}: unknown model_kwargs key(s) {unknown}; allowed: {params}")


def make_model(env_id: str, subject: Any, description: Any, env_kwargs: Mapping[str, Any],
               model_kwargs: Mapping[str, Any]) -> Any:
    """The model instance for a model-based policy on ``env_id``."""
    return model_factory(env_id)(subject, description, env_kwargs, **model_kwargs)
