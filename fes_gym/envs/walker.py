"""Environments of the planar walkers: ``fes_gym/Walker-v0`` (three links; seed 002 ch. 2-3) and
``fes_gym/Walker5-v0`` (five links, RABBIT; ch. 4.4).

One :class:`WalkerCore` steps one walker (MuJoCo swing phase through the planar core, the impact
map and the leg exchange of :mod:`fes_gym.plants.walker`, the FES groups and motors of
:mod:`fes_gym.plants.walker_actuation`) and computes its reward, termination, observation and
info; the single env holds one, the native vector env one per sub-environment, so both run the
same code bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import mujoco
import numpy as np
from gymnasium import spaces

from ..errors import ConfigError
from ..physiology import fatigue_after
from ..plants.planar import MujocoTree, TreeRenderer
from ..plants.walker import WalkerModel, walker_model, walker_tree
from ..plants.walker_actuation import gaussian_gain
from ..plants.walker_gait import start_state, virtual_constraint
from ..subjects import Subject
from ..tasks.walker import WalkerTask, make_walker_task
from ..validation import check_bool, check_choice, check_number, check_numbers
from ._checks import check_env_kwargs, check_interval, check_timing_and_reward, resolve_subject
from .actuators import Actuator, EnvDescription
from .base import PlantEnv, PlantVectorEnv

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
    """One subject's walker: its casadi twin, MuJoCo tree and per-group muscle data."""

    def __init__(self, subject: Subject) -> None:
        self.subject = subject
        self.model: WalkerModel = walker_model(subject)
        lay = self.model.layout
        self.layout = lay
        v = subject.values
        # per group (flexor, extensor per actuated joint): c = (unused, c1..c5)
        self.coefficients = [tuple([0.0] + [v[f"{kind}_{side}_c{i}"] for i in range(1, 6)])
                             for kind in lay.joint_kind for side in ("flexor", "extensor")]
        self.T_f, self.T_r, self.mu_min = v["T_f"], v["T_r"], v["mu_min"]
        self.leg_length_m = sum(s.length_m for s in self.model.tree.segments if s.name.startswith("stance_"))
        n = lay.nq
        # absolute torso angle = torso_row . q (the hinge angles add along the chain)
        names = [s.joint for s in self.model.tree.segments if s.joint is not None]
        torso = [s.name for s in self.model.tree.segments].index("torso")
        angles = self.model.symbolic.absolute_angles
        self.torso_row = np.array([float(angles(e)[torso]) - float(angles(np.zeros(n))[torso]) for e in np.eye(n)])
        # at an impact the stance and swing groups of each joint kind swap (they follow the legs)
        groups = lay.groups
        partner = {g: g.replace("stance_", "swing_") if g.startswith("stance_") else g.replace("swing_", "stance_")
                   for g in groups}
        self.swap = [groups.index(partner[g]) for g in groups]
        assert len(names) == n
        self.signs = [float(v) for v in lay.anatomical_sign]
        self.torso_list = self.torso_row.tolist()
        assert set(self.torso_list) <= {0.0, 1.0}
        self.torso_chain = [i for i, r in enumerate(self.torso_list) if r == 1.0]
        self.n_groups = len(groups)
        self.constraint = virtual_constraint(subject)


