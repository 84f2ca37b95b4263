"""The designed gaits of the walkers, stored as data (``walker_data/<subject>_gait.json``).

Each file holds the Bezier coefficients of a gait designed by :func:`fes_gym.plants.walker_design.design_gait`
(``scripts/design_walker_gait.py`` writes it), the settings and the design report, and the
periodic orbit's post-impact state, where an episode starts. A subject without its own gait file
(a sampled subject) uses the gait of the :data:`DEFAULT_GAIT_SUBJECT` with its link count.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from ..subjects import Subject
from .walker_constraints import VirtualConstraint
from .walker_zero_dynamics import PHASE, Gait

DATA_DIR = Path(__file__).parent / "walker_data"
DEFAULT_GAIT_SUBJECT = {3: "grizzle2001/walker3", 5: "chevallereau2003/walker5"}


def gait_path(subject_id: str) -> Path:
    return DATA_DIR / f"{subject_id.replace('/', '_')}_gait.json"


@cache
def _load(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text())


def gait_record(subject: Subject) -> dict[str, Any]:
    """The stored design of ``subject`` (or of its link count's :data:`DEFAULT_GAIT_SUBJECT` where
    it has none)."""
    path = gait_path(subject.id)
    return _load(path if path.is_file() else gait_path(DEFAULT_GAIT_SUBJECT[int(subject["n_links"])]))


def designed_gait(subject: Subject) -> Gait:
    rec = gait_record(subject)
    return Gait(np.array(rec["alpha"]), rec["theta_start"], rec["theta_end"])


def virtual_constraint(subject: Subject) -> VirtualConstraint:
    """The outputs ``y = q[1:] - b(w)`` of the designed gait over the phase ``theta = -q[0]``."""
    gait = designed_gait(subject)
    n = gait.alpha.shape[0] + 1
    phase = np.zeros(n)
    phase[0] = PHASE[0]
    return VirtualConstraint(gait.alpha, np.eye(n)[1:], phase, gait.theta_start, gait.theta_end)


def start_state(subject: Subject) -> np.ndarray:
    """``[q, qd]`` at the start of a step of the designed periodic gait."""
    rec = gait_record(subject)
    return np.array(rec["start_q"] + rec["start_qd"], dtype=float)


def write_gait(subject: Subject, gait: Gait, settings: dict[str, Any], report: dict[str, Any],
               start_q: np.ndarray, start_qd: np.ndarray) -> Path:
    path = gait_path(subject.id)
    path.write_text(json.dumps({
        "subject": subject.id, "alpha": gait.alpha.tolist(), "theta_start": gait.theta_start,
        "theta_end": gait.theta_end, "phase": "theta = -q[0] (the stance leg's forward lean)",
        "start_q": np.asarray(start_q).tolist(), "start_qd": np.asarray(start_qd).tolist(),
        "settings": settings, "report": report,
    }, indent=1) + "\n")
    _load.cache_clear()
    return path
