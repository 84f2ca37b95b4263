"""Environments of the example elbow: ``fes_gym/ExampleElbow-v0`` (registered by ``record.py``).

The single env is the batch of one: :class:`ElbowBatch` holds ``N`` elbows as columns and computes
the step, reward, termination, observation and info once, for the single env (``N = 1``) and the
native vector env alike, over the template bases of :mod:`fes_gym.envs.base`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from gymnasium import spaces

from fes_gym.envs._checks import check_env_kwargs, check_interval, check_timing_and_reward, resolve_subject
from fes_gym.envs.actuators import Actuator, EnvDescription
from fes_gym.envs.base import PlantEnv, PlantVectorEnv
from fes_gym.errors import ConfigError
from fes_gym.subjects import Subject
from fes_gym.validation import check_bool, check_number

from .plant import NAMES, ElbowPlant, elbow_step
from .tasks import ElbowTask, make_task

DEMO_SUBJECT = "example/elbow-demo"  # in subjects/, the record's subject_data
REWARD_TERMS = ("tracking", "stimulation", "motor_power", "fatigue")
DEFAULT_REWARD_WEIGHTS = {"tracking": 1.0, "stimulation": 0.05, "motor_power": 0.002, "fatigue": 0.1}
OBSERVATIONS = ("theta", "omega", "reference", "last_stimulation", "last_motor")
MAX_OMEGA = 50.0  # rad/s: observation bound; faster motion terminates


@dataclass
class ElbowConfig:
    """Validated env settings."""

    subject: Any = DEMO_SUBJECT
    task: Any = "elbow_hold"
    duration: float | None = None
    dt: float = 0.01
    substeps: int = 2
    observe: str = "measured"
    reward_weights: Mapping[str, float] = field(default_factory=dict)
    disturbance: Callable[[float], float] | None = None  # external elbow torque t -> N m
    fatigue: bool = True
    initial_fatigue: float = 1.0
    initial_angle_noise: float = 0.0
    safe_angle: tuple[float, float] = (math.radians(-10.0), math.radians(150.0))
    i_max: float = 5.0
    K_m: float = 2.0
    motor_resistance: float = 1.0

    task_obj: ElbowTask = field(init=False)
    weights: dict = field(init=False)
    sampler: Any = field(init=False, default=None)
    fixed_subject: Subject | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        self.sampler, self.fixed_subject = resolve_subject(self.subject, "elbow")
        self.duration, self.dt, self.substeps, self.weights = check_timing_and_reward(
            self.duration, self.dt, 0.05, self.substeps, self.observe, self.reward_weights, REWARD_TERMS,
            DEFAULT_REWARD_WEIGHTS)
        try:
            self.task_obj = make_task(self.task, self.duration)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc
        if self.disturbance is not None and not callable(self.disturbance):
            raise ConfigError(f"disturbance must be None or a function t -> torque (N m), got {self.disturbance!r}")
        self.fatigue = check_bool(self.fatigue, "fatigue")
        self.initial_fatigue = check_number(self.initial_fatigue, "initial_fatigue", 0.0, 1.0, low_open=True)
        self.initial_angle_noise = check_number(self.initial_angle_noise, "initial_angle_noise", 0.0, 0.5, unit="rad")
        self.safe_angle = check_interval(self.safe_angle, "safe_angle", "rad")
        self.i_max = check_number(self.i_max, "i_max", 0.0, low_open=True, unit="A")
        self.K_m = check_number(self.K_m, "K_m", 0.0, low_open=True, unit="N m/A")
        self.motor_resistance = check_number(self.motor_resistance, "motor_resistance", 0.0, unit="ohm")

    @classmethod
    def from_kwargs(cls, kwargs: Mapping[str, Any]) -> ElbowConfig:
        check_env_kwargs(kwargs, [f.name for f in fields(cls) if f.init], "elbow")
        return cls(**kwargs)

    def time_grid(self) -> np.ndarray:
        return np.arange(int(round(self.task_obj.duration / self.dt)) + 1) * self.dt

    def disturbance_grid(self, times: np.ndarray) -> np.ndarray:
        """External torque per step (held over the step that starts at each time), N m."""
        if self.disturbance is None:
            return np.zeros(len(times))
        tau = np.array([float(self.disturbance(t)) for t in times])
        if not np.all(np.isfinite(tau)):
            raise ConfigError("disturbance: the function must return a finite torque (N m)")
        return tau


class ElbowBatch:
    """``N`` elbows as columns: state ``X (4, N)``, parameters ``P (10, N)``, step index ``k``."""

    def __init__(self, cfg: ElbowConfig, n: int) -> None:
        self.cfg, self.n = cfg, n
        self.times = cfg.time_grid()
        self.tau_d = cfg.disturbance_grid(self.times)
        self.X, self.P = np.zeros((4, n)), np.zeros((len(NAMES), n))
        self.ref, self.k = np.zeros((len(self.times), n)), np.zeros(n, dtype=np.int64)
        self.last = np.zeros((2, n))  # last normalized action, for the observation
        self.u, self.i = np.zeros(n), np.zeros(n)  # applied over the last step
        self.ids = np.full(n, "", dtype=object)

    def load(self, j: int, plant: ElbowPlant, x0: np.ndarray) -> None:
        self.P[:, j] = plant.p
        self.ref[:, j] = self.cfg.task_obj.reference(self.times, plant.rest_angle())
        self.X[:, j], self.k[j], self.ids[j] = x0, 0, plant.subject.id
        self.last[:, j], self.u[j], self.i[j] = (-1.0, 0.0), 0.0, 0.0

    def step(self, A: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Advance the ``active`` columns by one control step; ``(reward, terminated, truncated, reason)``."""
        cfg = self.cfg
        u, i = 0.5 * (A[:, 0] + 1.0), A[:, 1] * cfg.i_max
        X = np.array(elbow_step(tuple(self.X), u, i, self.tau_d[self.k], self.P, cfg.K_m, cfg.fatigue, cfg.dt / cfg.substeps,
                                cfg.substeps))
        self.X = np.where(active, X, self.X)
        self.k = np.where(active, self.k + 1, self.k)
        self.last = np.where(active, A.T, self.last)
        self.u, self.i = np.where(active, u, self.u), np.where(active, i, self.i)
        th, om, _, mu = self.X
        e = self.reference() - th
        w = cfg.weights
        reward = -(w["tracking"] * e * e + w["stimulation"] * self.u ** 2
                   + w["motor_power"] * np.maximum(self.motor_power(), 0.0) + w["fatigue"] * (1.0 - mu))
        lo, hi = cfg.safe_angle
        out = ~((th >= lo) & (th <= hi))
        fast = ~(np.abs(om) <= MAX_OMEGA)
        reason = np.where(out, "elbow angle left safe_angle", np.where(fast, f"|omega| beyond {MAX_OMEGA} rad/s", ""))
        return reward, out | fast, self.k >= len(self.times) - 1, reason.astype(object)

    def reference(self) -> np.ndarray:
        return self.ref[self.k, np.arange(self.n)]

    def motor_power(self) -> np.ndarray:
        return (self.cfg.motor_resistance * self.i + self.cfg.K_m * self.X[1]) * self.i

    def observation(self) -> np.ndarray:
        th, om, a, mu = self.X
        cols = [th, om, self.reference(), 0.5 * (self.last[0] + 1.0), self.last[1]]
        if self.cfg.observe == "full":
            cols += [a, mu]
        return np.clip(np.stack(cols, axis=1), -MAX_OMEGA, MAX_OMEGA).astype(np.float32)

    def info(self) -> dict[str, np.ndarray]:
        th, om, a, mu = self.X
        g_m = self.P[NAMES.index("g_m")]
        return {"time": self.times[self.k], "angle": th.copy(), "angular_velocity": om.copy(),
                "reference": self.reference(), "error": self.reference() - th, "stimulation": self.u.copy(),
                "activation": a.copy(), "fatigue": mu.copy(), "fes_torque": g_m * a * mu,
                "motor_current": self.i.copy(), "motor_torque": self.cfg.K_m * self.i,
                "motor_power_W": self.motor_power(), "subject": self.ids.copy()}


