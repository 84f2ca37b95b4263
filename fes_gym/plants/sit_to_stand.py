"""Sit-to-stand plant: a three-link sagittal chain in a hybrid exoskeleton (seed 002 ch. 4-5).

``shared/spec/sit_to_stand.md`` sections 2-8. The rigid bodies are the shared planar core's
(:mod:`fes_gym.plants.planar`): shanks (ankle -> knee), thighs (knee -> hip) and HAT (hip ->
shoulder), pinned at the ankle, built from the subject's segment table (:func:`body_tree`),
simulated by the core's compiled dynamics inside one numba control step (:func:`compiled_step`)
or by MuJoCo (:data:`PHYSICS`), with :class:`~fes_gym.plants.planar.SymbolicTree` as the casadi
twin. Every other force (seat, walker handles, passive joints with the ankle-foot orthosis, the
quadriceps per leg, the knee and hip motors per leg, the env's disturbance) comes from
:mod:`fes_gym.plants.sit_to_stand_forces` and enters as a generalized force (MuJoCo's
``qfrc_applied``).

Legs are lumped (spec sec. 2): one chain with both legs' masses, because the mechanics of the
symmetric rise do not need two chains, and M20 runs one controller per leg on the *same* virtual
constraint (ch. 5 sec. 5.5). What differs between the legs in the data is the muscle: M20 Table 5
gives each leg its own fatigue and recovery constants. So each leg keeps its own quadriceps
(activation, fatigue), knee motor and hip motor, each with one leg's capacity, and their moments
add on the lumped joints; per-leg controllers see the shared joint angles and their own leg's
fatigue.

Coordinates: the core's hinges ``q = (ankle, knee, hip)`` with x forward (the subject faces +x),
anatomical angles ``SIGN * q`` (:data:`~.sit_to_stand_forces.SIGN`): ankle dorsiflexion, knee
flexion and hip flexion, all 0 standing straight; sitting is about ``(0, pi/2, pi/2)``. World
positions are relative to the ankle (the core's base at the origin); the floor is
``h_ankle`` below it.

Checks that the rigid chain cannot enforce by itself (spec sec. 5.1): the whole-body centre of mass
should stay over the base of support ``[bos_back, bos_front]`` once the seat carries no load, and
the ankle's vertical reaction should stay positive (the feet would lift otherwise); both are
reported, per control step, by :class:`SitToStandSim`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..subjects import Subject, load_subject
from .kernel_cache import HoldsKernels, kernel_factory
from .planar import BodyTree, MujocoTree, Segment, Site
from .sit_to_stand_forces import DIAGNOSTICS, SIGN, Laws, make_laws
from .sit_to_stand_params import NAMES

JOINTS = ("ankle", "knee", "hip")
ANATOMICAL_RANGE_RAD = dict(zip(JOINTS, ((-0.5, 0.6), (-0.1, 2.2), (-0.4, 2.3))))
"""Joint ranges (anatomical, rad) by joint: hyperextension to deep flexion of a person in the exoskeleton."""
SITTING_RAD = (0.0, math.pi / 2, math.pi / 2)
"""The nominal seated pose (spec sec. 9): shank vertical, thighs level, trunk upright."""
STANDING_RAD = (0.0, 0.09, 0.05)
"""The standing target of spec sec. 9: knee 5 deg, hip about 3 deg."""
GRAVITY_MPS2 = 9.81
N_OUT = 3 + len(DIAGNOSTICS)
"""Rows of :func:`force_kernels`' output: the generalized force, then the diagnostics."""
ROW = {name: 3 + i for i, name in enumerate(DIAGNOSTICS)}
"""Row of each diagnostic in that output."""
_COM_V = slice(ROW["com_vx"], ROW["com_vz"] + 1)


def body_tree(values: Mapping[str, float]) -> BodyTree:
    """The core's segment table of a subject (spec sec. 3-4), with the hip and shoulder sites."""
    rng: dict[str, tuple[float, float]] = {}
    for joint, sign in zip(JOINTS, SIGN):
        a, b = (sign * x for x in ANATOMICAL_RANGE_RAD[joint])
        rng[joint] = (min(a, b), max(a, b))
    v = values
    return BodyTree((
        Segment("shanks", None, "ankle", v["L_shank"], v["m_shank"], v["com_shank"], v["I_shank"], axis="up",
                range_rad=rng["ankle"]),
        Segment("thighs", "shanks", "knee", v["L_thigh"], v["m_thigh"], v["com_thigh"], v["I_thigh"], axis="up",
                range_rad=rng["knee"]),
        Segment("hat", "thighs", "hip", v["L_hat"], v["m_hat"], v["com_hat"], v["I_hat"], axis="up",
                range_rad=rng["hip"]),
    ), (Site("knee", "shanks", v["L_shank"]), Site("hip", "thighs", v["L_thigh"]), Site("shoulder", "hat", v["L_hat"])),
        gravity_mps2=GRAVITY_MPS2)


