"""Environments of the planar walkers: ``fes_gym/Walker-v0`` (three links; seed 002 ch. 2-3) and
``fes_gym/Walker5-v0`` (five links, RABBIT; ch. 4.4).

One :class:`WalkerBatch` steps a batch of walkers (the swing phase of
:mod:`fes_gym.plants.walker_kernels` on the planar core's compiled dynamics or on MuJoCo, the
impact map and the leg exchange of :mod:`fes_gym.plants.walker`) and computes their reward,
termination, observation and info; the single env holds a batch of one, the native vector env one
row per sub-environment, so both run the same code bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from gymnasium import spaces

from ..errors import ConfigError
from ..plants.kernel_cache import HoldsKernels, kernel_factory
from ..plants.planar import MujocoTree, TreeRenderer
from ..plants.walker import WalkerLayout, WalkerModel, walker_model, walker_tree
from ..plants.walker_gait import start_state, virtual_constraint
from ..plants.walker_kernels import swing_functions, walker_step_kernel
from ..subjects import Subject
from ..tasks.walker import WalkerTask, make_walker_task
from ..validation import check_bool, check_choice, check_number, check_numbers
from ._checks import check_env_kwargs, check_interval, check_timing_and_reward, resolve_subject
from .actuators import Actuator, EnvDescription
from .base import PlantEnv, PlantVectorEnv, check_action_array

DEFAULT_SUBJECT = "grizzle2001/walker3"
LINK_VARIANTS = {3: ("biped", DEFAULT_SUBJECT), 5: ("biped5", "chevallereau2003/walker5")}
"""Per link count: the registry plant (:class:`WalkerEnv`, :class:`Walker5Env`) and its default subject."""
REWARD_TERMS = ("speed", "stimulation", "motor_power", "fatigue")
DEFAULT_REWARD_WEIGHTS = {"speed": 1.0, "stimulation": 0.05, "motor_power": 0.005, "fatigue": 0.1}
MAX_RATE = 50.0  # rad/s: observation bound of the joint rates
# Stimulator of spec gait.md sec. 10 (K16 L1955, Parastep [76]): P = (f_s w_p I)^2 R_s per channel,
# I = I_t + u (I_s - I_t) for u > 0 and no charge at u = 0 (the spec's convention (a)).
FES_FREQUENCY_HZ, FES_PULSE_WIDTH_S = 24.0, 150e-6
FES_THRESHOLD_A, FES_SATURATION_A, SKIN_RESISTANCE_OHM = 0.1, 0.3, 1000.0
MOTOR_EFFICIENCY = 0.8  # spec gait.md sec. 8.1 (K16 L1955)
PHYSICS = ("compiled", "mujoco")
"""What integrates the swing phase: the planar core's numba dynamics inside one compiled control
step (the default on the numba backend: no Python call per substep), or MuJoCo, one ``mj_step``
call per substep (the reference the compiled step is tested against; the numba-free path). Both
hold the force over a substep and use RK4, with the same force, fatigue and impact code."""


@dataclass
class WalkerConfig:
    """Validated env settings (see :class:`WalkerEnv` for their meaning)."""

    subject: Any = None
    task: Any = "walk"
    duration: float | None = None
    dt: float = 0.01
    substeps: int = 1
    observe: str = "measured"
    reward_weights: Mapping[str, float] = field(default_factory=dict)
    disturbance: Callable[[float], float] | None = None  # moment on the torso t -> N m
    fatigue: bool = True
    initial_fatigue: float = 1.0
    initial_angle_noise: float = 0.0
    links: int = 3
    K_m: float = 6.0
    i_max: float = 9.0
    safe_hip_height: tuple[float, float] = (0.5, 1.5)
    safe_torso_angle: tuple[float, float] = (-1.2, 1.2)
    min_step_length: float = 0.15
    physics: str | None = None  # None: "compiled" on the numba backend, else "mujoco"

    task_obj: WalkerTask = field(init=False)
    weights: dict = field(init=False)
    sampler: Any = field(init=False, default=None)
    fixed_subject: Subject | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        self.links = check_choice(self.links, "links", tuple(LINK_VARIANTS))
        plant, default = LINK_VARIANTS[self.links]
        if self.subject is None:
            self.subject = default
        self.sampler, self.fixed_subject = resolve_subject(self.subject, plant, default)
        self.duration, self.dt, self.substeps, self.weights = check_timing_and_reward(
            self.duration, self.dt, 0.05, self.substeps, self.observe, self.reward_weights, REWARD_TERMS,
            DEFAULT_REWARD_WEIGHTS)
        self.task_obj = make_walker_task(self.task, self.duration)
        if self.disturbance is not None and not callable(self.disturbance):
            raise ConfigError(f"disturbance must be None or a function t -> torso moment (N m), got {self.disturbance!r}")
        self.fatigue = check_bool(self.fatigue, "fatigue")
        self.initial_fatigue = check_number(self.initial_fatigue, "initial_fatigue", 0.0, 1.0, low_open=True)
        self.initial_angle_noise = check_number(self.initial_angle_noise, "initial_angle_noise", 0.0, 0.3, unit="rad")
        self.K_m = check_number(self.K_m, "K_m", 0.0, low_open=True, unit="N m/A")
        self.i_max = check_number(self.i_max, "i_max", 0.0, low_open=True, unit="A")
        self.safe_hip_height = check_interval(self.safe_hip_height, "safe_hip_height", "leg lengths")
        self.safe_torso_angle = check_interval(self.safe_torso_angle, "safe_torso_angle", "rad")
        self.min_step_length = check_number(self.min_step_length, "min_step_length", 0.0, 1.0, unit="leg lengths")
        if self.physics is not None:
            self.physics = check_choice(self.physics, "physics", PHYSICS)
        if self.fixed_subject is not None:
            check_links(self.fixed_subject, self.links)

    @classmethod
    def from_kwargs(cls, kwargs: Mapping[str, Any]) -> WalkerConfig:
        check_env_kwargs(kwargs, [f.name for f in fields(cls) if f.init], "walker")
        return cls(**kwargs)

    def disturbance_grid(self, n_steps: int) -> np.ndarray:
        """Torso moment (N m) per control step (held over the step that starts at each time)."""
        if self.disturbance is None:
            return np.zeros(n_steps + 1)
        tau = np.array([float(self.disturbance(k * self.dt)) for k in range(n_steps + 1)])
        if not np.all(np.isfinite(tau)):
            raise ConfigError("disturbance: the function must return a finite torso moment (N m)")
        return tau


def check_links(subject: Subject, links: int) -> None:
    if int(subject["n_links"]) != links:
        raise ConfigError(f"subject: {subject.id!r} is a {int(subject['n_links'])}-link walker; this env has "
                          f"links={links}")


class WalkerPlant:
    """One subject's walker: its casadi twin, per-group muscle data and layout maps."""

    def __init__(self, subject: Subject) -> None:
        self.subject = subject
        self.model: WalkerModel = walker_model(subject)
        lay = self.model.layout
        self.layout = lay
        tree = self.model.tree
        v = subject.values
        # per group (flexor, extensor per actuated joint): c = (unused, c1..c5)
        self.coefficients = np.array([[0.0] + [v[f"{kind}_{side}_c{i}"] for i in range(1, 6)]
                                      for kind in lay.joint_kind for side in ("flexor", "extensor")])
        self.fatigue_constants = np.array([v["T_f"], v["T_r"], v["mu_min"]])
        self.leg_length_m = sum(s.length_m for s in tree.segments if s.name.startswith("stance_"))
        self.gravity_mps2 = tree.gravity_mps2
        n = lay.nq
        # absolute torso angle = torso_row . q (the hinge angles add along the chain)
        torso = [s.name for s in tree.segments].index("torso")
        angles = self.model.symbolic.absolute_angles
        self.torso_row = np.array([float(angles(e)[torso]) - float(angles(np.zeros(n))[torso]) for e in np.eye(n)])
        assert set(self.torso_row.tolist()) <= {0.0, 1.0}
        # at an impact the stance and swing groups of each joint kind swap (they follow the legs)
        groups = lay.groups
        partner = {g: g.replace("stance_", "swing_") if g.startswith("stance_") else g.replace("swing_", "stance_")
                   for g in groups}
        self.swap = np.array([groups.index(partner[g]) for g in groups])
        self.signs = lay.anatomical_sign
        self.n_groups = len(groups)
        site_names = [s.name for s in tree.sites]
        self.hip_site, self.foot_site = site_names.index("hip"), site_names.index("swing_foot")
        self.constraint = virtual_constraint(subject)
        self.start_state = start_state(subject)