class ElbowEnv(PlantEnv):
    """Example elbow: one stimulated flexor and a motor (an illustration of the scaffold).

    ## Action Space
    ``Box(-1, 1, (2,))``: [stimulation (recruited fraction ``(a + 1) / 2``), motor current ``a i_max`` A].

    ## Observation Space
    ``[theta, omega, reference, last stimulation, last motor]`` (+ ``activation``, ``fatigue`` with
    ``observe="full"``), float32.

    ## Rewards
    ``-(w_tracking e^2 + w_stimulation u^2 + w_motor_power max(P_m, 0) + w_fatigue (1 - mu))``.

    ## Episode End
    Terminated when the angle leaves ``safe_angle`` or ``|omega| > 50`` rad/s; truncated when the
    task's duration elapses.

    ## Version History
    * v0: initial release.
    """

    plant_name = "elbow"

    def __init__(self, render_mode: str | None = None, backend: str | None = None, **kwargs: Any) -> None:
        self.config = ElbowConfig.from_kwargs(kwargs)
        self._init_template(render_mode, backend, {})
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.config.dt}
        cfg = self.config
        self.actuators = (Actuator("stimulation", "stimulation", "1", 0.0, 1.0),
                          Actuator("motor", "motor", "A", -cfg.i_max, cfg.i_max))
        self.n_act = 2
        self.observation_names = OBSERVATIONS + (("activation", "fatigue") if cfg.observe == "full" else ())
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        high = np.full(len(self.observation_names), MAX_OMEGA, dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self._core = ElbowBatch(cfg, 1)

    @property
    def description(self) -> EnvDescription:
        return EnvDescription(env_id=self.env_id, dt=self.config.dt, actuators=self.actuators,
                              observation_names=self.observation_names, observe=self.config.observe,
                              subject=self.subject, task=self.config.task_obj, K_m=self.config.K_m)

    def _use_subject(self, subject: Subject) -> None:
        self._plant = ElbowPlant(subject, K_m=self.config.K_m, fatigue=self.config.fatigue)

    def _initial_state(self, options: dict) -> np.ndarray:
        cfg = self.config
        mu0 = check_number(options.get("fatigue", cfg.initial_fatigue), "reset option 'fatigue'", 0.0, 1.0,
                           low_open=True)
        theta0 = self._plant.rest_angle()
        if cfg.initial_angle_noise > 0:
            theta0 += float(self.np_random.uniform(-cfg.initial_angle_noise, cfg.initial_angle_noise))
        x = np.array([theta0, 0.0, 0.0, mu0])
        if "state" in options:
            x = np.asarray(options["state"], dtype=float)
            if x.shape != (4,) or not np.all(np.isfinite(x)) or not (0 <= x[2] <= 1 and 0 < x[3] <= 1):
                raise ConfigError(f"reset option 'state' must be finite [theta, omega, a in [0, 1], mu in (0, 1]], "
                                  f"got {options['state']!r}")
        return x

    def _start(self, x0: np.ndarray) -> None:
        self._core.load(0, self._plant, x0)

    def _step(self, action: list[float]) -> tuple:
        reward, terminated, truncated, reason = self._core.step(np.array([action]), np.ones(1, dtype=bool))
        return self._transition(reward[0], terminated[0], truncated[0], reason[0])

    def _observation(self) -> np.ndarray:
        return self._core.observation()[0]

    def _info(self) -> dict[str, Any]:
        return {key: value[0].item() if isinstance(value[0], np.generic) else value[0]
                for key, value in self._core.info().items()}

    def render(self) -> np.ndarray | None:
        if not self._check_render():
            return None
        size, frame = 200, np.full((200, 200, 3), 255, dtype=np.uint8)
        theta = float(self._core.X[0, 0])
        for r in np.linspace(0.0, 0.45 * size, 200):  # the forearm from the elbow at the centre
            x, y = int(size / 2 + r * math.sin(theta)), int(size / 2 + r * math.cos(theta))
            frame[max(y - 2, 0):y + 3, max(x - 2, 0):x + 3] = (40, 90, 200)
        return frame


class ElbowVectorEnv(PlantVectorEnv):
    """Batched :class:`ElbowEnv` (the same :class:`ElbowBatch`, ``N`` columns)."""

    env_class = ElbowEnv

    def __init__(self, num_envs: int = 1, backend: str | None = None, **kwargs: Any) -> None:
        super().__init__(num_envs, backend, **kwargs)
        self._core = ElbowBatch(self.config, self.num_envs)

    def _load(self, j: int, x0: np.ndarray) -> None:
        self._core.load(j, self.template.plant, x0)

    def _step_batch(self, actions: np.ndarray, pending: np.ndarray) -> tuple:
        return self._core.step(actions, ~pending)

    def _observation(self) -> np.ndarray:
        return self._core.observation()

    def _info(self) -> dict[str, Any]:
        return self._core.info()
