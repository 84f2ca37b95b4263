"""The hybrid FES + motor gait plant: four-link swing leg (seed 000 ch. 7 sec. 7.1, eq. 7.1;
``shared/spec/gait.md`` sec. 2-10).

``N`` plants as columns (sampled subjects have their own segment tables). ``physics="compiled"``
runs the whole control step in one numba kernel (:func:`.gait_kernels.gait_step_kernel`: the rigid
bodies of :mod:`.planar.kernels`); ``physics="mujoco"`` steps one
:class:`~fes_gym.plants.planar.MujocoTree` per column, the tested reference (and the physics where
numba is missing). Both take the same semi-implicit Euler steps of ``h = dt / substeps``, each
holding the generalized force that the plant computes at its start from the state, ``M`` and
``C qd + G`` (spec sec. 5):

    qfrc = J_theta^T (T_fes + K_m i - tau_p + tau_dist) + [tau_w, 0, 0, 0] + sum_points J_point^T F_point

(:mod:`.gait_muscles` for the joint moments, :mod:`.gait_contact` for the heel and toe forces, all
evaluated per column by the compiled kernel of :mod:`.gait_kernels`; the knee clutch's moment, where
locked, joins ``T_k``: :mod:`.gait_actuators`). The fatigue states of
the swing leg's six groups (eq. 7.5, driven by the stimulation) and of the stance leg's six
(recovering, ``u = 0``; spec sec. 11.2) advance by the exact solution of eq. 7.5 over each MuJoCo
step with the stimulation held, so they carry no integration error.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..physiology import steady_fatigue
from ..subjects import Subject
from ..validation import check_choice
from .gait_actuators import FES_POWER_CONVENTIONS, GaitDevice, fes_power_W
from .gait_kernels import GEOMETRY, SIGNALS, foot_points, gait_force_kernel, gait_step_kernel
from .gait_muscles import GaitMuscles
from .gait_subject import GROUPS
from .gait_tree import gait_tree, step_poses
from .kernel_cache import HoldsKernels
from .planar import MujocoTree

N_GROUPS = len(GROUPS)
INTEGRATOR = "Euler"
"""MuJoCo's semi-implicit Euler: the applied forces are held over each MuJoCo step, so the scheme is
first order in them whatever the integrator; RK4 would cost four times as much for no order."""
PHYSICS = ("compiled", "mujoco")


def resolve_physics(physics: object, backend: str) -> str:
    """``physics`` checked against :data:`PHYSICS`; the compiled step needs numba, so on the
    ``numpy`` backend MuJoCo steps the plant whatever was asked."""
    checked = check_choice(physics, "physics", PHYSICS)
    return checked if backend == "numba" else "mujoco"


@dataclass(frozen=True)
class GaitSubjectPlant:
    """One subject's model pieces: its MuJoCo tree (built once), coefficients and step poses."""

    subject: Subject
    timestep_s: float

    def __post_init__(self) -> None:
        p = self.subject.values
        object.__setattr__(self, "tree", gait_tree(p))
        object.__setattr__(self, "muscles", GaitMuscles.of(p))
        object.__setattr__(self, "poses", step_poses(p))

    def simulator(self) -> MujocoTree:
        return MujocoTree(self.tree, timestep_s=self.timestep_s, integrator=INTEGRATOR)  # type: ignore[attr-defined]


@dataclass
class StepSignals:
    """What one control step applied and produced, per column (for info, reward, metrics)."""

    fes_torque: np.ndarray        # (3, N) N m
    motor_torque: np.ndarray      # (3, N) N m
    passive_torque: np.ndarray    # (3, N) N m, the resisting tau_p
    ground_force: np.ndarray      # (4, N) N: heel F_x, F_z, toe F_x, F_z
    fes_energy_J: np.ndarray      # (2, N): conventions zero_at_rest, threshold_floor
    motor_energy_J: np.ndarray    # (3, N)
    max_penetration_m: np.ndarray  # (N,)
    unstable: np.ndarray          # (N,) MuJoCo reset the state (bad accelerations)
    clutch_torque: np.ndarray     # (N,) N m on the knee (<= 0: it only resists flexion)
    stop_torque: np.ndarray       # (N,) N m on the knee from the extension stop (>= 0)


