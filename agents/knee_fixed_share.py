"""The knee's allocation mode with a constant FES share: the constant-share baseline of the front.

The allocator of the shipped knee agents (:class:`agents.allocation.TorqueAllocator`: outer PD + I
torque demand, the share ``s`` of it to FES through the model's muscle and observers, the rest to
the motor) with a fixed ``s`` instead of a learned one. The harness names it ``"share:S"``
(``"share:0.2"``), registered by :func:`register_with_harness`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from fes_gym.errors import ConfigError
from fes_gym.validation import check_number

from .allocation import AllocationConfig, TorqueAllocator
from .allocation_base import FixedShareBase

PREFIX = "share"


class KneeFixedShareAllocation(FixedShareBase):
    """Constant FES share ``share`` in [0, 1] of the outer law's torque demand (0: motor only).

    Args:
        share: the FES share.
        allocation: :class:`~agents.allocation.AllocationConfig` keys (default: the shipped agents').
    """

    name = "knee_fixed_share"
    plants = ("knee",)
    motors = (1,)
    allocator_class = TorqueAllocator

    def __init__(self, share: float = 0.0, allocation: Mapping[str, Any] | None = None) -> None:
        self.share = check_number(share, "share", 0.0, 1.0)
        self.config = AllocationConfig.from_mapping(allocation)
        self._limits = {}


def load(arg: str, **config: Any) -> KneeFixedShareAllocation:
    """``"share:S"`` -> :class:`KneeFixedShareAllocation` with ``share = float(S)``."""
    try:
        share = float(arg)
    except ValueError as exc:
        raise ConfigError(f"policy: 'share:S' needs a number S in [0, 1], got {arg!r}") from exc
    return KneeFixedShareAllocation(share=share, **config)


def register_with_harness() -> None:
    """Register the ``share:`` prefix with the evaluation harness."""
    from fes_gym.evaluation import register_policy_prefix

    register_policy_prefix(PREFIX, load)
