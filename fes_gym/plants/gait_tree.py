"""The gait's segment tree on the shared planar core (seed 000 ch. 7 Fig. 7.1; ``shared/spec/gait.md``
sec. 2, 3, 5), built from the subject's segment table so that MuJoCo and the casadi twin read one set
of numbers.

Stance leg (pinned at the stance ankle, axis up, hinge ``th1``), the HAT welded at its top (a point
mass, inertia 1e-4 kg m^2 as the spec says), swing thigh (hinge ``hip``), shank (``knee``) and foot
(``ankle``, ``zero_rad = pi/2`` so that ``theta_4 = phi_a``). Sites: ``heel`` (``heel_m`` behind the
ankle point along the foot) and ``toe`` (the foot's distal end), where the ground acts, and ``hip``.

Coordinates: the hinge angles ``theta`` (MuJoCo's ``qpos``) relate to K16's absolute angles by
``q = S theta + [0, 0, 0, pi/2]`` with ``S`` the lower-triangular ones (spec sec. 5).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from .gait_subject import Link, segment, stance_leg, step_angle
from .planar import BodyTree, Segment, Site

HAT_INERTIA_KGM2 = 1e-4
"""Inertia of the HAT point mass (spec sec. 3: 'use 1e-4')."""
Q_OFFSET = np.array([0.0, 0.0, 0.0, math.pi / 2])
HEEL, TOE, HIP = "heel", "toe", "hip"


def gait_tree(p: Mapping[str, float]) -> BodyTree:
    """The four-link tree of subject values ``p``."""
    st, ft = stance_leg(p), segment(p, "foot")

    def seg(name: str, parent: str | None, joint: str | None, link: Link, **kw: Any) -> Segment:
        return Segment(name, parent, joint, link.length_m, link.mass_kg, link.com_m, link.inertia_kgm2, **kw)

    return BodyTree((
        seg("stance", None, "th1", st, axis="up"),
        Segment("hat", "stance", None, 0.0, p["m_hat"], 0.0, HAT_INERTIA_KGM2),
        seg("thigh", "stance", "hip", segment(p, "thigh")),
        seg("shank", "thigh", "knee", segment(p, "shank")),
        seg("foot", "shank", "ankle", ft, zero_rad=math.pi / 2),
    ), (Site(HEEL, "foot", -p["heel_m"]), Site(TOE, "foot", ft.length_m), Site(HIP, "stance", st.length_m)))


def q_of_theta(theta: Any) -> np.ndarray:
    """K16's absolute angles ``q`` (rad) of hinge angles ``theta`` (last axis of length 4)."""
    return np.cumsum(theta, axis=-1) + Q_OFFSET


def theta_of_q(q: Any) -> np.ndarray:
    """Hinge angles of K16's absolute angles ``q`` (inverse of :func:`q_of_theta`)."""
    d = np.asarray(q, dtype=float) - Q_OFFSET
    return np.concatenate([d[..., :1], np.diff(d, axis=-1)], axis=-1)


def step_poses(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """``(theta0, thetaf)``: start and end of a step (K16 eqs. 7.7, 7.8: ``q0 = [a, -a, -a, pi/2]``,
    ``qf = [-a, a, a, pi/2]``; spec sec. 2: ``theta0 = [a, -2a, 0, a]``)."""
    a = step_angle(p)
    return theta_of_q([a, -a, -a, math.pi / 2]), theta_of_q([-a, a, a, math.pi / 2])