@kernel_factory
def bookkeeping_kernels(backend: str) -> tuple[Callable[..., None], Callable[..., int]]:
    """``(inputs, account)`` over a batch (rows: sub-envs), numba-compiled or plain Python.

    ``inputs(A, active, i_max, K_m, tau_d, K, U, CUR, MOTOR, MOMENT, impact_now, failed, start)``:
    for the ``active`` rows the stimulation ``(a + 1) / 2``, motor currents ``a i_max`` and torques
    ``K_m i`` of the normalized actions ``A``, the torso moment of the step, and the step's flags
    cleared. ``account(active, stepped, dt, efficiency, n_steps, Q, QD, U, MOTOR, MU, signs,
    torso_row, pos, vel, hip_site, leg_length, limits, weights, full, K, power, energy, hip, torso,
    reward, code, failed, terminated, truncated, obs)``: the torso angle, the hip (x, z, vx) from
    the sites ``pos``/``vel``, the clipped observation, and with ``stepped`` the FES and motor power
    and energy, the step count, the reward, the termination code (0: none, 1: hip height, 2: torso
    angle) and the flags (an inadmissible impact, ``failed``, terminates too; inactive rows neither
    terminate nor truncate) of :class:`WalkerEnv`'s docstring; returns how many rows terminated.
    """
    if backend == "numba":
        from ..plants._jit import njit as compile
    else:
        compile = _identity
    channel_power = compile(fes_channel_power_W)

    def inputs(A, active, i_max, K_m, tau_d, K, U, CUR, MOTOR, MOMENT, impact_now, failed, start):
        ng, nj = U.shape[1], CUR.shape[1]
        for j in range(A.shape[0]):
            if active[j]:
                impact_now[j], failed[j], start[j] = False, False, 0
                for g in range(ng):
                    U[j, g] = 0.5 * (A[j, g] + 1.0)
                for a in range(nj):
                    CUR[j, a] = A[j, ng + a] * i_max
                    MOTOR[j, a] = K_m * CUR[j, a]
                MOMENT[j] = tau_d[K[j]]

    def account(active, stepped, dt, efficiency, n_steps, Q, QD, U, MOTOR, MU, signs, torso_row, pos, vel,
                hip_site, leg_length, limits, weights, full, K, power, energy, hip, torso, reward, code, failed,
                terminated, truncated, obs):
        nq, ng, n_terminated = Q.shape[1], U.shape[1], 0
        for j in range(Q.shape[0]):
            terminated[j], truncated[j] = False, False
            if not active[j]:
                continue
            t = 0.0
            for i in range(nq):  # the absolute angle sums the hinges from the root (zero_rad = 0)
                if torso_row[i] != 0.0:
                    t += Q[j, i]
            torso[j] = t
            hip[j, 0], hip[j, 1], hip[j, 2] = pos[j, hip_site, 0], pos[j, hip_site, 1], vel[j, hip_site, 0]
            for i in range(nq):
                obs[j, i] = min(max(Q[j, i], -MAX_RATE), MAX_RATE)
                obs[j, nq + i] = min(max(QD[j, i], -MAX_RATE), MAX_RATE)
            if full:
                for g in range(ng):
                    obs[j, 2 * nq + g] = min(max(MU[j, g], -MAX_RATE), MAX_RATE)
            if not stepped:
                continue
            fes_power, stim_sq, motor_power, mu_sum = 0.0, 0.0, 0.0, 0.0
            for g in range(ng):
                fes_power += channel_power(U[j, g])
                stim_sq += U[j, g] * U[j, g]
                mu_sum += MU[j, g]
            for a in range(nq - 1):
                motor_power += abs(MOTOR[j, a] * signs[a] * QD[j, a + 1])
            power[j, 0], power[j, 1] = fes_power, motor_power / efficiency
            energy[j, 0] += power[j, 0] * dt
            energy[j, 1] += power[j, 1] * dt
            K[j] += 1
            height = hip[j, 1] / leg_length[j]
            code[j] = 0
            if not limits[0] <= height <= limits[1]:
                code[j] = 1
            elif not limits[2] <= t <= limits[3]:
                code[j] = 2
            reward[j] = (weights[0] * hip[j, 2] - weights[1] * stim_sq - weights[2] * power[j, 1]
                         - weights[3] * (1.0 - mu_sum / ng))
            terminated[j] = failed[j] or code[j] > 0
            truncated[j] = K[j] >= n_steps and not terminated[j]
            n_terminated += terminated[j]
        return n_terminated

    return compile(inputs), compile(account)


