"""The designed gaits of the walkers, stored as data (placeholder until the design lands)."""

from __future__ import annotations

import numpy as np

from ..subjects import Subject

_START = np.array([0.39269908, -0.09269908, -0.69269908, -0.82369551, -0.28284686, 1.14166101])


def start_state(subject: Subject) -> np.ndarray:
    """``[q, qd]`` at the start of a step."""
    return _START.copy()