def segment_key(values: Mapping[str, float]) -> tuple[float, ...]:
    """The numbers the rigid-body model depends on (subjects sharing them share a MuJoCo model)."""
    return tuple(values[n] for n in ("m_shank", "L_shank", "com_shank", "I_shank", "m_thigh", "L_thigh",
                                     "com_thigh", "I_thigh", "m_hat", "L_hat", "com_hat", "I_hat"))


def body_weight_N(values: Mapping[str, float]) -> float:
    return (values["m_shank"] + values["m_thigh"] + values["m_hat"]) * GRAVITY_MPS2


def parameter_vector(values: Mapping[str, float]) -> np.ndarray:
    """The subject's parameters in :data:`~.sit_to_stand_params.NAMES` order (the laws' ``p``)."""
    return np.array([values[n] for n in NAMES])


def hinge_from_anatomical(phi: Any) -> np.ndarray:
    return np.asarray(phi, dtype=float) * np.array(SIGN)


@kernel_factory
def force_kernels(backend: str, fatigue: bool) -> tuple[Callable, Callable]:
    """``(substep, evaluate)`` over a batch (columns), on ``backend`` (``"numba"`` or ``"numpy"``).

    ``evaluate(Q, QD, X, U, D, P, CAP, out)`` fills ``out (N_OUT, N)`` with the generalized force
    and :data:`~.sit_to_stand_forces.DIAGNOSTICS` at the state ``(Q, QD, X)``;
    ``substep(Q, QD, X, U, D, P, CAP, out, h, ext)`` does that, adds the seat and handle forces to
    ``ext (2, N)`` and then advances the muscle states ``X`` in place by ``h`` seconds (the forces
    of the substep come from its start). Arguments hold one column per sub-env (rows: see
    :func:`~.sit_to_stand_forces.make_laws`).
    """
    r_fx, r_fz, r_hx, r_hz = ROW["seat_Fx"], ROW["seat_Fz"], ROW["handle_Fx"], ROW["handle_Fz"]
    if backend == "numba":
        from ._jit import NUMBA_OPS, njit

        laws: Laws = make_laws(NUMBA_OPS, njit)
        one, step = laws.forces, laws.muscle_step

        def evaluate(Q, QD, X, U, D, P, CAP, out):
            for j in range(Q.shape[1]):
                r = one(Q[:, j], QD[:, j], X[:, j], U[:, j], D[:, j], P[:, j], CAP[j])
                for k in range(len(r)):
                    out[k, j] = r[k]

        evaluate = njit(evaluate)

        def substep(Q, QD, X, U, D, P, CAP, out, h, ext):
            evaluate(Q, QD, X, U, D, P, CAP, out)
            for j in range(X.shape[1]):
                ext[0, j] += out[r_fx, j] + out[r_hx, j]
                ext[1, j] += out[r_fz, j] + out[r_hz, j]
                a_l, a_r, mu_l, mu_r = step(X[:, j], U[:, j], h, P[:, j], fatigue)
                X[0, j], X[1, j], X[2, j], X[3, j] = a_l, a_r, mu_l, mu_r

        return njit(substep), evaluate
    from ..physiology import NUMPY

    laws = make_laws(NUMPY)

    def evaluate_np(Q, QD, X, U, D, P, CAP, out):
        for k, row in enumerate(laws.forces(Q, QD, X, U, D, P, CAP)):
            out[k] = row

    def substep_np(Q, QD, X, U, D, P, CAP, out, h, ext):
        evaluate_np(Q, QD, X, U, D, P, CAP, out)
        ext[0] += out[r_fx] + out[r_hx]
        ext[1] += out[r_fz] + out[r_hz]
        X[:] = laws.muscle_step(X, U, h, P, fatigue)

    return substep_np, evaluate_np


