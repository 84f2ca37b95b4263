"""The walkers' swing phase as kernels over a batch (rows: sub-envs): the forces and fatigue of
both physics, and the compiled control step of ``physics="compiled"``.

:func:`make_swing_functions` writes the per-row arithmetic once, on a backend (numba or plain
``math``): the generalized force of the FES groups, motors and torso moment
(:mod:`.walker_actuation`'s eq. 2.3-2.5, with a disturbance moment on the torso) and the exact
fatigue step of eq. 2.8 over a control step with the stimulation held. :func:`walker_step_kernel`
runs the whole swing phase of a control step in one numba call: per substep the force at its
start (held over it, as MuJoCo's ``qfrc_applied``), one RK4 step of the planar core's compiled
dynamics (:func:`~fes_gym.plants.planar.kernels.rk4`, MuJoCo's tableau) and the guard test on the
swing foot's height. A row whose swing foot crosses the ground stops there and reports the
substep (``stop``) with the state at its start (``pre``), so that the impact map
(:meth:`.walker.WalkerModel.impact`, rare: one per walking step) is applied by the same Python
code whatever integrates the swing phase; the caller then resumes the row from the next substep.

Everything reads the tree through its segment table, the actuated joints as hinges ``1 ..
nq - 1`` (``B = [0; I]``) with their anatomical signs, and the groups as flexor/extensor pairs
per actuated joint, so the kernels serve any number of links.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..physiology import make_torque_functions, steady_fatigue
from .kernel_cache import kernel_factory

GUARD_CLEAR = -1
"""``stop`` of a row whose control step ran to its end without an impact."""


def make_swing_functions(ops: Any, compile: Callable) -> tuple[Callable, Callable]:
    """``(forces, fatigue_step)`` on backend ``ops`` (``compile``: identity or numba's ``njit``).

    ``forces(j, Q, QD, MU, U, MOTOR, MOMENT, signs, torso_row, COEF, qfrc, fes_torque)`` writes
    row ``j``'s generalized force at its state into ``qfrc[j]`` and the FES torque per actuated
    joint (anatomical sign, N m) into ``fes_torque[j]``; ``COEF[j, g]`` are group ``g``'s
    ``(unused, c1, ..., c5)``, ``MOTOR`` the motor torques (N m), ``MOMENT`` the torso moment
    (N m) applied along ``torso_row`` (the torso's absolute angle per hinge).
    ``fatigue_step(j, dt, MU, U, FAT)`` advances ``MU[j]`` exactly over ``dt`` with ``U[j]`` held
    (``FAT[j] = (T_f, T_r, mu_min)``).
    """
    gain = make_torque_functions("gaussian", ops, compile).gain
    steady = compile(steady_fatigue)
    exp = ops.exp

    def forces(j, Q, QD, MU, U, MOTOR, MOMENT, signs, torso_row, COEF, qfrc, fes_torque):
        nq = Q.shape[1]
        qfrc[j, 0] = 0.0
        for a in range(nq - 1):
            s = signs[a]
            th, thd = s * Q[j, a + 1], s * QD[j, a + 1]
            f, e = 2 * a, 2 * a + 1
            fes = gain(th, -thd, COEF[j, f]) * MU[j, f] * U[j, f] - gain(th, thd, COEF[j, e]) * MU[j, e] * U[j, e]
            fes_torque[j, a] = fes
            qfrc[j, a + 1] = s * (fes + MOTOR[j, a])
        m = MOMENT[j]
        if m != 0.0:
            for i in range(nq):
                qfrc[j, i] += m * torso_row[i]

    def fatigue_step(j, dt, MU, U, FAT):
        T_f, T_r, mu_min = FAT[j, 0], FAT[j, 1], FAT[j, 2]
        for g in range(MU.shape[1]):
            a = U[j, g]
            mu_inf = steady(a, T_f, T_r, mu_min)
            MU[j, g] = mu_inf + (MU[j, g] - mu_inf) * exp(-(a / T_f + (1.0 - a) / T_r) * dt)

    return compile(forces), compile(fatigue_step)


@kernel_factory
def swing_functions(backend: str) -> tuple[Callable, Callable]:
    """:func:`make_swing_functions` compiled (``"numba"``) or as plain Python (``"numpy"``)."""
    if backend == "numba":
        from ._jit import NUMBA_OPS, njit
        return make_swing_functions(NUMBA_OPS, njit)
    from ..physiology import MATH
    return make_swing_functions(MATH, _identity)


def _identity(f: Callable) -> Callable:
    return f


@kernel_factory
def walker_step_kernel() -> Callable[..., int]:
    """The swing phase of one control step of the ``active`` rows (numba only).

    ``step(start, substeps, h, dt, fatigue, Q, QD, MU, U, MOTOR, MOMENT, signs, torso_row, COEF,
    FAT, TABLE, GRAVITY, SITES, foot_site, min_step, foot_z, active, qfrc, fes_torque, pre, stop,
    pos, vel, ws, scratch)`` runs row ``j`` from substep ``start[j]`` (``Q``, ``QD`` in place;
    ``TABLE[j]``, ``GRAVITY[j]`` its tree as :func:`~.planar.kernels.tree_table` and
    :func:`~.planar.kernels.site_table` ``SITES`` give it). The guard: the swing foot (site
    ``foot_site``) comes from above the ground (``foot_z[j] > 0``, its height after the previous
    substep) to or below it and lies more than ``min_step[j]`` ahead of the stance foot. Then
    ``stop[j]`` is that substep, ``pre[j] = (q, qd)`` at its start and ``Q[j]``, ``QD[j]`` at its
    end, and ``foot_z[j]`` is left as it was; otherwise ``stop[j] = GUARD_CLEAR``, ``foot_z[j]``
    the foot's last height, and (with ``fatigue``) ``MU[j]`` advanced over ``dt``. ``pos[j]`` and
    ``vel[j]`` (``n_sites x 2``) hold the sites at the row's final state; ``ws`` is a
    :func:`~.planar.kernels.workspace` of the tree and ``scratch`` ``(7, nq)``. Returns how many
    rows stopped at an impact.
    """
    from ._jit import njit
    from .planar.kernels import rk4, sites

    forces, fatigue_step = swing_functions("numba")

    def step(start, substeps, h, dt, fatigue, Q, QD, MU, U, MOTOR, MOMENT, signs, torso_row, COEF, FAT, TABLE,
             GRAVITY, SITES, foot_site, min_step, foot_z, active, qfrc, fes_torque, pre, stop, pos, vel, ws,
             scratch):
        nq, hits = Q.shape[1], 0
        for j in range(Q.shape[0]):
            if not active[j]:
                continue
            q, qd = Q[j], QD[j]
            stop[j] = GUARD_CLEAR
            ran = False
            for k in range(start[j], substeps):
                for i in range(nq):
                    pre[j, 0, i], pre[j, 1, i] = q[i], qd[i]
                forces(j, Q, QD, MU, U, MOTOR, MOMENT, signs, torso_row, COEF, qfrc, fes_torque)
                rk4(TABLE[j], False, GRAVITY[j], q, qd, qfrc[j], h, ws, scratch)
                sites(TABLE[j], SITES[j], False, q, qd, ws, pos[j], vel[j])
                ran = True
                x, z = pos[j, foot_site, 0], pos[j, foot_site, 1]
                if foot_z[j] > 0.0 >= z and x > min_step[j]:
                    stop[j] = k
                    hits += 1
                    break
                foot_z[j] = z
            if stop[j] == GUARD_CLEAR:
                if not ran:
                    sites(TABLE[j], SITES[j], False, q, qd, ws, pos[j], vel[j])
                if fatigue:
                    fatigue_step(j, dt, MU, U, FAT)
        return hits

    return njit(step)

