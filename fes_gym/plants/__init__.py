"""Plant models: one module per plant, each a dynamics function written once for every backend."""

from .cycle import CyclePlant, DelayLine
from .knee import InfeasibleTargetError, KneePlant

__all__ = ["CyclePlant", "DelayLine", "InfeasibleTargetError", "KneePlant"]