@kernel_factory
def compiled_step(fatigue: bool) -> Callable:
    """The whole control step of the ``active`` columns in one call (``physics="compiled"``).

    ``step(Q, QD, X, U, D, P, CAP, out, h, substeps, active, TABLE, ws, mass, mean_ext, ankle)``:
    per substep the forces at the substep's start (held over it, as MuJoCo's ``qfrc_applied``
    would be), MuJoCo's RK4 over the rigid bodies by the planar core's compiled
    :func:`~fes_gym.plants.planar.kernels.rk4` on sub-env ``j``'s segment table ``TABLE[j]``, and
    the muscle step; then ``out`` at the new state for every column, and for the
    active ones ``mean_ext`` and ``ankle`` as :class:`SitToStandSim` describes them (``mass`` in
    kg). ``ws`` is a :func:`~fes_gym.plants.planar.kernels.workspace` of the tree. numba only: the
    core's rigid-body kernels exist only in numba (the numpy backend steps MuJoCo).
    """
    from ._jit import NUMBA_OPS, njit
    from .planar.kernels import rk4

    laws: Laws = make_laws(NUMBA_OPS, njit)
    compile = njit
    one, muscle = laws.forces, laws.muscle_step
    r_fx, r_fz, r_hx, r_hz = ROW["seat_Fx"], ROW["seat_Fz"], ROW["handle_Fx"], ROW["handle_Fz"]
    r_vx, r_vz = ROW["com_vx"], ROW["com_vz"]
    gravity = GRAVITY_MPS2

    def step(Q, QD, X, U, D, P, CAP, out, h, substeps, active, TABLE, ws, mass, mean_ext, ankle):
        nq = Q.shape[0]
        q, qd, tau, s = np.empty(nq), np.empty(nq), np.empty(nq), np.empty((7, nq))
        dt = h * substeps
        for j in range(Q.shape[1]):
            if active[j]:
                vx0, vz0 = out[r_vx, j], out[r_vz, j]
                for i in range(nq):
                    q[i], qd[i] = Q[i, j], QD[i, j]
                x = X[:, j]
                ex, ez = 0.0, 0.0
                for _ in range(substeps):
                    r = one(q, qd, x, U[:, j], D[:, j], P[:, j], CAP[j])
                    ex += r[r_fx] + r[r_hx]
                    ez += r[r_fz] + r[r_hz]
                    for i in range(nq):
                        tau[i] = r[i]
                    rk4(TABLE[j], False, gravity, q, qd, tau, h, ws, s)
                    a_l, a_r, mu_l, mu_r = muscle(x, U[:, j], h, P[:, j], fatigue)
                    x[0], x[1], x[2], x[3] = a_l, a_r, mu_l, mu_r
                for i in range(nq):
                    Q[i, j], QD[i, j] = q[i], qd[i]
            r = one(Q[:, j], QD[:, j], X[:, j], U[:, j], D[:, j], P[:, j], CAP[j])
            for k in range(len(r)):
                out[k, j] = r[k]
            if active[j]:
                mean_ext[0, j], mean_ext[1, j] = ex / substeps, ez / substeps
                ankle[0, j] = mass[j] * (out[r_vx, j] - vx0) / dt - mean_ext[0, j]
                ankle[1, j] = mass[j] * ((out[r_vz, j] - vz0) / dt + gravity) - mean_ext[1, j]

    return compile(step)


@dataclass(frozen=True)
class SitToStandPlant:
    """The episode's plant as the env exposes it (``env.plant``): the subject and its numbers."""

    subject: Subject

    @property
    def values(self) -> Mapping[str, float]:
        return self.subject.values

    @property
    def body_weight_N(self) -> float:
        return body_weight_N(self.subject.values)


def sit_to_stand_model(subject: Any, description: Any, env_kwargs: Mapping[str, Any]) -> SitToStandPlant:
    """The controller's model of ``subject`` (the record's ``model_factory``): its parameters, from
    which a model-based controller builds its twin, muscle gain and observers."""
    return SitToStandPlant(load_subject(subject))


PHYSICS = ("compiled", "mujoco")
"""What integrates the rigid bodies: the planar core's numba dynamics inside one compiled control
step (:func:`compiled_step`; the default on the numba backend, fast), or MuJoCo, one ``mj_step``
call per substep (the reference the compiled step is tested against; the numba-free fallback).
Both hold the forces over a substep and use RK4."""


