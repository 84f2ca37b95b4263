"""Reference policies: the controllers published in the seed dissertations.

Every controller follows :class:`baselines.base.Policy`. :func:`make_policy` builds one by name
from keyword arguments (a YAML config section); trained agents register the prefixes ``ppo:`` and
``sac:`` (see :mod:`agents`).
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from fes_gym.errors import ConfigError

from .base import Policy

# name -> "module:Class" (imported on first use so that the CLI starts fast).
POLICIES: dict[str, str] = {
    "zero": "baselines.simple:ZeroPolicy",
    "motor_only": "baselines.simple:MotorOnlyPD",
    "pd": "baselines.pid:PDController",
    "pid": "baselines.pid:PIDController",
    "fatigue_compensation_nn": "baselines.fatigue_compensation_nn:FatigueCompensationNN",
    "nmpc": "baselines.nmpc:GradientProjectionNMPC",
    "nmpc_casadi": "baselines.nmpc:CasadiNMPC",
    "dca": "baselines.dca:GradientProjectionDCA",
    "dca_casadi": "baselines.dca:CasadiDCA",
    "switching_stsmc": "baselines.switching_stsmc:SwitchingSTSMC",
    # ORACLE upper bound (issue 10): knows the plant; no real controller can reach it
    "optimal_allocation": "baselines.optimal_allocation:OptimalAllocation",
    # FES cycling (seed 001, Cousin 2019)
    "cadence_power_a": "baselines.cadence_power:CadencePowerA",
    "cadence_power_b": "baselines.cadence_power:CadencePowerB",
    "cadence_power_c": "baselines.cadence_power:CadencePowerC",
    "admittance": "baselines.admittance:AdmittanceController",
    "adaptive_admittance": "baselines.adaptive_admittance:AdaptiveAdmittance",
    "neuroadaptive_admittance": "baselines.neuroadaptive_admittance:NeuroadaptiveAdmittance",
    # sit-to-stand (seed 002, Molazadeh 2020)
    "rnnilsc": "baselines.rnnilsc:RNNILSC",
    "nnilc_mpc": "baselines.nnilc_mpc:NNILCMPC",
    # walkers with impacts (seed 002, Molazadeh 2020)
    "switching_stsmc_vc": "baselines.switching_stsmc_vc:SwitchingSTSMCVC",
    "switching_ilc_vc": "baselines.switching_ilc_vc:SwitchingILCVC",
    # gait with SEAHO's knee clutch (seed 000 ch. 8)
    "fsm_seaho": "baselines.fsm_seaho:FSMSEAHO",
}


def policy_class(name: str) -> type[Policy]:
    """The class registered under ``name``; unknown names raise with the known ones listed."""
    if name not in POLICIES:
        raise ValueError(f"unknown policy {name!r}; known policies: {sorted(POLICIES)}")
    module, cls = POLICIES[name].split(":")
    return getattr(import_module(module), cls)


def make_policy(name: str, **config: Any) -> Policy:
    """Create the policy ``name`` from its config; unknown config keys raise ``ValueError``, bad
    values the policy's :class:`~fes_gym.errors.ConfigError`."""
    cls = policy_class(name)
    try:
        return cls(**config)
    except ConfigError:  # a TypeError too, but already names the field
        raise
    except TypeError as exc:
        raise ValueError(f"policy {name!r}: bad config {sorted(config)}: {exc}") from exc


__all__ = ["POLICIES", "Policy", "make_policy", "policy_class"]
