"""MJCF of a :class:`~.tree.BodyTree`: nested bodies whose frames are the segment frames.

MuJoCo contacts and joint limits are disabled: the plants compute their own ground, seat and
handle forces (each spec's law, exactly) and write every generalized force into
``qfrc_applied``. Geoms are only for drawing and carry no mass (``inertiafromgeom="false"``), so
the inertias are exactly the table's, as in the casadi twin.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

from ...validation import check_choice, check_number
from .tree import AXES, BodyTree, Segment

INTEGRATORS = ("Euler", "RK4", "implicit", "implicitfast")
_LIMB_RGBA = "0.27 0.31 0.49 1"
_MASS_RGBA = "0.5 0.52 0.8 1"


def _xz(x: float, z: float) -> str:
    return f"{x:.17g} 0 {z:.17g}"


def _segment_xml(tree: BodyTree, seg: Segment, children: dict[str | None, list[Segment]],
                 depth: int) -> list[str]:
    ax, az = AXES[seg.axis]
    at = 0.0
    if seg.parent is not None:
        px, pz = AXES[tree.segment(seg.parent).axis]
        at = tree.attach_point(seg)
    else:
        px, pz = 0.0, 0.0
    pad = "  " * depth
    lines = [f'{pad}<body name={quoteattr(seg.name)} pos="{_xz(px * at, pz * at)}" '
             f'axisangle="0 -1 0 {seg.zero_rad:.17g}">']
    if seg.parent is None and tree.base == "floating":
        c, s = math.cos(seg.zero_rad), math.sin(seg.zero_rad)
        lines.append(f'{pad}  <joint name="base_x" type="slide" axis="{_xz(c, -s)}"/>')
        lines.append(f'{pad}  <joint name="base_z" type="slide" axis="{_xz(s, c)}"/>')
    if seg.joint is not None:
        lines.append(f'{pad}  <joint name={quoteattr(seg.joint)} type="hinge" axis="0 -1 0"/>')
    inertia = f"{seg.inertia_kgm2:.17g}"
    lines.append(f'{pad}  <inertial pos="{_xz(ax * seg.com_m, az * seg.com_m)}" '
                 f'mass="{seg.mass_kg:.17g}" diaginertia="{inertia} {inertia} {inertia}"/>')
    if seg.length_m > 0:
        lines.append(f'{pad}  <geom type="capsule" size="0.03" rgba="{_LIMB_RGBA}" '
                     f'fromto="0 0 0 {_xz(ax * seg.length_m, az * seg.length_m)}"/>')
    else:
        lines.append(f'{pad}  <geom type="sphere" size="0.08" rgba="{_MASS_RGBA}" '
                     f'pos="{_xz(ax * seg.com_m, az * seg.com_m)}"/>')
    for site in tree.sites:
        if site.segment == seg.name:
            x = ax * site.along_m - az * site.across_m
            z = az * site.along_m + ax * site.across_m
            lines.append(f'{pad}  <site name={quoteattr(site.name)} pos="{_xz(x, z)}" '
                         f'size="0.02"/>')
    for child in children.get(seg.name, []):
        lines.extend(_segment_xml(tree, child, children, depth + 1))
    lines.append(f"{pad}</body>")
    return lines


def to_mjcf(tree: BodyTree, *, timestep_s: float, integrator: str = "RK4",
            model_name: str = "planar") -> str:
    """The MJCF text of ``tree``, simulated at ``timestep_s`` with ``integrator``."""
    check_number(timestep_s, "timestep_s", 0.0, 0.1, low_open=True, unit="s")
    check_choice(integrator, "integrator", INTEGRATORS)
    children: dict[str | None, list[Segment]] = {}
    for seg in tree.segments:
        children.setdefault(seg.parent, []).append(seg)
    bodies: list[str] = []
    for root in children[None]:
        bodies.extend(_segment_xml(tree, root, children, 2))
    body_text = "\n".join(bodies)
    return f"""<mujoco model={quoteattr(model_name)}>
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{timestep_s:.17g}" integrator="{integrator}" gravity="0 0 {-tree.gravity_mps2:.17g}">
    <flag contact="disable" limit="disable"/>
  </option>
  <visual><global offwidth="1280" offheight="960"/></visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.85 0.85 0.85" rgb2="0.75 0.75 0.75"/>
    <material name="grid" texture="grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0 -3 4" dir="0 0.6 -0.8" directional="true"/>
    <geom name="ground" type="plane" size="20 2 0.1" material="grid" contype="0" conaffinity="0"/>
    <camera name="side" mode="trackcom" pos="0 -3.2 0.9" xyaxes="1 0 0 0 0 1"/>
{body_text}
  </worldbody>
</mujoco>
"""