class SitToStandSim(HoldsKernels):
    """``N`` sit-to-stand plants: one segment table per sub-env (subjects may differ in their
    segments), the muscle states and the per-step forces, advanced by :meth:`step` with ``physics``
    (:data:`PHYSICS`). The MuJoCo model of a sub-env is built when first needed (``physics="mujoco"``
    or rendering, :meth:`sim`).

    Arrays hold one column per sub-env: ``Q``, ``QD`` hinge angles and rates (3, N), ``X`` muscle
    states ``(a_L, a_R, mu_L, mu_R)``, ``P`` parameters, ``CAP`` the handle bound (N), ``out`` the
    forces and diagnostics at the current state (rows: generalized force, then
    :data:`~.sit_to_stand_forces.DIAGNOSTICS`), ``mean_ext`` the step-mean external force on the
    body (seat + handle; x, z) and ``ankle`` the step-mean ankle reaction (x, z) from the change of
    the body's momentum.
    """

    def __init__(self, n: int, dt: float, substeps: int, backend: str, fatigue: bool,
                 physics: str = "compiled") -> None:
        self.n, self.dt, self.substeps, self.physics = n, dt, substeps, physics
        self.h = dt / substeps
        self.substep, self.evaluate_kernel = force_kernels(backend, fatigue)
        self.step_kernel = compiled_step(fatigue) if physics == "compiled" else None
        self.trees: list[BodyTree | None] = [None] * n
        self.sims: list[MujocoTree | None] = [None] * n
        self._keys: list[tuple[float, ...] | None] = [None] * n
        self.TABLE = np.zeros((n, 0, 0))  # each sub-env's tree_table(), sized on the first load()
        self.ws: tuple[np.ndarray, ...] = ()
        self._active_all = np.ones(n, dtype=bool)
        self.mass = np.zeros(n)
        self.Q, self.QD = np.zeros((3, n)), np.zeros((3, n))
        self.X = np.zeros((4, n))
        self.P = np.ones((len(NAMES), n))  # finite stand-ins until load(): reports divide by some
        self.CAP = np.zeros(n)
        self.out = np.zeros((N_OUT, n))
        self.mean_ext = np.zeros((2, n))
        self.ankle = np.zeros((2, n))
        self._zero_u, self._zero_d = np.zeros((6, n)), np.zeros((3, n))
        self._gravity = np.array([[0.0], [GRAVITY_MPS2]])

    # --- loading ----------------------------------------------------------------------------------
    def load(self, j: int, values: Mapping[str, float], cap_N: float, q: np.ndarray, qd: np.ndarray,
             x: np.ndarray) -> None:
        """Start sub-env ``j``: subject ``values``, handle bound, hinge state and muscle state."""
        key = segment_key(values)
        if key != self._keys[j]:
            tree = body_tree(values)
            self.trees[j], self.sims[j], self._keys[j] = tree, None, key
            if self.physics == "compiled":
                from .planar.kernels import tree_table, workspace

                table = tree_table(tree)
                if self.TABLE.shape[1:] != table.shape:
                    self.TABLE = np.zeros((self.n,) + table.shape)
                    self.ws = workspace(tree)
                self.TABLE[j] = table
        self.P[:, j] = parameter_vector(values)
        self.mass[j] = body_weight_N(values) / GRAVITY_MPS2
        self.CAP[j] = cap_N
        self.set_state(j, q, qd, x)

    def set_state(self, j: int, q: np.ndarray, qd: np.ndarray, x: np.ndarray) -> None:
        """Put sub-env ``j`` at rest-free state ``(q, qd)`` with muscle state ``x``, no input."""
        if self.physics == "mujoco":
            self.sim(j).set_state(q, qd)
        self.Q[:, j], self.QD[:, j], self.X[:, j] = q, qd, x
        self.evaluate(self._zero_u, self._zero_d, j)
        self.ankle[:, j] = (0.0, self.mass[j] * GRAVITY_MPS2)  # at rest before the first step
        self.mean_ext[:, j] = 0.0

    def sim(self, j: int) -> MujocoTree:
        """Sub-env ``j``'s MuJoCo model at its current state (for rendering; ``physics="mujoco"``
        steps it)."""
        sim = self.sims[j]
        if sim is None:
            tree = self.trees[j]
            assert tree is not None  # load() made it
            sim = self.sims[j] = MujocoTree(tree, timestep_s=self.h)
            sim.set_state(self.Q[:, j], self.QD[:, j])
        elif self.physics == "compiled":
            sim.set_state(self.Q[:, j], self.QD[:, j])
        return sim

    # --- one control step -------------------------------------------------------------------------
    def evaluate(self, U: np.ndarray, D: np.ndarray, only: int | None = None) -> None:
        """Fill ``out`` from the current state (all columns; ``only``: recompute that column)."""
        if only is None:
            self.evaluate_kernel(self.Q, self.QD, self.X, U, D, self.P, self.CAP, self.out)
            return
        j = slice(only, only + 1)
        out = np.zeros((N_OUT, 1))
        self.evaluate_kernel(self.Q[:, j].copy(), self.QD[:, j].copy(), self.X[:, j].copy(), U[:, j].copy(),
                             D[:, j].copy(), self.P[:, j].copy(), self.CAP[j].copy(), out)
        self.out[:, only] = out[:, 0]

    def step(self, U: np.ndarray, D: np.ndarray, active: np.ndarray) -> None:
        """Advance the ``active`` columns by one control step with commands ``U (6, N)`` (physical:
        stimulation in [0, 1], knee motor N m, hip current A) and disturbances ``D (3, N)`` held."""
        if self.step_kernel is not None:
            self.step_kernel(self.Q, self.QD, self.X, U, D, self.P, self.CAP, self.out, self.h, self.substeps, active,
                             self.TABLE, self.ws, self.mass, self.mean_ext, self.ankle)
        else:
            self._mujoco_step(U, D, active)

    def _mujoco_step(self, U: np.ndarray, D: np.ndarray, active: np.ndarray) -> None:
        """:meth:`step` through MuJoCo, one ``mj_step`` call per sub-env and substep."""
        ext = np.zeros((2, self.n))
        v0 = self.out[_COM_V].copy()
        every = bool(active.all())
        X0 = None if every else self.X.copy()
        pairs = [(j, self.sim(j)) for j in np.flatnonzero(active).tolist()]
        Q, QD, X, P, CAP, out, h = self.Q, self.QD, self.X, self.P, self.CAP, self.out, self.h
        qfrc = out[:3].T  # a view: row j is sub-env j's generalized force
        for _ in range(self.substeps):
            self.substep(Q, QD, X, U, D, P, CAP, out, h, ext)
            for j, sim in pairs:
                sim.step(qfrc[j])
                Q[:, j] = sim.data.qpos
                QD[:, j] = sim.data.qvel
        if X0 is not None:
            self.X[:] = np.where(active, self.X, X0)
        self.evaluate(U, D)
        ext /= self.substeps
        ankle = self.mass * ((self.out[_COM_V] - v0) / self.dt + self._gravity) - ext
        self.mean_ext[:] = np.where(active, ext, self.mean_ext)
        self.ankle[:] = np.where(active, ankle, self.ankle)

    # --- equilibria ----------------------------------------------------------------------------------
    def accelerations(self, j: int, q: np.ndarray, qd: np.ndarray, U: np.ndarray) -> np.ndarray:
        """Hinge accelerations of sub-env ``j`` at ``(q, qd)`` under commands ``U (6,)`` (the
        muscle state kept), leaving the sub-env at that state."""
        self.Q[:, j], self.QD[:, j] = q, qd
        Uc = np.zeros((6, self.n))
        Uc[:, j] = U
        self.evaluate(Uc, self._zero_d, j)
        if self.physics == "mujoco":
            return self.sim(j).accelerations(q, qd, self.out[:3, j])
        from .planar.kernels import forward_dynamics

        qdd = np.empty(3)
        forward_dynamics(self.TABLE[j], False, GRAVITY_MPS2, np.asarray(q, dtype=float), np.asarray(qd, dtype=float),
                         self.out[:3, j].copy(), self.ws, qdd)
        return qdd

    def seated_rest(self, j: int) -> np.ndarray:
        """Hinge angles of the seated equilibrium without any input (Newton from the nominal
        sitting pose)."""
        q = hinge_from_anatomical(SITTING_RAD)
        zero = np.zeros(3)
        U = np.zeros(6)
        for _ in range(60):
            r = self.accelerations(j, q, zero, U)
            if np.max(np.abs(r)) < 1e-11:
                break
            J = np.empty((3, 3))
            for k in range(3):
                dq = np.zeros(3)
                dq[k] = 1e-7
                J[:, k] = (self.accelerations(j, q + dq, zero, U) - r) / 1e-7
            step = np.linalg.solve(J, r)
            q = q - step * min(1.0, 0.05 / max(float(np.max(np.abs(step))), 1e-300))  # at most 0.05 rad a step
        else:
            raise ValueError(f"no seated equilibrium found near the nominal sitting pose (residual "
                             f"{np.max(np.abs(r)):.3g} rad/s^2): check the seat height against the leg lengths")
        return q
