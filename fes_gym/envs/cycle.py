"""FES-cycling environments: ``fes_gym/Cycle-v0`` (coupled crank) and ``fes_gym/SplitCrankCycle-v0``.

Both envs and the native vector env (:mod:`fes_gym.envs.cycle_vector`) run one shared batch core,
:class:`~fes_gym.envs.cycle_batch.CycleBatch` (re-exported here), that holds ``N`` cycles as
columns; the single env is ``N = 1``, so it computes bit for bit what a sub-environment computes.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from ..errors import ConfigError
from ..plants.cycle import MUSCLES, CyclePlant
from ..subjects import Subject
from ..validation import check_bool
from .actuators import Actuator, EnvDescription
from .base import PlantEnv, check_action_array
from .cycle_batch import CycleBatch, cycle_observation_space, observation_names
from .cycle_config import CycleConfig

__all__ = ["CycleBatch", "CycleEnv", "SplitCrankCycleEnv", "observation_names"]


class CycleEnv(PlantEnv):
    """Motorized recumbent FES tricycle: six stimulated muscle groups and a crank motor.

    The plant is :class:`fes_gym.plants.cycle.CyclePlant` (seed 001, Cousin 2019, ch. 2, eq. 2-1,
    in the form of ``shared/spec/cycle.md``): the rider's legs on a coupled crank
    (``fes_gym/Cycle-v0``, ch. 3, 4, 6) or on two independent cranks with a motor and a power meter
    each (``fes_gym/SplitCrankCycle-v0``, ch. 5, seed 001 line 279). Muscle order ``RQ, RH, RG, LQ,
    LH, LG``. Crank angle ``q = 0`` with the right crank arm up, growing with forward pedalling; the
    left arm of the coupled crank is at ``q + pi``; each split crank has its own angle (in phase:
    ``q_L = q_R + pi``).

    ## Action Space
    ``Box(-1, 1, (7,))`` (coupled) or ``Box(-1, 1, (8,))`` (split), published as
    ``env.unwrapped.actuators``:

    | index | actuator | physical range | map |
    |---|---|---|---|
    | 0-5 | pulse width of RQ, RH, RG, LQ, LH, LG | [0, pw_max_m] us | ``pw = (a + 1) / 2 * pw_max_m`` |
    | 6 | motor current (split: right motor) | [-i_max, i_max] A | ``i = a * i_max`` (crank torque ``b_e i``) |
    | 7 | split only: left motor current | [-i_max, i_max] A | ``i = a * i_max`` |

    The commanded pulse width passes the stimulation regions (seed 001 eqs. 2-4, 2-7): the
    stimulator emits ``sigma_m(q_stim) pw_m`` with ``q_stim = q + t_lead q_dot`` (line 760) evaluated
    at the state in which the action is taken (the ``stimulation_region`` of the preceding info),
    and nothing before the task's ``fes_start`` (motor-only ramp). The emitted pulse width then
    reaches the muscle after the electromechanical delay ``t_emd`` of the subject (rounded to whole
    control periods; spec sec. 7). The info reports both: ``pulse_width_commanded_us`` and
    ``pulse_width_delivered_us`` (0 where the gate is shut). During a task's spin-up (see Starting
    State) the spin-up controller's current is added to the motor command and the sum is limited to
    ``[-i_max, i_max]``; that is the only clipping. Actions that are NaN, infinite, of the wrong
    shape or outside [-1, 1] raise ``ValueError``.

    ## Observation Space
    ``Box`` of float32, ``"measured"`` mode (what the trike senses or the controller knows):

    | entries | coupled | split | unit |
    |---|---|---|---|
    | crank | cos q, sin q, q_dot, cadence reference, power-meter torque | per side R then L: cos q_s, sin q_s, q_dot_s, power-meter torque_s; then the cadence reference | 1, rad/s, N m |
    | stimulation | 6 pulse widths emitted over the last step / pw_max_m | same | 1 |
    | motor | motor current of the last step / i_max (the command, plus the assist during a spin-up) | motor_R, motor_L | 1 |
    | target | ``cycle_power``: rider power target (W); admittance tasks: desired interaction torque (N m) | same | |
    | spin-up | tasks with ``spin_up`` only (``split_admittance``): 1 while the spin-up assists the next step, else 0 | same | 1 |

    ``observe="full"`` appends the hidden muscle states: 6 activations, then 6 fatigue states.
    ``env.unwrapped.observation_names`` names every entry. Cadences are bounded by 30 rad/s and
    power-meter torques by 500 N m (observations are clipped to the bounds).

    ## Rewards
    ``r = -(w_cadence e^2 + w_stimulation mean_m (pw_m / pw_max_m)^2 + w_motor_power sum_s max(P_s, 0)
    + w_fatigue mean_m (1 - mu_m) + w_rider_power (P_rider - P_d)^2 + w_interaction_torque (tau_pm -
    tau_d)^2)`` per step, with ``e = q_dot_d - q_dot`` (rad/s; split: mean of both sides' squares),
    ``pw_m`` the emitted pulse widths, ``P_s = R i_s^2 + b_e i_s q_dot_s`` the motor's electrical
    input power (W) and ``1 - mu_m`` the lost force capacity. The last two terms count only for tasks
    with that target and only from ``fes_start`` (split: mean of both sides' squared torque errors).
    Defaults ``reward_weights = {"cadence": 1.0, "stimulation": 0.05, "motor_power": 0.002,
    "fatigue": 0.1, "rider_power": 0.001, "interaction_torque": 0.01}``: 1 (rad/s)^2 (9.5 RPM rms) of
    cadence error costs as much as 500 W of motor power.

    ## Starting State
    At rest (``q_dot = 0``, ``a = 0``) at ``initial_crank_angle`` (rad, default 0) plus a uniform
    offset in ``[-initial_angle_noise, initial_angle_noise]`` drawn from the env's ``np_random``
    (split: the left crank half a turn ahead), ``mu = initial_fatigue``. ``reset(options=...)``
    accepts ``subject`` (id, path, mapping, Subject), ``fatigue`` (initial mu, one value or six)
    and ``state`` (a full plant state, ``CyclePlant.state_names``).

    Spin-up: on tasks with ``spin_up`` (default on ``split_admittance``, hence on
    ``SplitCrankCycle-v0``; off on the coupled tasks) the trike's motor controller assists the
    motor-only phase before ``fes_start``: each motor receives the policy's current plus
    ``K_q (q_d + q_s(0) - q_s) + K_v (q_d' - q_dot_s)`` (:mod:`fes_gym.tasks.cycle`,
    ``SPIN_UP_GAINS``), limited to ``i_max``, so the cranks follow the cadence ramp half a turn apart
    whatever the policy does, and an untrained policy starts its own control at the nominal cadence.
    The assist is a motor current like the policy's: it shows in ``motor_current*``, costs motor
    power in the reward, and is reported as ``spin_up_current*``; ``spin_up`` (info and observation)
    says when it acts. From ``fes_start`` on the motors carry only the policy's current: on the split
    crank each motor holds one unbalanced leg, whose gravity (up to 12.9 N m, spec sec. 5) stops a
    crank left without current even from 50 RPM and turns it backwards.

    ## Episode End
    | condition | signal |
    |---|---|
    | a cadence leaves ``safe_cadence_rpm`` (default -20 to 100 RPM: running backwards faster than 20 RPM or forwards faster than 100 RPM), or the state is not finite | ``terminated``, ``info["termination_reason"]`` |
    | the task duration elapses | ``truncated`` |

    After ``terminated`` or ``truncated`` the episode is over: ``step`` raises
    ``gymnasium.error.ResetNeeded`` until ``reset`` (the vector envs reset that sub-env on its next
    step instead, ``NEXT_STEP`` autoreset). ``env.unwrapped.max_episode_steps`` is the episode's
    length in steps, ``round(duration / dt)``; the registered ``spec.max_episode_steps`` is ``None``
    because the length follows ``duration``, and a ``TimeLimit`` fixed at registration would not.

    ## Arguments
    | name | default | meaning |
    |---|---|---|
    | ``subject`` | ``"cousin2019/AB"`` | rider (id, path, mapping, Subject) or a callable ``rng -> Subject`` for per-episode riders |
    | ``task`` | ``"cycle_cadence"`` (split: ``"split_admittance"``) | name in :data:`fes_gym.tasks.CYCLE_TASKS`, a CycleTask or a mapping |
    | ``duration`` | task's | episode length (s) |
    | ``dt``, ``substeps`` | 0.002 s, 2 | control period (500 Hz, seed 001 line 277), RK4 substeps |
    | ``observe`` | ``"measured"`` | or ``"full"`` |
    | ``reward_weights`` | see Rewards | |
    | ``pw_max`` | 500 us | per-muscle pulse-width limit (one value or six; comfort saturations) |
    | ``i_max``, ``motor_resistance`` | 10 A (split crank 20 A), 0.3 ohm | motor current limit (per motor; one unbalanced leg needs up to 12.9 N m, beyond 10 A x b_e), armature resistance (assumed) |
    | ``stimulation_regions`` | True | False passes the commanded pulse width at every crank angle |
    | ``t_lead``, ``region_fraction`` | 0.1 s, 0.6 | region lead and ``eps_m / max T_m`` (spec sec. 8) |
    | ``fatigue``, ``initial_fatigue`` | True, 1.0 | integrate mu; its initial value(s) |
    | ``initial_crank_angle``, ``initial_angle_noise`` | 0, 0 rad | starting angle and its random spread |
    | ``disturbance`` | None | constant torque (N m) or ``t -> N m`` (split: ``-> (tau_R, tau_L)``) on the cycle |
    | ``disturbance_noise`` | 0 N m | rms of white torque noise per control step (spec sec. 9), from ``np_random`` |
    | ``safe_cadence_rpm`` | (-20, 100) | termination bounds (RPM) |
    | ``render_mode`` | None | ``"rgb_array"`` |
    | ``backend`` | ``"numba"`` where it imports | or ``"numpy"`` |
    | ``split`` | set by the registry | False for ``Cycle-v0``, True for ``SplitCrankCycle-v0`` |

    Unknown names raise :class:`~fes_gym.errors.ConfigError` with the allowed list.

    ## Info
    Every ``reset``/``step`` returns, in SI units (angles in rad, unwrapped): ``time``,
    ``crank_angle``, ``cadence``, ``cadence_rpm``, ``cadence_reference``, ``cadence_reference_dot``,
    ``cadence_error_rpm`` (reference - cadence), ``crank_angle_reference`` (integral of the cadence
    reference), ``pulse_width_commanded_us`` (6, us, the policy's command of the last step),
    ``pulse_width_delivered_us`` (6, us, what the stimulator emitted over the last step:
    ``sigma_m(q_stim) pw_m`` after the regions and ``fes_start``, before the delay; 0 where the gate
    was shut), ``pulse_width`` and ``pulse_width_commanded`` (the same two under their first
    names), ``pulse_width_muscle`` (6, us, what reached the muscles over the last step, after the
    delay), ``stimulation_region`` (6 bool, ``sigma_m(q_stim)`` at the current state: the gate of
    the next action), ``fes_enabled`` (stimulation allowed for the next action), ``spin_up`` (the
    spin-up assists the next action), ``activation`` (6), ``fatigue`` (6), ``rider_power_W`` (power-meter torque times
    cadence), ``rider_power_reference_W`` (W, only for tasks with a power target: ``cycle_power``),
    ``interaction_torque_reference`` (N m, only for the admittance tasks), ``spin_up_current``
    (split ``spin_up_current_R/_L``; A, the assist added to the command over the last step, before
    the ``i_max`` limit; 0 from ``fes_start``; only for tasks with ``spin_up``), ``motor_power_W`` (electrical, all motors), ``fes_power_W``
    (``sum_m (f_s pw_m I_m)^2 R_s`` with 60 Hz, 90/80/70 mA, 1 kohm assumed),
    ``disturbance_torque``, ``subject``. Coupled: ``rider_torque`` (power-meter torque, N m),
    ``motor_current`` (A), ``motor_torque`` (N m). Split: ``rider_torque_R/_L``,
    ``motor_current_R/_L``, ``motor_torque_R/_L``, ``rider_power_R_W/_L_W``, ``crank_angle_R/_L``,
    ``cadence_R/_L``, ``phase_difference`` (``q_L - q_R``, pi in phase), ``disturbance_torque`` as
    ``[R, L]``; there ``crank_angle`` is the mean phase ``(q_R + q_L - pi) / 2`` and ``cadence`` the
    mean cadence. The power-meter torque is the plant's ``power_meter`` at the new state with the
    inputs of the step. On termination ``termination_reason`` says why.

    ## Version History
    * v0: initial release. Revised within v0 (before any release): stepping after termination
      raises ``ResetNeeded`` (it was allowed); ``dt``/``substeps`` beyond the rider's RK4 stability
      limit (checked over a crank revolution at rest and at the high end of ``safe_cadence_rpm``,
      muscles at rest and fully stimulated, :mod:`fes_gym.plants.stability`) and implausible rider
      values are refused at construction; ``split_admittance`` (the default task of
      ``SplitCrankCycle-v0``) gained the motor-assisted spin-up (before it, zero or random actions
      ended an episode after about 40 steps); info gained ``pulse_width_commanded_us``,
      ``pulse_width_delivered_us`` and ``spin_up``.
    """

    plant_name = "cycle"
    split = False

    def __init__(self, split: bool = False, render_mode: str | None = None, backend: str | None = None,
                 **kwargs: Any) -> None:
        self.split = check_bool(split, "split")
        self._init_template(render_mode, backend, {"split": self.split})
        self.config = cfg = CycleConfig.from_kwargs(self.split, kwargs)
        self._set_render_fps(cfg.dt)
        self.actuators = self._make_actuators(cfg)
        self.n_act = len(self.actuators)
        self.observation_names = observation_names(cfg)
        self.action_space = spaces.Box(-1.0, 1.0, (self.n_act,), dtype=np.float32)
        self.observation_space = cycle_observation_space(self.observation_names)
        self._times = cfg.time_grid()
        self._core = CycleBatch(cfg, 1, self.backend, self._times, self.observation_names)
        self._range_in_kernel = self.backend == "numba"  # the fused step checks the action's range
        self._action_shape = (self.n_act,)
        # the disturbance of each step as the core's (n_s, 1) column, where no noise is drawn
        self._tau_columns = (None if cfg.disturbance_noise > 0
                             else np.ascontiguousarray(self._core.tau_grid[:, :, None]))

    @staticmethod
    def _make_actuators(cfg: CycleConfig) -> tuple[Actuator, ...]:
        acts = tuple(Actuator(f"pw_{m}", "stimulation", "us", 0.0, float(pw)) for m, pw in zip(MUSCLES, cfg.pw_max_us))
        motors = ("motor_R", "motor_L") if cfg.split else ("motor",)
        assert cfg.i_max is not None  # resolved by CycleConfig.__post_init__
        return acts + tuple(Actuator(name, "motor", "A", -cfg.i_max, cfg.i_max) for name in motors)

    @property
    def core(self) -> CycleBatch:
        """The batch core of one column that this env steps."""
        return self._core

    @property
    def description(self) -> EnvDescription:
        """What a policy may know before acting (see :mod:`baselines.base`); ``K_m`` is ``b_e``."""
        subject = self.subject
        return EnvDescription(
            env_id=self.env_id, dt=self.config.dt, actuators=self.actuators,
            observation_names=self.observation_names, observe=self.config.observe,
            subject=subject, task=self.config.task_obj,
            K_m=float(subject["b_e"]) if subject is not None else None,
        )

    @property
    def plant(self) -> CyclePlant:
        """The simulated plant of the current episode."""
        return super().plant

    # --- template hooks ----------------------------------------------------------------------
    def _use_subject(self, subject: Subject) -> None:
        self._plant = self.config.plant_for(subject)
        self._delay_steps = int(round(self._plant.emd / self.config.dt))

    def _initial_state(self, options: dict) -> np.ndarray:
        """The starting state of an episode (draws from ``np_random``)."""
        cfg = self.config
        mu0 = cfg.mu0 if "fatigue" not in options else CycleConfig.parse_fatigue(options["fatigue"], "reset option 'fatigue'")
        q0 = float(cfg.initial_crank_angle)
        if cfg.initial_angle_noise > 0:
            q0 += float(self.np_random.uniform(-cfg.initial_angle_noise, cfg.initial_angle_noise))
        x = self._plant.initial_state(q0)
        x[self._plant.mu0:] = mu0
        if "state" in options:
            x = np.asarray(options["state"], dtype=float)
            lo, hi = cfg.safe_cadence
            a0, mu = self._plant.a0, self._plant.mu0
            qd = x[[1, 3]] if self.split and x.shape == (16,) else x[1:2]
            if (x.shape != (self._plant.n_x,) or not np.all(np.isfinite(x)) or not np.all((qd >= lo) & (qd <= hi))
                    or not np.all((x[a0:mu] >= 0) & (x[a0:mu] <= 1)) or not np.all((x[mu:] > 0) & (x[mu:] <= 1))):
                raise ConfigError(f"reset option 'state' must be {self._plant.n_x} finite values "
                                  f"{list(self._plant.state_names)} with cadences in safe_cadence_rpm "
                                  f"{cfg.safe_cadence_rpm}, activations in [0, 1] and fatigue in (0, 1]")
            x = x.copy()
        return x

    def disturbance(self, k: int) -> np.ndarray:
        """Disturbance torques ``(n_s,)`` of step ``k`` (grid plus noise from ``np_random``)."""
        tau = self._core.tau_grid[k]
        if self.config.disturbance_noise > 0:
            tau = tau + self.config.disturbance_noise * self.np_random.standard_normal(tau.shape)
        return tau

    def _start(self, x0: np.ndarray) -> None:
        self._core.set_column(0, self._plant.p, x0, self._delay_steps)

    def _check_action(self, action: Any) -> np.ndarray:
        """The action as the core's batch of one: float64 ``(1, n_act)``, or on numba a C-contiguous
        float32 ``(n_act,)`` array as it is; there the compiled step checks the range (raising the same
        ``ValueError``). Two array types only, so numba compiles the step twice at most."""
        if (self._range_in_kernel and type(action) is np.ndarray and action.shape == self._action_shape
                and action.flags.c_contiguous):
            char = action.dtype.char
            if char == "f":
                return action
            if char == "d":
                return action.reshape(1, self.n_act)
        return np.ascontiguousarray(check_action_array(action, self.n_act)).reshape(1, self.n_act)

    def _step(self, action: np.ndarray):
        core = self._core
        k = core.k.item(0)
        tau = self._tau_columns[k] if self._tau_columns is not None else self.disturbance(k)[:, None]
        reward, bad = core.advance_one(action, tau)
        info = self._info()
        if bad:
            info["termination_reason"] = core.terminations()[1][0]
        return core.observation_one(), reward, bad, k + 1 >= core.n_steps, info

    def _observation(self) -> np.ndarray:
        return self._core.observation_one()

    def _info(self) -> dict[str, Any]:
        out = self._core.column_info(0)
        assert self._plant_subject is not None  # set by reset before any info
        out["subject"] = self._plant_subject.id
        return out

    def render(self) -> np.ndarray | None:
        if not self._check_render():
            return None
        from .rendering import render_cycle

        core, v = self._core, self._plant.subject
        X = core.X[:, 0]
        angles = (X[0], X[2]) if self.split else (X[0], X[0] + math.pi)
        centre = (v["x_c"], v["y_c"])
        knees, pedals = np.zeros((2, 2)), np.zeros((2, 2))
        for side, th in enumerate(angles):
            phi_t = float(self._plant.leg_kinematics(th)["hip_flexion"]) - v["psi"]  # thigh angle from +x
            knees[side] = v["l_t"] * math.cos(phi_t), v["l_t"] * math.sin(phi_t)
            pedals[side] = centre[0] + v["l_c"] * math.sin(th), centre[1] + v["l_c"] * math.cos(th)
        return render_cycle(
            hip_to_knee=knees, hip_to_pedal=pedals, crank_centre=centre, trunk_angle=v["psi"],
            stimulation=core.applied[:, 0] / self.config.pw_max_us, fatigue=X[core.a0 + 6:],
            motor_currents=core.I[:, 0], i_max=self.config.i_max, time=float(core.times[core.k[0]]),
        )


class SplitCrankCycleEnv(CycleEnv):
    """``CycleEnv(split=True)``: the class behind ``fes_gym/SplitCrankCycle-v0`` under its old name."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(split=True, **kwargs)
