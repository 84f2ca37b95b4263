"""The built-in plants' registry records, one module each (see :mod:`fes_gym.registry`)."""

from . import knee, cycle, gait, sit_to_stand  # noqa: I001  (listing order)

__all__ = ["knee", "cycle", "gait", "sit_to_stand"]
