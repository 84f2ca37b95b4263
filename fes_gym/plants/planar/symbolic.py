"""The casadi twin of a :class:`~.tree.BodyTree`: Lagrange's equations of the same segment table.

``M(q) qdd + b(q, qd) = tau`` with ``b = C(q, qd) qd + G(q)``, the quantity MuJoCo calls
``qfrc_bias``. ``M = sum_i m_i J_ci^T J_ci + I_i J_phi_i^T J_phi_i`` from the centre-of-mass and
angle Jacobians; ``C qd = (dM/dt) qd - 1/2 d(qd^T M qd)/dq`` and ``G = dV/dq``, both by casadi's
exact differentiation (K16 ch. 7 builds the gait model the same way, eq. 7.1).
"""

from __future__ import annotations

from typing import Any

import casadi as ca

from .tree import AXES, BodyTree, Segment


def _rotate(phi: Any, v: tuple[float, float]) -> Any:
    c, s = ca.cos(phi), ca.sin(phi)
    return ca.vertcat(c * v[0] - s * v[1], s * v[0] + c * v[1])


def _across(axis: tuple[float, float]) -> tuple[float, float]:
    return (-axis[1], axis[0])


class SymbolicTree:
    """Casadi ``Function``s of one tree (built once; call with numbers or symbols)."""

    def __init__(self, tree: BodyTree) -> None:
        self.tree = tree
        nq = tree.nq
        q, qd, tau = ca.SX.sym("q", nq), ca.SX.sym("qd", nq), ca.SX.sym("tau", nq)
        self._q, self._qd = q, qd
        phi, origin = self._frames(q)
        self._phi, self._origin = phi, origin

        coms = {s.name: self._point(s, s.com_m, 0.0) for s in tree.segments}
        ke, pe = ca.SX(0), ca.SX(0)
        mass = ca.SX.zeros(nq, nq)
        for seg in tree.segments:
            jc = ca.jacobian(coms[seg.name], q)
            jphi = ca.jacobian(phi[seg.name], q)
            mass += seg.mass_kg * (jc.T @ jc) + seg.inertia_kgm2 * (jphi.T @ jphi)
            pe += seg.mass_kg * tree.gravity_mps2 * coms[seg.name][1]
        ke = 0.5 * qd.T @ mass @ qd
        gravity = ca.gradient(pe, q)
        coriolis = ca.jtimes(mass @ qd, q, qd) - ca.gradient(ke, q)
        bias = coriolis + gravity
        total = tree.total_mass_kg
        com = sum((s.mass_kg * coms[s.name] for s in tree.segments), ca.SX.zeros(2)) / total

        self.mass_matrix = ca.Function("mass_matrix", [q], [mass], ["q"], ["M"])
        self.bias = ca.Function("bias", [q, qd], [bias], ["q", "qd"], ["b"])
        self.gravity = ca.Function("gravity", [q], [gravity], ["q"], ["G"])
        self.forward_dynamics = ca.Function(
            "forward_dynamics", [q, qd, tau], [ca.solve(mass, tau - bias)],
            ["q", "qd", "tau"], ["qdd"])
        self.kinetic_energy = ca.Function("kinetic_energy", [q, qd], [ke], ["q", "qd"], ["T"])
        self.potential_energy = ca.Function("potential_energy", [q], [pe], ["q"], ["V"])
        self.absolute_angles = ca.Function(
            "absolute_angles", [q], [ca.vertcat(*(phi[s.name] for s in tree.segments))],
            ["q"], ["phi"])
        self.com = ca.Function("com", [q], [com], ["q"], ["com"])
        self._site_cache: dict[str, tuple[ca.Function, ca.Function, ca.Function]] = {}

    def _frames(self, q: Any) -> tuple[dict[str, Any], dict[str, Any]]:
        """Absolute angle and joint position of every segment frame."""
        tree = self.tree
        phi: dict[str, Any] = {}
        origin: dict[str, Any] = {}
        k = 0
        base = ca.SX.zeros(2)
        if tree.base == "floating":
            base = ca.vertcat(q[0], q[1])
            k = 2
        for seg in tree.segments:
            if seg.parent is None:
                angle, at = ca.SX(seg.zero_rad), base
            else:
                parent = tree.segment(seg.parent)
                angle = phi[parent.name] + seg.zero_rad
                at = origin[parent.name] + _rotate(phi[parent.name], AXES[parent.axis]) \
                    * tree.attach_point(seg)
            if seg.joint is not None:
                angle = angle + q[k]
                k += 1
            phi[seg.name], origin[seg.name] = angle, at
        return phi, origin

    def _point(self, seg: Segment, along: float, across: float) -> Any:
        axis = AXES[seg.axis]
        return self._origin[seg.name] + _rotate(self._phi[seg.name], axis) * along \
            + _rotate(self._phi[seg.name], _across(axis)) * across

    def _site(self, name: str) -> tuple[ca.Function, ca.Function, ca.Function]:
        if name not in self._site_cache:
            site = self.tree.site(name)
            p = self._point(self.tree.segment(site.segment), site.along_m, site.across_m)
            jac = ca.jacobian(p, self._q)
            q, qd = self._q, self._qd
            self._site_cache[name] = (
                ca.Function(f"{name}_position", [q], [p], ["q"], ["xz"]),
                ca.Function(f"{name}_jacobian", [q], [jac], ["q"], ["J"]),
                ca.Function(f"{name}_velocity", [q, qd], [jac @ qd], ["q", "qd"], ["vxz"]))
        return self._site_cache[name]

    def site_position(self, name: str) -> ca.Function:
        """``q -> (x, z)`` of a site, in metres."""
        return self._site(name)[0]

    def site_jacobian(self, name: str) -> ca.Function:
        """``q -> d(x, z)/dq`` (2 x nq) of a site."""
        return self._site(name)[1]

    def site_velocity(self, name: str) -> ca.Function:
        """``(q, qd) -> (vx, vz)`` of a site, in m/s."""
        return self._site(name)[2]