def _identity(f: Callable) -> Callable:
    return f


class WalkerBatch(HoldsKernels):
    """``N`` walkers' episodes (rows: sub-envs, each with its own subject): state, step, reward,
    termination, observation and info. The single env holds a batch of one, the native vector env
    one row per sub-env, so both run the same code bit for bit.

    ``physics`` (:data:`PHYSICS`) integrates the swing phase: ``"compiled"`` runs every row's control
    step in one numba call (:func:`~fes_gym.plants.walker_kernels.walker_step_kernel`), ``"mujoco"``
    steps one MuJoCo model per row and substep. Both evaluate the same force and fatigue functions
    (:func:`~fes_gym.plants.walker_kernels.swing_functions`) and the same impact code
    (:meth:`_impact`, the casadi twin's impact map at the state interpolated to the ground crossing).
    """

    def __init__(self, cfg: WalkerConfig, n: int, backend: str, physics: str) -> None:
        self.cfg, self.n = cfg, n
        self.n_steps = int(round(cfg.task_obj.duration / cfg.dt))
        self.tau_d = cfg.disturbance_grid(self.n_steps)
        self.h = cfg.dt / cfg.substeps
        self.forces, self.fatigue_step = swing_functions(backend)
        self.step_kernel = walker_step_kernel() if physics == "compiled" else None
        self.inputs, self.account = bookkeeping_kernels(backend)
        lay = WalkerLayout(cfg.links)
        nq, ng, nj = lay.nq, len(lay.groups), lay.nq - 1
        self.plants: list[WalkerPlant | None] = [None] * n
        self.sims: list[MujocoTree | None] = [None] * n
        self.TABLE = np.zeros((n, 0, 0))  # sized on the first load (the segment count of the layout)
        self.SITES = np.zeros((n, 0, 3))
        self.ws: tuple[np.ndarray, ...] = ()
        self.GRAVITY, self.COEF, self.FAT = np.zeros(n), np.zeros((n, ng, 6)), np.ones((n, 3))
        self.min_step, self.leg_length = np.zeros(n), np.ones(n)
        self.signs, self.torso_row = lay.anatomical_sign, np.zeros(nq)
        self.hip_site = self.foot_site = 0
        self.Q, self.QD, self.MU = np.zeros((n, nq)), np.zeros((n, nq)), np.ones((n, ng))
        self.U, self.CUR, self.MOTOR, self.FES = np.zeros((n, ng)), np.zeros((n, nj)), np.zeros((n, nj)), np.zeros((n, nj))
        self.MOMENT, self.qfrc = np.zeros(n), np.zeros((n, nq))
        self.K, self.n_impacts, self.stance_leg = np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n, np.int64)
        self.stance_x, self.foot_z, self.torso = np.zeros(n), np.zeros(n), np.zeros(n)
        self.hip, self.power, self.energy = np.zeros((n, 3)), np.zeros((n, 2)), np.zeros((n, 2))
        self.reward, self.code = np.zeros(n), np.zeros(n, np.int64)
        self.impact_now, self.failed = np.zeros(n, bool), np.zeros(n, bool)
        self.terminated, self.truncated = np.zeros(n, bool), np.zeros(n, bool)
        self.pre, self.start, self.stop = np.zeros((n, 2, nq)), np.zeros(n, np.int64), np.zeros(n, np.int64)
        self.pos, self.vel = np.zeros((n, 0, 2)), np.zeros((n, 0, 2))
        self.site_names: list[str] = []
        self.scratch = np.zeros((7, nq))
        self.last_q, self.last_qd, self.last_post_qd = np.zeros((n, nq)), np.zeros((n, nq)), np.zeros((n, nq))
        self.last_impulse, self.last_scalars = np.zeros((n, 2)), np.zeros((n, 4))
        """``last_scalars``: pre- and post-impact hip speed, step length, kinetic energy lost."""
        self.full = cfg.observe == "full"
        self.obs = np.zeros((n, 2 * nq + (ng if self.full else 0)))
        self.limits = np.array([*cfg.safe_hip_height, *cfg.safe_torso_angle])
        self.weights = np.array([cfg.weights[k] for k in REWARD_TERMS])
        self.reasons = [""] * n
        self._impacted: list[int] = []  # rows with an impact in this step

    def load(self, j: int, plant: WalkerPlant, x0: np.ndarray, mu0: np.ndarray) -> None:
        """Start row ``j``: subject ``plant``, state ``x0 = [q, qd]`` and fatigue ``mu0``."""
        cfg = self.cfg
        if plant is not self.plants[j]:
            self.plants[j], self.sims[j] = plant, None
            tree = plant.model.tree
            if not self.site_names:
                self.site_names = [site.name for site in tree.sites]
                self.pos, self.vel = np.zeros((self.n, len(tree.sites), 2)), np.zeros((self.n, len(tree.sites), 2))
            if self.step_kernel is not None:  # the compiled dynamics read the tree as tables
                from ..plants.planar.kernels import site_table, tree_table, workspace

                table = tree_table(tree)
                if self.TABLE.shape[1:] != table.shape:
                    self.TABLE = np.zeros((self.n,) + table.shape)
                    self.SITES = np.zeros((self.n, len(tree.sites), 3))
                    self.ws = workspace(tree)
                self.TABLE[j], self.SITES[j] = table, site_table(tree)
            self.GRAVITY[j] = plant.gravity_mps2
            self.COEF[j], self.FAT[j] = plant.coefficients, plant.fatigue_constants
            self.min_step[j] = cfg.min_step_length * plant.leg_length_m
            self.leg_length[j] = plant.leg_length_m
            self.torso_row, self.hip_site, self.foot_site = plant.torso_row, plant.hip_site, plant.foot_site
        nq = plant.layout.nq
        self.Q[j], self.QD[j], self.MU[j] = x0[:nq], x0[nq:], mu0
        for a in (self.U, self.CUR, self.MOTOR, self.FES, self.power, self.energy, self.last_q, self.last_qd,
                  self.last_post_qd, self.last_impulse, self.last_scalars):
            a[j] = 0.0
        self.K[j] = self.n_impacts[j] = self.stance_leg[j] = 0
        self.stance_x[j], self.impact_now[j], self.reasons[j] = 0.0, False, ""
        row = np.arange(self.n) == j
        self._sites(row)
        self.foot_z[j] = self.pos[j, self.foot_site, 1]
        self._account(row, False)

    # --- dynamics ---------------------------------------------------------------------------------
    def step(self, A: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance the ``active`` rows by one control step under normalized actions ``A (N, n_act)``;
        ``(reward, terminated, truncated)`` (inactive rows: not terminated nor truncated), the
        reasons of the terminated rows in :attr:`reasons`."""
        cfg = self.cfg
        failed = self.failed
        self.inputs(A, active, cfg.i_max, cfg.K_m, self.tau_d, self.K, self.U, self.CUR, self.MOTOR, self.MOMENT,
                    self.impact_now, failed, self.start)
        self._impacted.clear()
        if self.step_kernel is not None:
            self._step_compiled(active)
        else:
            self._step_mujoco(active)
        if cfg.fatigue:  # the groups follow the legs once fatigue has advanced over the step
            for j in self._impacted:
                if not failed[j]:
                    self._swap_groups(j)
        if self._account(active, True):
            for j in np.flatnonzero(self.terminated & ~failed).tolist():
                if self.code[j] == 1:
                    height = self.hip[j, 1] / self.leg_length[j]
                    self.reasons[j] = f"fall: hip height {height:.3f} leg lengths left safe_hip_height"
                else:
                    self.reasons[j] = f"fall: torso angle {self.torso[j]:.3f} rad left safe_torso_angle"
        return self.reward.copy(), self.terminated.copy(), self.truncated.copy()

    def _step_compiled(self, active: np.ndarray) -> None:
        cfg, failed = self.cfg, self.failed
        run = active
        while self._run_kernel(run, cfg.fatigue):
            hits = np.flatnonzero(run & (self.stop >= 0)).tolist()
            run = np.zeros(self.n, bool)
            for j in hits:
                if self._impact(j, float(self.pos[j, self.foot_site, 1])):
                    self.start[j] = self.stop[j] + 1
                else:
                    failed[j], self.start[j] = True, cfg.substeps  # only the fatigue step is left
                run[j] = True

    def _run_kernel(self, run: np.ndarray, fatigue: bool) -> int:
        """The compiled swing phase of the ``run`` rows from their ``start``; how many stopped at an impact."""
        assert self.step_kernel is not None
        cfg = self.cfg
        return self.step_kernel(self.start, cfg.substeps, self.h, cfg.dt, fatigue, self.Q, self.QD, self.MU, self.U,
                                self.MOTOR, self.MOMENT, self.signs, self.torso_row, self.COEF, self.FAT, self.TABLE,
                                self.GRAVITY, self.SITES, self.foot_site, self.min_step, self.foot_z, run, self.qfrc,
                                self.FES, self.pre, self.stop, self.pos, self.vel, self.ws, self.scratch)

    def _step_mujoco(self, active: np.ndarray) -> None:
        cfg, failed = self.cfg, self.failed
        Q, QD = self.Q, self.QD
        for j in np.flatnonzero(active).tolist():
            sim = self._sim(j)
            data = sim.data
            for _ in range(cfg.substeps):
                self.pre[j, 0], self.pre[j, 1] = Q[j], QD[j]
                self.forces(j, Q, QD, self.MU, self.U, self.MOTOR, self.MOMENT, self.signs, self.torso_row, self.COEF,
                            self.qfrc, self.FES)
                sim.step(self.qfrc[j])
                Q[j], QD[j] = data.qpos, data.qvel
                x, _, z = data.site_xpos[self.foot_site].tolist()
                if self.foot_z[j] > 0.0 >= z and x > self.min_step[j]:
                    if not self._impact(j, z):
                        failed[j] = True
                        break
                    sim.set_state(Q[j], QD[j])
                else:
                    self.foot_z[j] = z
            if cfg.fatigue:
                self.fatigue_step(j, cfg.dt, self.MU, self.U, self.FAT)
        self._sites(active)

    def _sim(self, j: int) -> MujocoTree:
        sim = self.sims[j]
        if sim is None:
            plant = self.plants[j]
            assert plant is not None
            sim = self.sims[j] = MujocoTree(plant.model.tree, timestep_s=self.h)
        sim.set_state(self.Q[j], self.QD[j])
        return sim

    def _sites(self, rows: np.ndarray) -> None:
        """The sites' positions and velocities at the ``rows``' state (MuJoCo's, or the kernels')."""
        if self.step_kernel is not None:
            self.start[:] = self.cfg.substeps  # no substep left: the kernel only evaluates the sites
            self._run_kernel(rows, False)
            return
        for j in np.flatnonzero(rows).tolist():
            sim = self._sim(j)
            self.pos[j] = sim.data.site_xpos[:, [0, 2]]
            for k, site in enumerate(self.site_names):
                self.vel[j, k] = sim.site_velocity_xz(site)

    def _impact(self, j: int, z: float) -> bool:
        """Apply row ``j``'s impact at the swing foot's ground crossing (height ``z`` at the end of the
        substep that started at ``pre[j]``; the state there interpolated linearly); False if
        inadmissible (the state then stays at the substep's end)."""
        plant = self.plants[j]
        assert plant is not None
        model = plant.model
        s = self.foot_z[j] / (self.foot_z[j] - z)
        q0, qd0 = self.pre[j, 0].copy(), self.pre[j, 1].copy()
        q = q0 + s * (self.Q[j] - q0)
        qd = qd0 + s * (self.QD[j] - qd0)
        imp = model.impact(q, qd)
        foot_x = float(model.swing_foot(q)[0])
        sym = model.symbolic
        self.last_q[j], self.last_qd[j], self.last_post_qd[j], self.last_impulse[j] = q, qd, imp.qd, imp.impulse_Ns
        self.last_scalars[j] = (float(model.hip_velocity(q, qd)[0]), float(model.hip_velocity(imp.q, imp.qd)[0]),
                                foot_x, float(sym.kinetic_energy(q, qd)) - float(sym.kinetic_energy(imp.q, imp.qd)))
        self.impact_now[j] = True
        self._impacted.append(j)
        self.n_impacts[j] += 1
        if not imp.admissible:
            F_T, F_N = imp.impulse_Ns.tolist()
            self.reasons[j] = (f"inadmissible impact: F_N = {F_N:.3g} N s, |F_T| = {abs(F_T):.3g} N s "
                               f"(mu = {model.friction_coefficient:g})")
            return False
        self.Q[j], self.QD[j] = imp.q, imp.qd
        self.foot_z[j] = float(model.swing_foot(imp.q)[1])
        self.stance_x[j] += foot_x
        self.stance_leg[j] = 1 - self.stance_leg[j]
        if not self.cfg.fatigue:
            self._swap_groups(j)
        return True

    def _swap_groups(self, j: int) -> None:
        """Row ``j``'s stance and swing groups exchange their fatigue (they follow the legs)."""
        plant = self.plants[j]
        assert plant is not None
        self.MU[j] = self.MU[j][plant.swap]

    def _account(self, rows: np.ndarray, stepped: bool) -> int:
        return self.account(rows, stepped, self.cfg.dt, MOTOR_EFFICIENCY, self.n_steps, self.Q, self.QD, self.U,
                            self.MOTOR, self.MU, self.signs, self.torso_row, self.pos, self.vel, self.hip_site,
                            self.leg_length, self.limits, self.weights, self.full, self.K, self.power, self.energy,
                            self.hip, self.torso, self.reward, self.code, self.failed, self.terminated,
                            self.truncated, self.obs)

    # --- outputs ----------------------------------------------------------------------------------
    def observation(self) -> np.ndarray:
        return self.obs.astype(np.float32)

    def info_row(self, j: int) -> dict[str, Any]:
        """The single env's info of row ``j``."""
        plant = self.plants[j]
        assert plant is not None
        q = self.Q[j].copy()
        hip_x, hip_z, hip_v = self.hip[j].tolist()
        pre_hip, post_hip, step, loss = self.last_scalars[j].tolist()
        fes_power, motor_power = self.power[j].tolist()
        fes_energy, motor_energy = self.energy[j].tolist()
        return {
            "time": int(self.K[j]) * self.cfg.dt, "steps": int(self.n_impacts[j]), "impact": bool(self.impact_now[j]),
            "stance_leg": int(self.stance_leg[j]), "q": q, "qd": self.QD[j].copy(),
            "hip_x_m": float(self.stance_x[j]) + hip_x, "hip_height_m": hip_z, "hip_velocity_mps": hip_v,
            "swing_foot_height_m": float(self.foot_z[j]), "torso_angle_rad": float(self.torso[j]),
            "stimulation": self.U[j].copy(), "fatigue": self.MU[j].copy(), "fes_torque_Nm": self.FES[j].copy(),
            "motor_current_A": self.CUR[j].copy(), "motor_torque_Nm": self.MOTOR[j].copy(),
            "fes_power_W": fes_power, "motor_power_W": motor_power,
            "fes_energy_J": fes_energy, "motor_energy_J": motor_energy,
            "last_impact_pre_q": self.last_q[j].copy(), "last_impact_pre_qd": self.last_qd[j].copy(),
            "last_impact_post_qd": self.last_post_qd[j].copy(), "last_impact_impulse_Ns": self.last_impulse[j].copy(),
            "last_impact_pre_hip_speed_mps": pre_hip, "last_impact_post_hip_speed_mps": post_hip,
            "last_impact_step_length_m": step, "last_impact_energy_loss_J": loss,
            "output_rad": np.array(plant.constraint.output_floats(q.tolist())),
        }

    def info(self) -> dict[str, Any]:
        """The vector env's info: :meth:`info_row`'s keys, one row per sub-env."""
        c = self.cfg
        outputs = [p.constraint.output_floats(q) for p, q in zip(self.plants, self.Q.tolist())]  # type: ignore[union-attr]
        return {
            "time": self.K * c.dt, "steps": self.n_impacts.copy(), "impact": self.impact_now.copy(),
            "stance_leg": self.stance_leg.copy(), "q": self.Q.copy(), "qd": self.QD.copy(),
            "hip_x_m": self.stance_x + self.hip[:, 0], "hip_height_m": self.hip[:, 1].copy(),
            "hip_velocity_mps": self.hip[:, 2].copy(), "swing_foot_height_m": self.foot_z.copy(),
            "torso_angle_rad": self.torso.copy(), "stimulation": self.U.copy(), "fatigue": self.MU.copy(),
            "fes_torque_Nm": self.FES.copy(), "motor_current_A": self.CUR.copy(), "motor_torque_Nm": self.MOTOR.copy(),
            "fes_power_W": self.power[:, 0].copy(), "motor_power_W": self.power[:, 1].copy(),
            "fes_energy_J": self.energy[:, 0].copy(), "motor_energy_J": self.energy[:, 1].copy(),
            "last_impact_pre_q": self.last_q.copy(), "last_impact_pre_qd": self.last_qd.copy(),
            "last_impact_post_qd": self.last_post_qd.copy(), "last_impact_impulse_Ns": self.last_impulse.copy(),
            "last_impact_pre_hip_speed_mps": self.last_scalars[:, 0].copy(),
            "last_impact_post_hip_speed_mps": self.last_scalars[:, 1].copy(),
            "last_impact_step_length_m": self.last_scalars[:, 2].copy(),
            "last_impact_energy_loss_J": self.last_scalars[:, 3].copy(),
            "output_rad": np.array(outputs),
        }


def fes_channel_power_W(u: float) -> float:
    """Electrical power (W) of one stimulation channel at normalized stimulation ``u`` (spec sec. 10)."""
    if u <= 0.0:
        return 0.0
    current = FES_THRESHOLD_A + u * (FES_SATURATION_A - FES_THRESHOLD_A)
    return (FES_FREQUENCY_HZ * FES_PULSE_WIDTH_S * current) ** 2 * SKIN_RESISTANCE_OHM


class WalkerEnv(PlantEnv):
    """Planar biped with impacts driven by FES flexor/extensor groups and motors at each hip (seed 002 ch. 2-3).

    The three-link walker of Grizzle-Abba-Plestan (two legs, hip mass, torso; spec gait.md A.2):
    the stance foot is pinned during a step; when the swing foot comes down to the ground at least
    ``min_step_length`` leg lengths ahead of it an instantaneous impact (angular momentum conserved, spec A.1) exchanges the legs. Each hip
    (stance hip: torso on the stance leg; swing hip: swing leg on the torso) has a flexor and an
    extensor FES group (seed 002 eqs. 2.5-2.8, fatigue per group) and a motor ``K_m i`` (eq. 2.4).
    The groups follow the legs: at an impact the stance and swing groups exchange their fatigue.

    ## Action Space
    ``Box(-1, 1, (6,))``: stimulation ``(a + 1) / 2`` of ``[stance_hip_flexor, stance_hip_extensor,
    swing_hip_flexor, swing_hip_extensor]``, then motor currents ``a i_max`` A of ``[stance_hip,
    swing_hip]``. Nothing is clipped.

    ## Observation Space
    ``[q (3), qd (3)]``: the planar core's hinge coordinates (``stance_ankle`` = the stance leg's
    absolute angle, CCW from vertical; ``stance_hip`` = torso on the stance leg; ``swing_hip`` =
    swing leg on the torso; rad) and their rates (rad/s, clipped to +-50); ``observe="full"`` adds
    the fatigue of the four groups. float32.

    ## Rewards
    ``w_speed v_hip - w_stimulation sum u^2 - w_motor_power P_motor - w_fatigue mean(1 - mu)``.

    ## Episode End
    Terminated on a fall (the hip's height leaves ``safe_hip_height``, in leg lengths, or the
    torso's absolute angle leaves ``safe_torso_angle``, rad, CCW from vertical) or an inadmissible impact (``F_N <= 0`` or ``|F_T| > mu
    F_N``); truncated when the task's duration elapses.

    ## Info
    ``steps`` (impacts so far), ``impact`` (this control step), ``last_impact_*`` (pre/post joint
    rates, the ground impulse ``(F_T, F_N)`` N s, pre/post hip speed, step length, kinetic energy
    lost), ``output_rad`` (the designed gait's virtual-constraint outputs ``y = q_a - h_d(theta)`` at
    the state, :mod:`fes_gym.plants.walker_gait`), fatigue and stimulation per group, FES and motor torques per joint, FES and motor power
    and energy (spec gait.md sec. 8.1, 10), hip position and speed, torso angle.

    ## Arguments
    ``subject`` (default ``grizzle2001/walker3``), ``task`` (``walk``, ``walk_stsmc``, ``walk_ilc``),
    ``dt`` (s, default 0.01) and ``substeps`` (RK4 steps per control step, default 1; the
    FES torques are recomputed each substep and held over it; the impact is placed at the swing foot's ground
    crossing by linear interpolation of the state within the substep, and the rest of that
    substep is not integrated again; fatigue advances exactly over each control step with the
    stimulation held, the torques using its value at the step's start), ``K_m`` (6 N m/A) and
    ``i_max`` (9 A) of the LPA-17-100-SP hip motors (seed 002 L1339), ``links`` (3; five links are
    ``fes_gym/Walker5-v0``, :class:`Walker5Env`),
    ``safe_hip_height``, ``safe_torso_angle``, ``min_step_length`` (0.15: a straight-legged
    point-foot walker passes its swing foot through the ground near mid-step, where the legs pass
    each other; that contact is ignored, as seed 002's angle-defined step end does),
    ``disturbance`` (torso moment ``t -> N m``), ``fatigue``, ``initial_fatigue``,
    ``initial_angle_noise`` (uniform on every angle, rad). The RK4 stability check of the ODE
    plants is not made (the walker's modes are slow, about 5 rad/s).
    The episode starts at the start of a step of the designed gait (:mod:`fes_gym.plants.walker_gait`).
    ``physics`` (:data:`PHYSICS`): ``"compiled"`` (the default on the numba backend) runs each
    control step's swing phase (forces, RK4 substeps of the planar core's compiled rigid-body
    dynamics, the guard test, fatigue) in one numba call, since MuJoCo would cost a Python call
    per substep; ``"mujoco"`` (the default on the ``numpy`` backend, which has no compiled
    dynamics) steps MuJoCo, the reference the compiled step is tested against. Both use the same
    force, fatigue and impact code and agree to rounding (``tests/test_walker_physics.py``); the
    impact map is applied in Python (once per walking step) in both.
    Frames are drawn by MuJoCo either way.

    ## Version History
    * v0: initial release. ``physics`` added with ``"compiled"`` the default on the numba backend
      (before: MuJoCo stepped the swing phase, a Python call per substep; the compiled step is one
      numba call per control step, which makes the env faster); trajectories differ from the
      MuJoCo ones by rounding only. The swing foot's height after an impact now comes from the casadi twin in
      both physics (before: MuJoCo's site).
    """

    plant_name = "biped"

    def __init__(self, render_mode: str | None = None, backend: str | None = None, **kwargs: Any) -> None:
        self.config = WalkerConfig.from_kwargs(kwargs)
        cfg = self.config
        self.links = cfg.links
        self._init_template(render_mode, backend, {"links": cfg.links})
        if cfg.physics is None:
            cfg.physics = "compiled" if self.backend == "numba" else "mujoco"
        elif cfg.physics == "compiled" and self.backend != "numba":
            raise ConfigError("physics='compiled' needs backend='numba' (the planar core's rigid-body kernels are "
                              "numba); use physics='mujoco' with the numpy backend")
        self._set_render_fps(cfg.dt)
        lay = WalkerLayout(cfg.links)
        self.layout = lay
        self.actuators = tuple(Actuator(g, "stimulation", "1", 0.0, 1.0) for g in lay.groups) + tuple(
            Actuator(f"{j}_motor", "motor", "A", -cfg.i_max, cfg.i_max) for j in lay.actuated)
        self.n_act = len(self.actuators)
        names = tuple(f"q_{j}" for j in lay.joint_names) + tuple(f"qd_{j}" for j in lay.joint_names)
        self.observation_names = names + (tuple(f"fatigue_{g}" for g in lay.groups) if cfg.observe == "full" else ())
        self.action_space = spaces.Box(-1.0, 1.0, (self.n_act,), dtype=np.float32)
        high = np.full(len(self.observation_names), MAX_RATE, dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self._core = WalkerBatch(cfg, 1, self.backend, cfg.physics)
        self._all = np.ones(1, bool)
        self._renderer: TreeRenderer | None = None
        self._display: MujocoTree | None = None

    @property
    def description(self) -> EnvDescription:
        return EnvDescription(env_id=self.env_id, dt=self.config.dt, actuators=self.actuators,
                              observation_names=self.observation_names, observe=self.config.observe,
                              subject=self.subject, task=self.config.task_obj, K_m=self.config.K_m)

    def _use_subject(self, subject: Subject) -> None:
        check_links(subject, self.config.links)
        self._plant = WalkerPlant(subject)
        self._display = None

    def _initial_state(self, options: dict) -> tuple[np.ndarray, np.ndarray]:
        cfg, lay = self.config, self.layout
        ng, n = len(lay.groups), lay.nq
        fat = options.get("fatigue", cfg.initial_fatigue)
        mu = np.broadcast_to(np.asarray(fat, dtype=float), (ng,)).copy() if np.ndim(fat) == 0 else np.asarray(fat, float)
        if mu.shape != (ng,) or not np.all((mu > 0.0) & (mu <= 1.0)):
            raise ConfigError(f"reset option 'fatigue' must be a number or {ng} numbers in (0, 1], got {fat!r}")
        x = self._plant.start_state.copy()
        if cfg.initial_angle_noise > 0:
            x[:n] += self.np_random.uniform(-cfg.initial_angle_noise, cfg.initial_angle_noise, n)
        if "state" in options:
            x = check_numbers(options["state"], "reset option 'state'", (1,))
            if x.shape != (2 * n,):
                raise ConfigError(f"reset option 'state' must be [q ({n}), qd ({n})], {2 * n} finite numbers, "
                                  f"got {options['state']!r}")
        return x, mu

    def _start(self, x0: tuple[np.ndarray, np.ndarray]) -> None:
        self._core.load(0, self._plant, *x0)

    def _check_action(self, action: Any) -> Any:
        return check_action_array(action, self.n_act)

    def _step(self, action: np.ndarray) -> tuple:
        core = self._core
        reward, terminated, truncated = core.step(action[None], self._all)
        return self._transition(reward[0], terminated[0], truncated[0], core.reasons[0])

    def _observation(self) -> np.ndarray:
        return self._core.obs[0].astype(np.float32)

    def _info(self) -> dict[str, Any]:
        info = self._core.info_row(0)
        info["subject"] = self._plant.subject.id
        return info

    def render(self) -> np.ndarray | None:
        if not self._check_render():
            return None
        if self._display is None:
            self._display = MujocoTree(walker_tree(self._plant.subject, "floating"), timestep_s=self.config.dt)
            if self._renderer is not None:
                self._renderer.close()
            self._renderer = TreeRenderer(self._display.model, 320, 320)
        core = self._core
        assert self._renderer is not None
        q = np.concatenate([[core.stance_x[0], 0.0], core.Q[0]])
        self._display.set_state(q, np.zeros(len(q)))
        return np.ascontiguousarray(self._renderer.render(self._display.data))

    def __getstate__(self) -> dict[str, Any]:
        state = super().__getstate__()
        state["_renderer"], state["_display"] = None, None  # a GL context does not pickle; drawn anew
        return state


class Walker5Env(WalkerEnv):
    """``fes_gym/Walker5-v0``: :class:`WalkerEnv` with ``links=5``, the five-link RABBIT
    (Chevallereau et al. 2003; spec gait.md A.2) of the registry plant ``biped5`` (default subject
    ``chevallereau2003/walker5``; seed 002 ch. 4.4 walks it 10 steps). Torso, two thighs, two
    shanks, point feet; coordinates ``[stance_ankle, stance_knee, stance_hip, swing_hip,
    swing_knee]`` (:class:`~fes_gym.plants.walker.WalkerLayout`); a flexor and an extensor group
    and a motor at each hip and knee: ``Box(-1, 1, (12,))`` (8 stimulations, 4 currents),
    observation ``[q (5), qd (5)]`` (``observe="full"`` adds the 8 fatigues). The swing foot
    clears the ground at mid-step on the designed gait, so ``min_step_length`` only guards the
    start of a step.

    ## Version History
    * v0: initial release.
    """

    plant_name = "biped5"

    def __init__(self, render_mode: str | None = None, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(render_mode, backend, **{"links": 5, **kwargs})


class WalkerVectorEnv(PlantVectorEnv):
    """Native vector env of :class:`WalkerEnv`: one :class:`WalkerBatch` row per sub-environment
    (with ``physics="compiled"`` one numba call steps them all)."""

    env_class = WalkerEnv

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(num_envs, backend, **kwargs)
        self.links = self.config.links
        self._core = WalkerBatch(self.config, self.num_envs, self.backend, self.config.physics)

    def _load(self, j: int, x0: tuple[np.ndarray, np.ndarray]) -> None:
        self._core.load(j, self.template.plant, *x0)

    def _step_batch(self, actions: np.ndarray, pending: np.ndarray) -> tuple:
        reward, term, trunc = self._core.step(actions, ~pending)
        reason = np.full(self.num_envs, "", dtype=object)
        for j in np.flatnonzero(term).tolist():
            reason[j] = self._core.reasons[j]
        return reward, term, trunc, reason

    def _observation(self) -> np.ndarray:
        return self._core.observation()

    def _info(self) -> dict[str, Any]:
        out = self._core.info()
        out["subject"] = self._ids.copy()
        return out


class Walker5VectorEnv(WalkerVectorEnv):
    """Native vector env of :class:`Walker5Env`."""

    env_class = Walker5Env
