"""Plant models: one module per plant, each a dynamics function written once for every backend."""

from .knee import InfeasibleTargetError, KneePlant

__all__ = ["InfeasibleTargetError", "KneePlant"]
