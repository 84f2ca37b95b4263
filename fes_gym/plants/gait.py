"""The hybrid FES + motor gait plant: four-link swing leg in MuJoCo (seed 000 ch. 7 sec. 7.1,
eq. 7.1; ``shared/spec/gait.md`` sec. 2-10).

``N`` plants as columns, one :class:`~fes_gym.plants.planar.MujocoTree` each (sampled subjects have
their own segment tables). Each MuJoCo step of ``h = dt / substeps`` holds the generalized force that
the plant computes at its start from the state (spec sec. 5):

    qfrc = J_theta^T (T_fes + K_m i - tau_p + tau_dist) + [tau_w, 0, 0, 0] + sum_points J_point^T F_point

(:mod:`.gait_muscles` for the joint moments, :mod:`.gait_contact` for the heel and toe forces,
``J_point`` from :meth:`~fes_gym.plants.planar.MujocoTree.site_jacobian_xz`). The fatigue states of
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
from .gait_actuators import GaitDevice, fes_power_W, motor_power_W
from .gait_contact import friction_force, implicit_normal_forces
from .gait_muscles import GaitMuscles, anatomical_angles, fes_moments, hinge_forces, muscle_gains, passive_moment
from .gait_subject import GROUPS
from .gait_tree import HEEL, TOE, gait_tree, step_poses
from .planar import MujocoTree

N_GROUPS = len(GROUPS)
INTEGRATOR = "Euler"
"""MuJoCo's semi-implicit Euler: the applied forces are held over each MuJoCo step, so the scheme is
first order in them whatever the integrator; RK4 would cost four times as much for no order."""

POINTS = (HEEL, TOE)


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


class GaitPlantBatch:
    """``N`` gait plants stepped together (the single env is ``N = 1``: the same code, bit for bit)."""

    def __init__(self, n: int, device: GaitDevice, dt: float, substeps: int, fatigue: bool) -> None:
        self.n, self.device, self.dt, self.substeps, self.fatigue = n, device, dt, substeps, fatigue
        self.h = dt / substeps
        self.plants: list[GaitSubjectPlant | None] = [None] * n
        self.sims: list[MujocoTree | None] = [None] * n
        self._passive = np.zeros((3, 7, n))
        self._muscle = np.zeros((N_GROUPS, 5, n))
        self._fatigue_par = np.ones((N_GROUPS, 3, n))
        self._ground = np.zeros((3, n))  # k, v_max, mu
        self._stim = np.zeros((3, n))     # I_t, I_s, R_s
        self.mu = np.ones((N_GROUPS, n))        # swing leg
        self.mu_stance = np.ones((N_GROUPS, n))  # stance leg (recovering)

    def load(self, j: int, plant: GaitSubjectPlant, theta: np.ndarray, theta_dot: np.ndarray,
             mu: np.ndarray, mu_stance: np.ndarray) -> None:
        """Column ``j`` starts at the given state with ``plant`` (its simulator rebuilt on a new subject)."""
        if self.plants[j] is not plant:
            self.plants[j], self.sims[j] = plant, plant.simulator()
            m, p = plant.muscles, plant.subject.values  # type: ignore[attr-defined]
            self._passive[:, :, j], self._muscle[:, :, j], self._fatigue_par[:, :, j] = m.passive, m.muscle, m.fatigue
            self._ground[:, j] = p["k_ground"], p["v_ground_max"], p["mu_ground"]
            self._stim[:, j] = p["I_t"], p["I_s"], p["R_s"]
        self.set_state(j, theta, theta_dot)
        self.mu[:, j], self.mu_stance[:, j] = mu, mu_stance

    def set_state(self, j: int, theta: np.ndarray, theta_dot: np.ndarray) -> None:
        sim = self.sims[j]
        assert sim is not None
        sim.set_state(np.asarray(theta, dtype=float), np.asarray(theta_dot, dtype=float))

    # --- state -----------------------------------------------------------------------------------
    @property
    def theta(self) -> np.ndarray:
        """Hinge angles ``(4, N)`` (rad)."""
        return np.stack([s.data.qpos for s in self.sims], axis=1)  # type: ignore[union-attr]

    @property
    def theta_dot(self) -> np.ndarray:
        return np.stack([s.data.qvel for s in self.sims], axis=1)  # type: ignore[union-attr]

    def points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Heel and toe positions ``(2, 2, N)``, velocities ``(2, 2, N)`` and Jacobians ``(2, 2, 4, N)``."""
        pos = np.empty((2, 2, self.n))
        vel = np.empty((2, 2, self.n))
        jac = np.empty((2, 2, 4, self.n))
        for j, sim in enumerate(self.sims):
            assert sim is not None
            for k, name in enumerate(POINTS):
                pos[k, :, j] = sim.site_xz(name)
                J = sim.site_jacobian_xz(name)
                jac[k, :, :, j] = J
                vel[k, :, j] = J @ sim.data.qvel
        return pos, vel, jac

    # --- dynamics --------------------------------------------------------------------------------
    def step(self, active: np.ndarray, tau_w: np.ndarray, current_A: np.ndarray, u: np.ndarray,
             tau_dist: np.ndarray) -> StepSignals:
        """Advance the ``active`` columns by one control step with the inputs held: walker moment
        ``(N,)`` N m, motor currents ``(3, N)`` A, stimulation ``(6, N)`` in [0, 1], external hip
        moment ``(N,)`` N m."""
        dev, h = self.device, self.h
        n = self.n
        fes_e, motor_e = np.zeros((2, n)), np.zeros((3, n))
        pen_max = np.zeros(n)
        bad0 = np.array([s.instabilities for s in self.sims])  # type: ignore[union-attr]
        T_motor = dev.K_m * current_A
        k_g, v_g, mu_g = self._ground
        I_t, I_s, R_s = self._stim
        p_fes = np.stack([fes_power_W(u, I_t, I_s, R_s, dev.f_s, dev.w_p, c)
                          for c in ("zero_at_rest", "threshold_floor")]).sum(axis=1)
        T_f, T_r, mu_min = self._fatigue_par[:, 0], self._fatigue_par[:, 1], self._fatigue_par[:, 2]
        mu_inf, rate = steady_fatigue(u, T_f, T_r, mu_min), u / T_f + (1.0 - u) / T_r
        decay = np.exp(-rate * h)
        decay_stance, mu_inf_stance = np.exp(-h / T_r), 1.0
        for _ in range(self.substeps):
            th, thd = self.theta, self.theta_dot
            phi, phid = anatomical_angles(th, thd)
            tau_p = [passive_moment(phi[i], phid[i], self._passive[i]) for i in range(3)]
            T_fes = fes_moments(muscle_gains(phi, phid, self._muscle), self.mu, u)
            T = [T_fes[i] + T_motor[i] - tau_p[i] for i in range(3)]
            T[0] = T[0] + tau_dist
            Q = hinge_forces(tau_w, T)
            pos, vel, jac = self.points()
            fz = implicit_normal_forces(pos[:, 1], vel[:, 1], jac[:, 1], np.stack(Q), self.sims, k_g, v_g, h)
            forces = []
            for k in range(2):
                fx = friction_force(fz[k], vel[k, 0], mu_g)
                forces += [fx, fz[k]]
                Q = [Q[i] + jac[k, 0, i] * fx + jac[k, 1, i] * fz[k] for i in range(4)]
                pen_max = np.maximum(pen_max, -pos[k, 1])
            qfrc = np.stack(Q)
            for j in np.flatnonzero(active).tolist():
                self.sims[j].step(qfrc[:, j])  # type: ignore[union-attr]
            motor_e += h * motor_power_W(dev.K_m, dev.efficiency, current_A, np.stack(phid))
            fes_e += h * p_fes
            if self.fatigue:
                self.mu = np.where(active, mu_inf + (self.mu - mu_inf) * decay, self.mu)
                self.mu_stance = np.where(active, mu_inf_stance + (self.mu_stance - mu_inf_stance) * decay_stance,
                                          self.mu_stance)
        bad = np.array([s.instabilities for s in self.sims]) > bad0  # type: ignore[union-attr]
        return StepSignals(np.stack(T_fes), T_motor, np.stack(tau_p), np.stack(forces), fes_e, motor_e, pen_max, bad)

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

