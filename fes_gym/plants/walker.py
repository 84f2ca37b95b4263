"""N-link planar walkers with impacts (seed 002 ch. 2-3; spec gait.md Appendix A) on the planar core.

A walker is a hybrid system (eq. 2.1): the swing phase ``D q'' + C q' + G = B T`` with the
stance foot pinned, and an instantaneous impact when the swing foot reaches the ground ahead of
the stance foot, followed by the exchange of the legs' roles.

Coordinates are the planar core's hinge coordinates (:mod:`fes_gym.plants.planar`): the stance
leg's absolute angle at the pinned stance foot (``stance_ankle``, unactuated: the one degree of
underactuation), then the relative joint angles, listed depth first::

    three links (Grizzle-Abba-Plestan): stance_ankle, stance_hip, swing_hip
    five links (RABBIT):                stance_ankle, stance_knee, stance_hip, swing_hip, swing_knee

The torso hangs on the stance leg and the swing leg on the torso, so every actuated joint is one
hinge coordinate and ``B = [0; I]``; the anatomical angle of joint ``j`` (flexion positive) is
``sign_j q_j`` (:attr:`WalkerLayout.anatomical_sign`). With every ``zero_rad = 0`` the walker
stands straight at ``q = 0`` (legs and torso vertical).

Impact (spec A.1, after Westervelt et al. 2007 ``transition_three_link.m``): in the extended
coordinates ``q_e = [x, z, q]`` of the same tree on a floating base, with ``E`` the swing foot's
Jacobian,

    [D_e  -E^T] [q_e'+]   [D_e q_e'-]
    [E      0 ] [F    ] = [    0    ]

gives the post-impact velocities and the ground impulse ``F = (F_T, F_N)`` (N s) on the swing
foot; the impact is admissible when ``F_N > 0`` and ``|F_T| <= mu F_N``. Then the legs swap: each
stance segment takes its swing twin's absolute angle (an "up" and a "down" segment with the same
frame angle lie on the same line), a linear map ``R`` of ``q`` and ``q'``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, cached_property
from typing import Any, NamedTuple

import numpy as np

from ..subjects import Subject
from .planar import BodyTree, Segment, Site, SymbolicTree
from .walker_subject import walker_groups

POINT_MASS_INERTIA_KGM2 = 1e-9
"""Inertia given to the point masses (MuJoCo refuses a moving body without one; see Segment)."""


@dataclass(frozen=True)
class WalkerLayout:
    """Names and maps of a walker with ``n_links`` links."""

    n_links: int

    @property
    def joint_names(self) -> tuple[str, ...]:
        if self.n_links == 3:
            return ("stance_ankle", "stance_hip", "swing_hip")
        return ("stance_ankle", "stance_knee", "stance_hip", "swing_hip", "swing_knee")

    @property
    def nq(self) -> int:
        return self.n_links

    @property
    def actuated(self) -> tuple[str, ...]:
        """The actuated joints (every hinge but the stance ankle), in coordinate order."""
        return self.joint_names[1:]

    @property
    def anatomical_sign(self) -> np.ndarray:
        """Per actuated joint: anatomical angle (flexion positive) = sign * hinge coordinate.

        A hip's flexion turns the thigh forward of the torso: ``+`` for the swing hip (the swing
        leg hangs on the torso), ``-`` for the stance hip (the torso sits on the stance leg). A
        knee's flexion turns the shank back of the thigh: ``-`` swing, ``+`` stance.
        """
        signs = {"stance_hip": -1.0, "swing_hip": 1.0, "stance_knee": 1.0, "swing_knee": -1.0}
        return np.array([signs[j] for j in self.actuated])

    @property
    def joint_kind(self) -> tuple[str, ...]:
        """``"hip"`` or ``"knee"`` per actuated joint (which subject muscle rows it uses)."""
        return tuple(j.split("_")[1] for j in self.actuated)

    @property
    def groups(self) -> tuple[str, ...]:
        """The FES groups, flexor then extensor per actuated joint (``stance_hip_flexor`` ...)."""
        return tuple(f"{j}_{side}" for j in self.actuated for side in ("flexor", "extensor"))

    @property
    def leg_segments(self) -> tuple[tuple[str, str], ...]:
        """(stance, swing) segment pairs that swap at an impact."""
        if self.n_links == 3:
            return (("stance_leg", "swing_leg"),)
        return (("stance_shank", "swing_shank"), ("stance_thigh", "swing_thigh"))

    @property
    def swing_foot_segment(self) -> str:
        return self.leg_segments[0][1]


def _inertia(value: float) -> float:
    return max(value, POINT_MASS_INERTIA_KGM2)


def walker_tree(subject: Subject, base: str = "pinned") -> BodyTree:
    """The planar-core tree of a walker subject (pinned at the stance foot, or floating)."""
    v = subject.values
    n = int(v["n_links"])
    torso = ("torso_mass_kg", "torso_length_m", "torso_com_m", "torso_inertia_kgm2")
    m_t, l_t, c_t, i_t = (v[k] for k in torso)
    segments: list[Segment] = []
    if n == 3:
        m, r, c, inertia = (v[f"leg_{f}"] for f in ("mass_kg", "length_m", "com_m", "inertia_kgm2"))
        segments.append(Segment("stance_leg", None, "stance_ankle", r, m, r - c, _inertia(inertia), axis="up"))
        stance_top, swing = "stance_leg", [("swing_leg", "swing_hip", r, m, c, inertia)]
    else:
        ms, ls, cs, i_s = (v[f"shank_{f}"] for f in ("mass_kg", "length_m", "com_m", "inertia_kgm2"))
        mh, lh, ch, i_h = (v[f"thigh_{f}"] for f in ("mass_kg", "length_m", "com_m", "inertia_kgm2"))
        segments.append(Segment("stance_shank", None, "stance_ankle", ls, ms, ls - cs, _inertia(i_s), axis="up"))
        segments.append(Segment("stance_thigh", "stance_shank", "stance_knee", lh, mh, lh - ch, _inertia(i_h),
                                axis="up"))
        stance_top = "stance_thigh"
        swing = [("swing_thigh", "swing_hip", lh, mh, ch, i_h), ("swing_shank", "swing_knee", ls, ms, cs, i_s)]
    if v["hip_mass_kg"] > 0.0:
        segments.append(Segment("hip", stance_top, None, 0.0, v["hip_mass_kg"], 0.0, POINT_MASS_INERTIA_KGM2))
    segments.append(Segment("torso", stance_top, "stance_hip", l_t, m_t, c_t, _inertia(i_t), axis="up"))
    parent, attach = "torso", 0.0  # the swing leg hangs at the hip, the torso's proximal end
    attach_at: float | None
    for name, joint, length, mass, com, inertia in swing:
        attach_at = attach if parent == "torso" else None
        segments.append(Segment(name, parent, joint, length, mass, com, _inertia(inertia), attach_m=attach_at))
        parent = name
    last = segments[-1]
    sites = (Site("stance_foot", segments[0].name, 0.0), Site("hip", "torso", 0.0),
             Site("head", "torso", l_t), Site("swing_foot", last.name, last.length_m))
    return BodyTree(tuple(segments), sites, base=base, gravity_mps2=v["gravity_mps2"])  # type: ignore[arg-type]


class Impact(NamedTuple):
    """One impact: the relabelled post-impact state, the impulse and its admissibility."""

    q: np.ndarray
    qd: np.ndarray
    impulse_Ns: np.ndarray
    """``(F_T, F_N)`` on the swing foot, N s (tangential forward, normal up)."""
    liftoff_mps: np.ndarray
    """``(vx, vz)`` of the old stance foot just after the impact (it should leave the ground)."""
    admissible: bool


class WalkerModel:
    """The casadi twin of a walker subject: swing-phase dynamics, the impact map, kinematics.

    Built once per subject (:func:`walker_model`); every function takes numpy values.
    """

    def __init__(self, subject: Subject) -> None:
        self.subject = subject
        self.layout = WalkerLayout(int(subject["n_links"]))
        self.tree = walker_tree(subject, "pinned")
        self.floating_tree = walker_tree(subject, "floating")
        self.friction_coefficient = subject["friction_coefficient"]
        n = self.layout.nq
        hinge = [s.name for s in self.tree.segments if s.joint is not None]
        angles = self.symbolic.absolute_angles
        phi0 = np.asarray(angles(np.zeros(n))).ravel()
        all_names = [s.name for s in self.tree.segments]
        rows = [all_names.index(h) for h in hinge]
        A = np.column_stack([np.asarray(angles(e)).ravel()[rows] - phi0[rows] for e in np.eye(n)])
        P = np.eye(n)
        for stance, swing in self.layout.leg_segments:
            i, j = hinge.index(stance), hinge.index(swing)
            P[[i, j]] = P[[j, i]]
        self._relabel = np.linalg.solve(A, P @ A)
        self._relabel_offset = np.linalg.solve(A, P @ phi0[rows] - phi0[rows])
        self.B = np.vstack([np.zeros((1, n - 1)), np.eye(n - 1)])

    def __reduce__(self) -> tuple[Any, tuple[Subject]]:
        # casadi symbols do not pickle; the model is a function of its subject (one per process)
        return walker_model, (self.subject,)

    @cached_property
    def symbolic(self) -> SymbolicTree:
        return SymbolicTree(self.tree)

    @cached_property
    def symbolic_floating(self) -> SymbolicTree:
        return SymbolicTree(self.floating_tree)

    def relabel(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Swap the legs' roles: the state in the coordinates of the new stance leg."""
        return self._relabel @ q + self._relabel_offset, self._relabel @ qd

    def impact(self, q: np.ndarray, qd: np.ndarray) -> Impact:
        """The impact map of spec A.1 at the pre-impact state ``(q, qd)`` (swing foot on the ground)."""
        fl = self.symbolic_floating
        qe, qde = np.concatenate([[0.0, 0.0], q]), np.concatenate([[0.0, 0.0], qd])
        De = np.asarray(fl.mass_matrix(qe))
        E = np.asarray(fl.site_jacobian("swing_foot")(qe))
        ne = len(qe)
        K = np.block([[De, -E.T], [E, np.zeros((2, 2))]])
        sol = np.linalg.solve(K, np.concatenate([De @ qde, np.zeros(2)]))
        qde_plus, F = sol[:ne], sol[ne:]
        q_new, qd_new = self.relabel(q, qde_plus[2:])
        admissible = bool(F[1] > 0.0 and abs(F[0]) <= self.friction_coefficient * F[1])
        return Impact(q_new, qd_new, F, qde_plus[:2].copy(), admissible)

    def swing_foot(self, q: np.ndarray) -> np.ndarray:
        """``(x, z)`` of the swing foot relative to the stance foot, m."""
        return np.asarray(self.symbolic.site_position("swing_foot")(q)).ravel()

    def hip_velocity(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """``(vx, vz)`` of the hip, m/s."""
        return np.asarray(self.symbolic.site_velocity("hip")(q, qd)).ravel()

    def angular_momentum(self, qe: np.ndarray, qde: np.ndarray, point: np.ndarray) -> float:
        """Angular momentum about the world point ``point = (x, z)``, kg m^2/s, at an extended state.

        ``p = D_e q_e'``: ``p[2]``, the momentum conjugate to the root's absolute angle, is the
        angular momentum about the base ``O = (x, z)``; ``(p[0], p[1])`` is the linear momentum,
        and ``H_P = H_O + (O - P) x p``.
        """
        p = np.asarray(self.symbolic_floating.mass_matrix(qe)).dot(qde)
        ox, oz = qe[0] - point[0], qe[1] - point[1]
        return float(p[2] + ox * p[1] - oz * p[0])


@cache
def _model(key: tuple) -> WalkerModel:
    return WalkerModel(_SUBJECTS[key])


_SUBJECTS: dict[tuple, Subject] = {}


def walker_model(subject: Subject) -> WalkerModel:
    """The :class:`WalkerModel` of ``subject`` (one per parameter set, built on first use)."""
    key = (subject.id, tuple(sorted(subject.values.items())))
    _SUBJECTS.setdefault(key, subject)
    return _model(key)


def walker_group_names(n_links: int) -> tuple[str, ...]:
    """The subject muscle rows (``hip_flexor`` ...) of each env FES group, in group order."""
    layout = WalkerLayout(n_links)
    kinds = dict(zip(layout.actuated, layout.joint_kind))
    assert set(walker_groups(n_links)) == {f"{k}_{s}" for k in kinds.values() for s in ("flexor", "extensor")}
    return tuple(f"{kinds[j]}_{side}" for j in layout.actuated for side in ("flexor", "extensor"))
