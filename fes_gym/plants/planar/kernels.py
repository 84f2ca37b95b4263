"""Compiled rigid-body dynamics of a :class:`~.tree.BodyTree`, for a plant's compiled env step.

MuJoCo steps one model per Python call; a plant whose forces change within a control step (a
stiff ground law, muscles) then pays the call per substep. These numba kernels compute the same
``M(q)`` and ``b(q, qd) = C qd + G`` from the same segment table inside a plant's own compiled
loop (RK4 over rigid bodies, fatigue and contact together), as the knee and cycle kernels do.
Projected Newton-Euler (Kane's form): ``M = sum m J_c^T J_c + I J_phi^T J_phi`` and
``b = sum J_c^T m (a_c + g e_z)``, with ``a_c`` the centre-of-mass acceleration at ``qdd = 0``
(centripetal terms only: in the plane ``J_phi`` is constant). The kernels read the tree as one
array (:func:`tree_table`), so they compile once for every tree and subject; tests hold them
to the casadi twin and MuJoCo.
"""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .tree import BodyTree

# Columns of tree_table(): parent index (-1: base), coordinate index (-1: welded), attach_m,
# parent axis sign, own axis sign (+1 "up", -1 "down"), zero_rad, com_m, mass_kg, inertia_kgm2.
PARENT, JOINT, ATTACH, PARENT_AXIS, AXIS, ZERO, COM, MASS, INERTIA = range(9)
_SIGN = {"up": 1.0, "down": -1.0}


def tree_table(tree: BodyTree) -> np.ndarray:
    """The tree as an ``(n_segments, 9)`` float array (columns above) for the kernels."""
    names = [s.name for s in tree.segments]
    rows = []
    k = 2 if tree.base == "floating" else 0
    for seg in tree.segments:
        parent = -1 if seg.parent is None else names.index(seg.parent)
        joint = -1
        if seg.joint is not None:
            joint, k = k, k + 1
        parent_axis = 0.0 if seg.parent is None else _SIGN[tree.segment(seg.parent).axis]
        rows.append([parent, joint, tree.attach_point(seg), parent_axis, _SIGN[seg.axis],
                     seg.zero_rad, seg.com_m, seg.mass_kg, seg.inertia_kgm2])
    return np.array(rows, dtype=np.float64)


def workspace(tree: BodyTree) -> tuple[np.ndarray, ...]:
    """Scratch arrays the kernels write into (one per env or batch row; nothing allocated per call):
    ``(frames 6 x n_segments, jacobian 2 x nq, mass nq x nq, bias nq, cholesky nq x nq,
    vector nq)``;
    after :func:`mass_and_bias` ``ws[2]`` holds ``M`` and ``ws[3]`` holds ``b``."""
    n, nq = len(tree.segments), tree.nq
    return (np.zeros((6, n)), np.zeros((2, nq)), np.zeros((nq, nq)), np.zeros(nq),
            np.zeros((nq, nq)), np.zeros(nq))


def site_table(tree: BodyTree) -> np.ndarray:
    """The sites as an ``(n_sites, 3)`` array: segment index, along_m, across_m."""
    names = [s.name for s in tree.segments]
    return np.array([[names.index(s.segment), s.along_m, s.across_m] for s in tree.sites],
                    dtype=np.float64).reshape(len(tree.sites), 3)


@njit
def frames(table, floating, q, phi, ox, oz):  # noqa: ANN001, ANN201 - numba kernel
    """Absolute angle and joint position of every segment (written into phi, ox, oz)."""
    for i in range(table.shape[0]):
        p = int(table[i, PARENT])
        if p < 0:
            angle = table[i, ZERO]
            x = q[0] if floating else 0.0
            z = q[1] if floating else 0.0
        else:
            angle = phi[p] + table[i, ZERO]
            s = table[i, PARENT_AXIS] * table[i, ATTACH]
            x = ox[p] - s * np.sin(phi[p])
            z = oz[p] + s * np.cos(phi[p])
        j = int(table[i, JOINT])
        if j >= 0:
            angle += q[j]
        phi[i], ox[i], oz[i] = angle, x, z


@njit
def point_jacobian(table, floating, i, px, pz, ox, oz, jac):  # noqa: ANN001, ANN201
    """d(x, z)/dq (2 x nq, written into jac) of the point (px, pz) fixed on segment i."""
    jac[:, :] = 0.0
    s = i
    while s >= 0:
        j = int(table[s, JOINT])
        if j >= 0:
            jac[0, j] = -(pz - oz[s])
            jac[1, j] = px - ox[s]
        s = int(table[s, PARENT])
    if floating:
        jac[0, 0] = 1.0
        jac[1, 1] = 1.0