class GaitPlantBatch(HoldsKernels):
    """``N`` gait plants stepped together (the single env is ``N = 1``: the same code, bit for bit)."""

    def __init__(self, n: int, device: GaitDevice, dt: float, substeps: int, fatigue: bool,
                 backend: str = "numba", physics: str = "compiled") -> None:
        self.n, self.device, self.dt, self.substeps, self.fatigue = n, device, dt, substeps, fatigue
        self.h = dt / substeps
        self.physics = resolve_physics(physics, backend)
        self.kernel = gait_force_kernel(backend)
        self.step_kernel = gait_step_kernel() if self.physics == "compiled" else None
        self.plants: list[GaitSubjectPlant | None] = [None] * n
        self.sims: list[MujocoTree | None] = [None] * n  # physics="mujoco" only
        self._tables = np.zeros((n, 5, 9))  # each column's segment table (planar.kernels.tree_table)
        self._gravity = np.zeros(n)
        self.theta, self.theta_dot = np.zeros((4, n)), np.zeros((4, n))
        self._M, self._bias = np.tile(np.eye(4)[:, :, None], (1, 1, n)), np.zeros((4, n))
        self._passive = np.zeros((3, 7, n))
        self._muscle = np.zeros((N_GROUPS, 5, n))
        self._fatigue_par = np.ones((N_GROUPS, 3, n))
        self._geometry = np.zeros((len(GEOMETRY), n))
        self._ground = np.ones((3, n))  # k, v_max, mu
        self._stim = np.zeros((3, n))     # I_t, I_s, R_s
        self.mu = np.ones((N_GROUPS, n))        # swing leg
        self.mu_stance = np.ones((N_GROUPS, n))  # stance leg (recovering)
        self.lock_angle = np.zeros(n)  # knee clutch's ratchet angle (knee flexion, rad)
        self._clutch = np.array([device.clutch_stiffness, device.clutch_damping, device.clutch_max_torque,
                                 device.knee_extension_stop_rad])

    def load(self, j: int, plant: GaitSubjectPlant, theta: np.ndarray, theta_dot: np.ndarray,
             mu: np.ndarray, mu_stance: np.ndarray) -> None:
        """Column ``j`` starts at the given state with ``plant`` (its simulator rebuilt on a new subject)."""
        if self.plants[j] is not plant:
            self.plants[j] = plant
            if self.physics == "mujoco":
                self.sims[j] = plant.simulator()
            else:
                from .planar.kernels import tree_table
                self._tables[j] = tree_table(plant.tree)  # type: ignore[attr-defined]
                self._gravity[j] = plant.tree.gravity_mps2  # type: ignore[attr-defined]
            m, p = plant.muscles, plant.subject.values  # type: ignore[attr-defined]
            self._passive[:, :, j], self._muscle[:, :, j], self._fatigue_par[:, :, j] = m.passive, m.muscle, m.fatigue
            self._geometry[:, j] = (p["L_thigh"] + p["L_shank"], p["L_thigh"], p["L_shank"], p["L_foot"], p["heel_m"])
            self._ground[:, j] = p["k_ground"], p["v_ground_max"], p["mu_ground"]
            self._stim[:, j] = p["I_t"], p["I_s"], p["R_s"]
        self.set_state(j, theta, theta_dot)
        self.mu[:, j], self.mu_stance[:, j] = mu, mu_stance

    def set_state(self, j: int, theta: np.ndarray, theta_dot: np.ndarray) -> None:
        """Column ``j`` at the given hinge angles and rates, its knee clutch's ratchet at the knee."""
        self.lock_angle[j] = -theta[2]
        sim = self.sims[j]
        if sim is None:  # compiled: M and C qd + G are evaluated at each step's start
            self.theta[:, j], self.theta_dot[:, j] = theta, theta_dot
            return
        sim.set_state(np.asarray(theta, dtype=float), np.asarray(theta_dot, dtype=float))
        self.theta[:, j], self.theta_dot[:, j] = sim.data.qpos, sim.data.qvel

    def _gather(self, j: int, sim: MujocoTree) -> None:
        """The state, ``M`` and ``C qd + G`` of column ``j`` after MuJoCo's ``mj_step1``."""
        self.theta[:, j], self.theta_dot[:, j] = sim.data.qpos, sim.data.qvel
        self._M[:, :, j], self._bias[:, j] = sim.mass_matrix(), sim.data.qfrc_bias

    @property
    def stimulation_calibration(self) -> np.ndarray:
        """``(3, N)``: each column's threshold and saturation currents (mA) and skin resistance (ohm)."""
        return self._stim

    def points(self) -> np.ndarray:
        """Heel and toe ``(x, z)`` (m), ``(2, 2, N)``."""
        return foot_points(self.theta, self._geometry)

    # --- dynamics --------------------------------------------------------------------------------
    def step(self, active: np.ndarray, tau_w: np.ndarray, current_A: np.ndarray, u: np.ndarray,
             tau_dist: np.ndarray, locked: np.ndarray | None = None) -> StepSignals:
        """Advance the ``active`` columns by one control step with the inputs held: walker moment
        ``(N,)`` N m, motor currents ``(3, N)`` A, stimulation ``(6, N)`` in [0, 1], external hip
        moment ``(N,)`` N m, knee clutch locked ``(N,)`` bool (``None``: free knees)."""
        dev, n = self.device, self.n
        motor_e, fes_e = np.zeros((3, n)), np.zeros((2, n))
        T_motor = np.ascontiguousarray(dev.K_m * current_A)
        qfrc, sig = np.zeros((4, n)), np.zeros((len(SIGNALS), n))
        pen_max = np.zeros(n)
        tau_w, tau_dist, u = (np.ascontiguousarray(x, dtype=float) for x in (tau_w, tau_dist, u))
        locked = np.zeros(n, dtype=bool) if locked is None else np.ascontiguousarray(locked, dtype=bool)
        if self.step_kernel is not None:
            bad = np.zeros(n, dtype=bool)
            self.step_kernel(self.substeps, self._tables, self._gravity, self.theta, self.theta_dot, self._M,
                             self._bias, active, tau_w, T_motor, u, self.mu, tau_dist, self._passive, self._muscle,
                             self._geometry, self._ground, self.h, self._fatigue_par, self._stim, dev.f_s, dev.w_p,
                             self.dt, self.mu_stance, self.fatigue, dev.efficiency, locked, self.lock_angle,
                             self._clutch, qfrc, sig, motor_e, fes_e, pen_max, bad)
        else:
            I_t, I_s, R_s = self._stim
            fes_e[:] = self.dt * np.stack([fes_power_W(u, I_t, I_s, R_s, dev.f_s, dev.w_p, c)
                                           for c in FES_POWER_CONVENTIONS]).sum(axis=1)
            bad = self._step_mujoco(active, tau_w, T_motor, u, tau_dist, locked, qfrc, sig, motor_e, pen_max)
        return StepSignals(sig[0:3], T_motor, sig[3:6], sig[6:10], fes_e, motor_e, pen_max, bad, sig[11], sig[12])

    def _step_mujoco(self, active: np.ndarray, tau_w: np.ndarray, T_motor: np.ndarray, u: np.ndarray,
                     tau_dist: np.ndarray, locked: np.ndarray, qfrc: np.ndarray, sig: np.ndarray, motor_e: np.ndarray,
                     pen_max: np.ndarray) -> np.ndarray:
        """The control step on MuJoCo (the reference): per step and column, ``mj_step1`` for ``M``
        and ``C qd + G`` at the state, the force kernel, ``mj_step2``. Returns which columns MuJoCo
        found unstable (it then resets them to ``qpos0``)."""
        h = self.h
        T_f, T_r, mu_min = self._fatigue_par[:, 0], self._fatigue_par[:, 1], self._fatigue_par[:, 2]
        mu_inf = steady_fatigue(u, T_f, T_r, mu_min)
        decay, decay_stance = np.exp(-(u / T_f + (1.0 - u) / T_r) * h), np.exp(-h / T_r)
        sims = [s for s in self.sims if s is not None]
        bad0 = [s.instabilities for s in sims]
        columns = [(j, self.sims[j]) for j in np.flatnonzero(active).tolist()]
        for _ in range(self.substeps):
            for j, sim in columns:
                sim.prepare_step()  # type: ignore[union-attr]
                self._gather(j, sim)  # type: ignore[arg-type]
            self.kernel(self.theta, self.theta_dot, self._M, self._bias, active, tau_w, T_motor, u, self.mu,
                        tau_dist, self._passive, self._muscle, self._geometry, self._ground, h, mu_inf, decay,
                        decay_stance, self.mu_stance, self.fatigue, self.device.efficiency, locked, self.lock_angle,
                        self._clutch, qfrc, sig, motor_e)
            np.maximum(pen_max, sig[10], out=pen_max)
            for j, sim in columns:
                sim.finish_step(qfrc[:, j])  # type: ignore[union-attr]
        for j, sim in columns:
            self.theta[:, j], self.theta_dot[:, j] = sim.data.qpos, sim.data.qvel  # type: ignore[union-attr]
        return np.array([s.instabilities > b for s, b in zip(sims, bad0)])

    def swap_legs(self, j: int) -> None:
        """After a completed step the swing leg becomes the stance leg: the fatigue sets trade places."""
        self.mu[:, j], self.mu_stance[:, j] = self.mu_stance[:, j].copy(), self.mu[:, j].copy()


def initial_fatigue(value: float | Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """``(mu_swing, mu_stance)`` of a fatigue option: one number for all twelve groups, six for both
    legs, or twelve (swing leg first)."""
    a = np.atleast_1d(np.asarray(value, dtype=float))
    if a.size == 1:
        a = np.full(2 * N_GROUPS, a[0])
    elif a.size == N_GROUPS:
        a = np.concatenate([a, a])
    if a.shape != (2 * N_GROUPS,) or not np.all((a > 0.0) & (a <= 1.0)):
        raise ValueError(f"fatigue must be one number, {N_GROUPS} (both legs) or {2 * N_GROUPS} (swing leg "
                         f"first) numbers in (0, 1], groups {list(GROUPS)}, got {value!r}")
    return a[:N_GROUPS].copy(), a[N_GROUPS:].copy()