class WalkerCore:
    """One walker's episode: state, step, reward, termination, observation, info."""

    def __init__(self, cfg: WalkerConfig) -> None:
        self.cfg = cfg
        self.n_steps = int(round(cfg.task_obj.duration / cfg.dt))
        self.tau_d = cfg.disturbance_grid(self.n_steps)
        self.plant: WalkerPlant | None = None
        self.sim: MujocoTree | None = None

    def load(self, plant: WalkerPlant, x0: np.ndarray, mu0: np.ndarray) -> None:
        cfg = self.cfg
        if plant is not self.plant:
            self.plant = plant
            self.sim = MujocoTree(plant.model.tree, timestep_s=cfg.dt / cfg.substeps)
            self.min_step_m = cfg.min_step_length * plant.leg_length_m
            self.site_index = {name: mujoco.mj_name2id(self.sim.model, mujoco.mjtObj.mjOBJ_SITE, name)
                               for name in ("hip", "swing_foot")}
        lay = plant.layout
        n, ng, nj = lay.nq, len(lay.groups), lay.nq - 1
        assert self.sim is not None
        self.sim.set_state(x0[:n], x0[n:])
        self.mu = [float(m) for m in mu0]
        self.k, self.n_impacts, self.stance_leg, self.stance_x = 0, 0, 0, 0.0
        self.u, self.current = [0.0] * ng, [0.0] * nj
        self.fes_torque, self.motor_torque = [0.0] * nj, [0.0] * nj
        self.fes_power, self.motor_power, self.fes_energy, self.motor_energy = 0.0, 0.0, 0.0, 0.0
        self.impact_now = False
        self.last_pre_q, self.last_pre_qd, self.last_post_qd = np.zeros(n), np.zeros(n), np.zeros(n)
        self.last_impulse = np.zeros(2)
        self.last_pre_hip, self.last_post_hip, self.last_step_length, self.last_energy_loss = 0.0, 0.0, 0.0, 0.0
        self.foot_z = float(self.sim.site_xz("swing_foot")[1])
        self.reason = ""
        self._measure()

    # --- dynamics ---------------------------------------------------------------------------------
    def _joint_torques(self, q: list[float], qd: list[float]) -> list[float]:
        """Generalized forces of the FES groups and motors at ``(q, qd)``; the FES torque per joint
        (anatomical sign) is kept for the info."""
        plant = self.plant
        assert plant is not None
        gain, coeff, u, mu, motor = gaussian_gain, plant.coefficients, self.u, self.mu, self.motor_torque
        qfrc = [0.0] * len(q)
        for j, s in enumerate(plant.signs):
            th, thd = s * q[j + 1], s * qd[j + 1]
            f, e = 2 * j, 2 * j + 1
            fes = gain(th, -thd, coeff[f]) * mu[f] * u[f] - gain(th, thd, coeff[e]) * mu[e] * u[e]
            self.fes_torque[j] = fes
            qfrc[j + 1] = s * (fes + motor[j])
        return qfrc

    def step(self, action: np.ndarray) -> tuple[float, bool, bool, str]:
        cfg, plant, sim = self.cfg, self.plant, self.sim
        assert plant is not None and sim is not None
        data, foot = sim.data, self.site_index["swing_foot"]
        a = action.tolist()
        ng = plant.n_groups
        self.u = [0.5 * (v + 1.0) for v in a[:ng]]
        self.current = [v * cfg.i_max for v in a[ng:]]
        self.motor_torque = [cfg.K_m * i for i in self.current]
        moment = float(self.tau_d[self.k])
        self.impact_now = False
        terminated = False
        mu_start = self.mu
        for _ in range(cfg.substeps):
            q, qd = data.qpos.tolist(), data.qvel.tolist()
            qfrc = self._joint_torques(q, qd)
            if moment != 0.0:
                qfrc = [f + moment * r for f, r in zip(qfrc, plant.torso_list)]
            sim.step(np.array(qfrc))
            x, _, z = data.site_xpos[foot].tolist()
            if self.foot_z > 0.0 >= z and x > self.min_step_m:
                if not self._impact(np.array(q), np.array(qd), self.foot_z / (self.foot_z - z)):
                    terminated = True
                    break
                z = float(data.site_xpos[foot][2])
            self.foot_z = z
        if cfg.fatigue:  # exact over the step with u held (eq. 2.8); the torques used mu at its start
            T_f, T_r, mu_min, dt = plant.T_f, plant.T_r, plant.mu_min, cfg.dt
            mu = [fatigue_after(dt, m, u, T_f, T_r, mu_min) for m, u in zip(mu_start, self.u)]
            self.mu = [mu[g] for g in plant.swap] if self.impact_now and not terminated else mu
        self.k += 1
        qd_now = data.qvel.tolist()
        fes_power = stim_sq = 0.0
        for u in self.u:
            fes_power += fes_channel_power_W(u)
            stim_sq += u * u
        motor_power = 0.0
        for j, s in enumerate(plant.signs):
            motor_power += abs(self.motor_torque[j] * s * qd_now[j + 1])
        self.fes_power, self.motor_power = fes_power, motor_power / MOTOR_EFFICIENCY
        self.fes_energy += self.fes_power * cfg.dt
        self.motor_energy += self.motor_power * cfg.dt
        self._measure()
        if not terminated:
            lo, hi = cfg.safe_hip_height
            height = self.hip_z / plant.leg_length_m
            if not lo <= height <= hi:
                terminated, self.reason = True, f"fall: hip height {height:.3f} leg lengths left safe_hip_height"
            elif not cfg.safe_torso_angle[0] <= self.torso <= cfg.safe_torso_angle[1]:
                terminated, self.reason = True, f"fall: torso angle {self.torso:.3f} rad left safe_torso_angle"
        w = cfg.weights
        reward = (w["speed"] * self.hip_speed - w["stimulation"] * stim_sq
                  - w["motor_power"] * self.motor_power - w["fatigue"] * (1.0 - sum(self.mu) / len(self.mu)))
        return reward, terminated, self.k >= self.n_steps and not terminated, self.reason if terminated else ""

    def _measure(self) -> None:
        """The hip, swing foot and torso of the current state (for the termination, reward and info)."""
        plant, sim = self.plant, self.sim
        assert plant is not None and sim is not None
        data = sim.data
        self.hip_x, _, self.hip_z = data.site_xpos[self.site_index["hip"]].tolist()
        self.hip_speed = float(sim.site_velocity_xz("hip")[0])
        q = data.qpos.tolist()
        self.torso = 0.0
        for i in plant.torso_chain:  # the absolute angle sums the hinges from the root (zero_rad = 0)
            self.torso += q[i]

    def _impact(self, q0: np.ndarray, qd0: np.ndarray, s: float) -> bool:
        """Apply the impact at the swing foot's ground crossing, a fraction ``s`` into the substep
        that started at ``(q0, qd0)`` (the state there interpolated linearly); False if inadmissible."""
        plant, sim = self.plant, self.sim
        assert plant is not None and sim is not None
        model = plant.model
        q = q0 + s * (sim.data.qpos - q0)
        qd = qd0 + s * (sim.data.qvel - qd0)
        imp = model.impact(q, qd)
        foot_x = float(model.swing_foot(q)[0])
        sym = model.symbolic
        self.last_pre_q, self.last_pre_qd, self.last_post_qd, self.last_impulse = q, qd, imp.qd, imp.impulse_Ns
        self.last_pre_hip = float(model.hip_velocity(q, qd)[0])
        self.last_post_hip = float(model.hip_velocity(imp.q, imp.qd)[0])
        self.last_step_length = foot_x
        self.last_energy_loss = float(sym.kinetic_energy(q, qd)) - float(sym.kinetic_energy(imp.q, imp.qd))
        self.impact_now = True
        self.n_impacts += 1
        if not imp.admissible:
            F_T, F_N = imp.impulse_Ns.tolist()
            self.reason = (f"inadmissible impact: F_N = {F_N:.3g} N s, |F_T| = {abs(F_T):.3g} N s "
                           f"(mu = {model.friction_coefficient:g})")
            return False
        sim.set_state(imp.q, imp.qd)
        self.stance_x += foot_x
        self.stance_leg = 1 - self.stance_leg
        if not self.cfg.fatigue:
            self.mu = [self.mu[g] for g in plant.swap]
        return True

    # --- outputs ----------------------------------------------------------------------------------
    def observation(self, full: bool) -> np.ndarray:
        assert self.sim is not None
        data = self.sim.data
        values = data.qpos.tolist() + data.qvel.tolist() + (self.mu if full else [])
        return np.array([min(max(v, -MAX_RATE), MAX_RATE) for v in values], dtype=np.float32)

    def info(self) -> dict[str, Any]:
        sim = self.sim
        assert sim is not None and self.plant is not None
        return {
            "time": self.k * self.cfg.dt, "steps": self.n_impacts, "impact": self.impact_now,
            "stance_leg": self.stance_leg, "q": sim.data.qpos.copy(), "qd": sim.data.qvel.copy(),
            "hip_x_m": self.stance_x + self.hip_x, "hip_height_m": self.hip_z, "hip_velocity_mps": self.hip_speed,
            "swing_foot_height_m": self.foot_z, "torso_angle_rad": self.torso,
            "stimulation": np.array(self.u), "fatigue": np.array(self.mu), "fes_torque_Nm": np.array(self.fes_torque),
            "motor_current_A": np.array(self.current), "motor_torque_Nm": np.array(self.motor_torque),
            "fes_power_W": self.fes_power, "motor_power_W": self.motor_power,
            "fes_energy_J": self.fes_energy, "motor_energy_J": self.motor_energy,
            "last_impact_pre_q": self.last_pre_q.copy(), "last_impact_pre_qd": self.last_pre_qd.copy(), "last_impact_post_qd": self.last_post_qd.copy(),
            "last_impact_impulse_Ns": self.last_impulse.copy(),
            "last_impact_pre_hip_speed_mps": self.last_pre_hip, "last_impact_post_hip_speed_mps": self.last_post_hip,
            "last_impact_step_length_m": self.last_step_length,
            "last_impact_energy_loss_J": self.last_energy_loss,
            "output_rad": np.array(self.plant.constraint.output_floats(sim.data.qpos.tolist())),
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
    ``dt`` (s, default 0.01) and ``substeps`` (MuJoCo RK4 steps per control step, default 1; the
    FES torques are recomputed each substep; the impact is placed at the swing foot's ground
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
    plants is not made (MuJoCo integrates; the walker's modes are slow, about 5 rad/s).
    The episode starts at the start of a step of the designed gait (:mod:`fes_gym.plants.walker_gait`).
    ``backend`` is accepted for the common interface; MuJoCo does the dynamics on either.

    ## Version History
    * v0: initial release.
    """

    plant_name = "biped"

    def __init__(self, render_mode: str | None = None, backend: str | None = None, **kwargs: Any) -> None:
        self.config = WalkerConfig.from_kwargs(kwargs)
        cfg = self.config
        self.links = cfg.links
        self._init_template(render_mode, backend, {"links": cfg.links})
        self._set_render_fps(cfg.dt)
        from ..plants.walker import WalkerLayout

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
        self._core = WalkerCore(cfg)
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
        x = start_state(self._plant.subject)
        if cfg.initial_angle_noise > 0:
            x[:n] += self.np_random.uniform(-cfg.initial_angle_noise, cfg.initial_angle_noise, n)
        if "state" in options:
            x = check_numbers(options["state"], "reset option 'state'", (1,))
            if x.shape != (2 * n,):
                raise ConfigError(f"reset option 'state' must be [q ({n}), qd ({n})], {2 * n} finite numbers, "
                                  f"got {options['state']!r}")
        return x, mu

    def _start(self, x0: tuple[np.ndarray, np.ndarray]) -> None:
        self._core.load(self._plant, *x0)

    def _check_action(self, action: Any) -> Any:
        from .base import check_action_array

        return check_action_array(action, self.n_act)

    def _step(self, action: np.ndarray) -> tuple:
        return self._transition(*self._core.step(action))

    def _observation(self) -> np.ndarray:
        return self._core.observation(self.config.observe == "full")

    def _info(self) -> dict[str, Any]:
        return {**self._core.info(), "subject": self._plant.subject.id}

    def render(self) -> np.ndarray | None:
        if not self._check_render():
            return None
        if self._display is None:
            self._display = MujocoTree(walker_tree(self._plant.subject, "floating"), timestep_s=self.config.dt)
            if self._renderer is not None:
                self._renderer.close()
            self._renderer = TreeRenderer(self._display.model, 320, 320)
        core = self._core
        assert core.sim is not None and self._renderer is not None
        q = np.concatenate([[core.stance_x, 0.0], core.sim.data.qpos])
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
    """Native vector env of :class:`WalkerEnv`: one :class:`WalkerCore` per sub-environment."""

    env_class = WalkerEnv

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(num_envs, backend, **kwargs)
        self.links = self.config.links
        self._cores = [WalkerCore(self.config) for _ in range(self.num_envs)]

    def _load(self, j: int, x0: tuple[np.ndarray, np.ndarray]) -> None:
        self._cores[j].load(self.template.plant, *x0)

    def _step_batch(self, actions: np.ndarray, pending: np.ndarray) -> tuple:
        n = self.num_envs
        reward, term, trunc = np.zeros(n), np.zeros(n, bool), np.zeros(n, bool)
        reason = np.full(n, "", dtype=object)
        for j in np.flatnonzero(~pending).tolist():
            reward[j], term[j], trunc[j], reason[j] = self._cores[j].step(actions[j])
        return reward, term, trunc, reason

    def _observation(self) -> np.ndarray:
        full = self.config.observe == "full"
        return np.stack([c.observation(full) for c in self._cores])

    def _info(self) -> dict[str, Any]:
        infos = [c.info() for c in self._cores]
        out = {k: np.array([i[k] for i in infos]) for k in infos[0]}
        out["subject"] = self._ids.copy()
        return out


class Walker5VectorEnv(WalkerVectorEnv):
    """Native vector env of :class:`Walker5Env`."""

    env_class = Walker5Env