@njit
def mass_and_bias(table, floating, gravity, q, qd, ws):  # noqa: ANN001, ANN201
    """``M(q)`` into ``ws[2]`` and ``C(q, qd) qd + G(q)`` into ``ws[3]`` (see :func:`workspace`)."""
    n_seg, nq = table.shape[0], q.shape[0]
    buf, jac, mass, bias = ws[0], ws[1], ws[2], ws[3]
    phi, ox, oz, omega, ax, az = buf[0], buf[1], buf[2], buf[3], buf[4], buf[5]
    frames(table, floating, q, phi, ox, oz)
    mass[:, :] = 0.0
    bias[:] = 0.0
    for i in range(n_seg):
        p = int(table[i, PARENT])
        j = int(table[i, JOINT])
        w = 0.0 if p < 0 else omega[p]
        if j >= 0:
            w += qd[j]
        omega[i] = w
        if p < 0:
            ax[i], az[i] = 0.0, 0.0  # a floating base's slides carry no velocity product
        else:  # the joint is a point of the parent: centripetal about the parent's joint
            ax[i] = ax[p] - omega[p] ** 2 * (ox[i] - ox[p])
            az[i] = az[p] - omega[p] ** 2 * (oz[i] - oz[p])
        sgn = table[i, AXIS] * table[i, COM]
        cx = ox[i] - sgn * np.sin(phi[i])
        cz = oz[i] + sgn * np.cos(phi[i])
        acx = ax[i] - w * w * (cx - ox[i])
        acz = az[i] - w * w * (cz - oz[i]) + gravity
        point_jacobian(table, floating, i, cx, cz, ox, oz, jac)
        m, inertia = table[i, MASS], table[i, INERTIA]
        for a in range(nq):
            bias[a] += m * (jac[0, a] * acx + jac[1, a] * acz)
            for b in range(nq):
                mass[a, b] += m * (jac[0, a] * jac[0, b] + jac[1, a] * jac[1, b])
        s = i
        while s >= 0:  # J_phi: 1 for every hinge from the root to i
            ja = int(table[s, JOINT])
            if ja >= 0:
                t = i
                while t >= 0:
                    jb = int(table[t, JOINT])
                    if jb >= 0:
                        mass[ja, jb] += inertia
                    t = int(table[t, PARENT])
            s = int(table[s, PARENT])


@njit
def sites(table, sites_table, floating, q, qd, ws, pos, vel):  # noqa: ANN001, ANN201
    """Position and velocity (n_sites x 2 each, written into pos and vel) of every site."""
    nq = q.shape[0]
    phi, ox, oz, jac = ws[0][0], ws[0][1], ws[0][2], ws[1]
    frames(table, floating, q, phi, ox, oz)
    for k in range(sites_table.shape[0]):
        i = int(sites_table[k, 0])
        sgn = table[i, AXIS]
        along, across = sites_table[k, 1] * sgn, sites_table[k, 2] * sgn
        c, s = np.cos(phi[i]), np.sin(phi[i])
        # along * R(phi)(0, sign) + across * R(phi)(-sign, 0)
        px = ox[i] - along * s - across * c
        pz = oz[i] + along * c - across * s
        point_jacobian(table, floating, i, px, pz, ox, oz, jac)
        pos[k, 0], pos[k, 1] = px, pz
        vel[k, 0] = vel[k, 1] = 0.0
        for a in range(nq):
            vel[k, 0] += jac[0, a] * qd[a]
            vel[k, 1] += jac[1, a] * qd[a]


@njit
def solve_spd(a, rhs, low, x):  # noqa: ANN001, ANN201
    """``x = a^-1 rhs`` by Cholesky (``a`` symmetric positive definite and small: no LAPACK call;
    ``low`` is scratch; ``x`` may be ``rhs``)."""
    n = rhs.shape[0]
    for i in range(n):
        for j in range(i + 1):
            acc = a[i, j]
            for k in range(j):
                acc -= low[i, k] * low[j, k]
            low[i, j] = np.sqrt(acc) if i == j else acc / low[j, j]
    for i in range(n):
        acc = rhs[i]
        for k in range(i):
            acc -= low[i, k] * x[k]
        x[i] = acc / low[i, i]
    for i in range(n - 1, -1, -1):
        acc = x[i]
        for k in range(i + 1, n):
            acc -= low[k, i] * x[k]
        x[i] = acc / low[i, i]


@njit
def forward_dynamics(table, floating, gravity, q, qd, tau, ws, qdd):  # noqa: ANN001, ANN201
    """``qdd = M^-1 (tau - b)`` (written into qdd)."""
    mass_and_bias(table, floating, gravity, q, qd, ws)
    rhs = ws[5]
    for a in range(q.shape[0]):
        rhs[a] = tau[a] - ws[3][a]
    solve_spd(ws[2], rhs, ws[4], qdd)


@njit
def rk4(table, floating, gravity, q, qd, tau, h, ws, s):  # noqa: ANN001, ANN201
    """One RK4 step of ``(q, qd)`` in place under ``tau`` held over it, MuJoCo's tableau (its
    ``mj_RungeKutta`` with ``qfrc_applied`` constant); ``s`` is ``(7, nq)`` scratch (start state,
    stage state, stage acceleration, weighted sums of the rates)."""
    n = q.shape[0]
    for i in range(n):
        s[0, i], s[1, i], s[2, i], s[3, i] = q[i], qd[i], q[i], qd[i]
        s[5, i], s[6, i] = 0.0, 0.0
    for stage in range(4):
        forward_dynamics(table, floating, gravity, s[2], s[3], tau, ws, s[4])
        w = 1.0 if stage == 0 or stage == 3 else 2.0
        c = 0.5 * h if stage < 2 else h
        for i in range(n):
            s[5, i] += w * s[3, i]
            s[6, i] += w * s[4, i]
            s[2, i] = s[0, i] + c * s[3, i]  # the next stage's state (unused after the last)
            s[3, i] = s[1, i] + c * s[4, i]
    for i in range(n):
        q[i] = s[0, i] + h / 6.0 * s[5, i]
        qd[i] = s[1, i] + h / 6.0 * s[6, i]
