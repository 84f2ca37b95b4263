"""The walker's analyses of ``fes-gym reproduce`` (seed 002 sec. 2.4): the Poincare map of a
designed gait's hybrid zero dynamics (:class:`fes_gym.plants.walker_zero_dynamics.ZeroDynamics`,
ideal output control), as :func:`.reproduce_analyses.analysis` functions."""

from __future__ import annotations

import numpy as np

from ..plants.walker import walker_model
from ..plants.walker_gait import designed_gait
from ..plants.walker_zero_dynamics import ZeroDynamics
from ..subjects import load_subject
from ..validation import check_int, check_number
from .reproduce_analyses import analysis

SPEED_GRID_MPS = np.round(np.arange(0.5, 1.501, 0.05), 3)
"""Pre-impact hip speeds (m/s) on which the return map's domain is found (seed 002 Fig. 6's range)."""


@analysis("fixed_point_mps", "eigenvalue", "defined_from_mps", "defined_to_mps", "return_mps", "return_walk_mps")
def zero_dynamics_poincare(subject: str, start_mps: float = 1.1, steps: int = 25) -> dict[str, object]:
    """The restricted Poincare map of ``subject``'s designed gait over the pre-impact hip speed.

    Returns the fixed point (m/s), the map's slope there, the lowest and highest speed of
    :data:`SPEED_GRID_MPS` where the map is defined, and the walk of ``steps`` steps from
    ``start_mps`` (``return_walk_mps``, each step's pre-impact speed; ``return_mps`` its last, NaN
    where the map stopped being defined).
    """
    start = check_number(start_mps, "start_mps", 0.0, 10.0)
    n = check_int(steps, "steps", 1)
    sub = load_subject(subject)
    zd = ZeroDynamics(walker_model(sub), designed_gait(sub))
    grid = zd.return_map(SPEED_GRID_MPS)
    defined = SPEED_GRID_MPS[np.isfinite(grid)]
    walk, v = [], start
    for _ in range(n):
        nxt = zd.step_from(v)["next"]
        if nxt is None:
            break
        walk.append(float(nxt))
        v = nxt
    return {"fixed_point_mps": zd.hip_speed(zd.fixed_point()), "eigenvalue": zd.eigenvalue(),
            "defined_from_mps": float(defined.min()) if defined.size else float("nan"),
            "defined_to_mps": float(defined.max()) if defined.size else float("nan"),
            "return_mps": walk[-1] if len(walk) == n else float("nan"), "return_walk_mps": walk}


__all__ = ["SPEED_GRID_MPS", "zero_dynamics_poincare"]
