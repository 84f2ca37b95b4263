"""The segment table of a planar chain or tree of rigid bodies, checked once on construction.

Conventions (the gait spec's section 2 and 5, generalized): each segment has a frame whose
absolute angle ``phi`` is measured counter-clockwise in the x-z plane drawn with x right and z
up; at ``phi = 0`` a ``"down"`` segment points to -z and an ``"up"`` segment to +z. A segment's
joint sits ``attach_m`` along its parent's axis (default: the parent's distal end) and turns it
by the hinge coordinate ``theta`` (MuJoCo's qpos) on top of ``zero_rad``:
``phi = phi_parent + zero_rad + theta``. Its centre of mass lies ``com_m`` along its own axis and
its distal end ``length_m`` along it. A segment without a joint is welded to its parent. Segments are listed
depth first (MuJoCo's order of the generalized coordinates).

With ``base="floating"`` the root segment also slides in x and z: the extended coordinates of an
impact map (Westervelt et al. 2007; M20 ch. 2), ``q = [x, z, theta...]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from ...errors import ConfigError
from ...validation import check_choice, check_number

AXES = {"down": (0.0, -1.0), "up": (0.0, 1.0)}
BASES = ("pinned", "floating")


@dataclass(frozen=True)
class Segment:
    """One rigid segment. ``inertia_kgm2`` is about the centre of mass, out of the plane.

    MuJoCo refuses a moving body without inertia, so a point mass needs a small positive
    ``inertia_kgm2`` (1e-9 changes nothing measurable); both twins then use the same value.
    """

    name: str
    parent: str | None
    joint: str | None
    length_m: float
    mass_kg: float
    com_m: float
    inertia_kgm2: float
    axis: Literal["down", "up"] = "down"
    zero_rad: float = 0.0
    attach_m: float | None = None
    range_rad: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        where = f"segment {self.name!r}"
        check_choice(self.axis, f"{where}: axis", tuple(AXES))
        check_number(self.length_m, f"{where}: length_m", 0.0)
        check_number(self.mass_kg, f"{where}: mass_kg", 0.0, low_open=True)
        check_number(self.com_m, f"{where}: com_m")
        check_number(self.inertia_kgm2, f"{where}: inertia_kgm2", 0.0, low_open=True)
        check_number(self.zero_rad, f"{where}: zero_rad", -2 * math.pi, 2 * math.pi)
        if self.attach_m is not None:
            check_number(self.attach_m, f"{where}: attach_m")
        if self.range_rad is not None:
            lo = check_number(self.range_rad[0], f"{where}: range_rad[0]")
            hi = check_number(self.range_rad[1], f"{where}: range_rad[1]")
            if not lo < hi:
                raise ConfigError(f"{where}: range_rad must be (low, high) with low < high, "
                                  f"got {self.range_rad}")


def _depth_first(segments: tuple[Segment, ...]) -> list[str]:
    children: dict[str | None, list[str]] = {}
    for seg in segments:
        children.setdefault(seg.parent, []).append(seg.name)
    order: list[str] = []
    stack = list(reversed(children.get(None, [])))
    while stack:
        name = stack.pop()
        order.append(name)
        stack.extend(reversed(children.get(name, [])))
    return order


@dataclass(frozen=True)
class Site:
    """A named point of a segment: ``along_m`` on its axis, ``across_m`` at 90 deg CCW to it."""

    name: str
    segment: str
    along_m: float
    across_m: float = 0.0


@dataclass(frozen=True)
class BodyTree:
    """Segments listed parents first, the points of interest, the base and gravity."""

    segments: tuple[Segment, ...]
    sites: tuple[Site, ...] = ()
    base: Literal["pinned", "floating"] = "pinned"
    gravity_mps2: float = 9.81
    _index: dict[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "segments", tuple(self.segments))
        object.__setattr__(self, "sites", tuple(self.sites))
        check_choice(self.base, "base", BASES)
        check_number(self.gravity_mps2, "gravity_mps2", 0.0)
        if not self.segments:
            raise ConfigError("segments: a body tree needs at least one segment")
        index: dict[str, int] = {}
        joints: set[str] = set()
        for seg in self.segments:
            if seg.name in index:
                raise ConfigError(f"segments: duplicate segment name {seg.name!r}")
            if seg.parent is not None and seg.parent not in index:
                raise ConfigError(f"segment {seg.name!r}: parent {seg.parent!r} must be listed "
                                  f"before it; known: {sorted(index)}")
            if seg.parent is None and seg.joint is None and self.base == "pinned":
                raise ConfigError(f"segment {seg.name!r}: a root segment needs a joint")
            if seg.joint is not None:
                if seg.joint in joints:
                    raise ConfigError(f"segment {seg.name!r}: duplicate joint name {seg.joint!r}")
                joints.add(seg.joint)
            index[seg.name] = len(index)
        order = _depth_first(self.segments)
        if order != [s.name for s in self.segments]:
            raise ConfigError("segments: list them depth first, each segment's subtree before "
                              f"its next sibling (MuJoCo's order of coordinates), e.g. {order}")
        roots = [s.name for s in self.segments if s.parent is None]
        if self.base == "floating" and len(roots) != 1:
            raise ConfigError(f"base: a floating base needs exactly one root segment, got {roots}")
        for site in self.sites:
            if site.segment not in index:
                raise ConfigError(f"site {site.name!r}: unknown segment {site.segment!r}; "
                                  f"known: {sorted(index)}")
            check_number(site.along_m, f"site {site.name!r}: along_m")
            check_number(site.across_m, f"site {site.name!r}: across_m")
        if len({s.name for s in self.sites}) != len(self.sites):
            raise ConfigError("sites: duplicate site names")
        object.__setattr__(self, "_index", index)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Generalized coordinates in order: ``x, z`` (floating base), then the hinges."""
        hinges = tuple(s.joint for s in self.segments if s.joint is not None)
        return (("base_x", "base_z") if self.base == "floating" else ()) + hinges

    @property
    def nq(self) -> int:
        return len(self.joint_names)

    @property
    def total_mass_kg(self) -> float:
        return sum(s.mass_kg for s in self.segments)

    def segment(self, name: str) -> Segment:
        if name not in self._index:
            raise ConfigError(f"segment: unknown segment {name!r}; known: {sorted(self._index)}")
        return self.segments[self._index[name]]

    def attach_point(self, seg: Segment) -> float:
        """Where ``seg``'s joint sits along its parent's axis."""
        if seg.parent is None:
            return 0.0
        return self.segment(seg.parent).length_m if seg.attach_m is None else seg.attach_m

    def site(self, name: str) -> Site:
        for site in self.sites:
            if site.name == name:
                return site
        raise ConfigError(f"site: unknown site {name!r}; known: {[s.name for s in self.sites]}")

