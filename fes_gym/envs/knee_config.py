"""Keyword arguments of the knee environments, parsed and validated once for single and vector envs."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..physiology import NUMPY
from ..plants.knee import DEFAULT_K_M, HALF_PI, THETA_EQ, KneePlant, make_knee_rhs
from ..subjects import Subject
from ..tasks import AddedLoad, Impulse, Task, make_task
from ..validation import check_bool, check_number
from ._checks import (
    check_env_kwargs,
    check_interval,
    check_rk4_step,
    check_timing_and_reward,
    resolve_subject,
    subjects_to_check,
)

REWARD_TERMS = ("tracking", "stimulation", "motor_power", "fatigue")
DEFAULT_REWARD_WEIGHTS = {"tracking": 1.0, "stimulation": 0.05, "motor_power": 0.002, "fatigue": 0.1}

# Stimulation pulse train of Table 2.1 and an assumed skin-electrode load, for FES power
# P = (f_s * w_p * I)^2 * R_s (shared/design.md, "Metrics the field reports").
# States of the RK4 stability check: knee angles across the safe range within the default one,
# 0-115 deg (the passive torque stiffens exponentially towards full flexion and into hyperextension,
# where the default range ends the episode), at rest and fully activated under full stimulation.
_STABILITY_ANGLES = 25
_CHECKED_KNEE_ANGLE = (0.0, math.radians(115.0))

STIM_FREQUENCY_HZ = 35.0
PULSE_WIDTH_S = 400e-6
ELECTRODE_RESISTANCE_OHM = 1000.0  # assumed


@dataclass
class KneeConfig:
    """Validated knee-environment settings (see the env docstrings for meanings)."""

    hybrid: bool
    subject: Any = None
    task: Any = None
    duration: float | None = None
    dt: float = 0.01
    substeps: int = 2
    observe: str = "measured"
    reward_weights: Mapping[str, float] = field(default_factory=dict)
    disturbance: Any = None
    added_load: Any = None
    fatigue: bool = True
    initial_fatigue: float = 1.0
    initial_angle_noise: float = 0.0
    safe_knee_angle: tuple[float, float] = (math.radians(-5.0), math.radians(115.0))
    i_max: float = 9.0
    K_m: float = DEFAULT_K_M
    motor_resistance: float = 1.0

    # Derived in __post_init__.
    task_obj: Task = field(init=False)
    weights: dict = field(init=False)
    sampler: Callable | None = field(init=False, default=None)
    fixed_subject: Subject | None = field(init=False, default=None)
    extra_disturbance: Callable[[float], float] | None = field(init=False, default=None)
    load: AddedLoad | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        if self.subject is None:
            self.subject = "kirsch2016/SCI" if self.hybrid else "kirsch2016/P1"
        if self.task is None:
            self.task = "ch6_step" if self.hybrid else "ch4_step"
        self.sampler, self.fixed_subject = resolve_subject(self.subject, "knee", "'kirsch2016/P1', 'kirsch2016/SCI'")
        self.duration, self.dt, self.substeps, self.weights = check_timing_and_reward(
            self.duration, self.dt, 0.1, self.substeps, self.observe, self.reward_weights, REWARD_TERMS,
            DEFAULT_REWARD_WEIGHTS)
        try:
            self.task_obj = make_task(self.task, self.duration)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc
        if self.task_obj.hybrid_only and not self.hybrid:
            raise ConfigError(f"task {self.task_obj.name!r} needs the knee motor: use fes_gym/KneeHybrid-v0")
        self.extra_disturbance = self._parse_disturbance(self.disturbance)
        self.load = self.task_obj.added_load
        if self.added_load is not None and not isinstance(self.added_load, AddedLoad):
            try:
                self.added_load = AddedLoad(**self.added_load)
            except (TypeError, ValueError) as exc:
                raise ConfigError(f"added_load: must be {{mass (kg), distance (m)}} >= 0: {exc}") from exc
        if self.added_load is not None:
            self.load = self.added_load
        self.fatigue = check_bool(self.fatigue, "fatigue")
        self.initial_fatigue = check_number(self.initial_fatigue, "initial_fatigue", 0.0, 1.0, low_open=True)
        self.initial_angle_noise = check_number(self.initial_angle_noise, "initial_angle_noise", 0.0, 0.5, unit="rad")
        self.safe_knee_angle = check_interval(self.safe_knee_angle, "safe_knee_angle", "rad")
        self.i_max = check_number(self.i_max, "i_max", 0.0, low_open=True, unit="A")
        self.K_m = check_number(self.K_m, "K_m", 0.0, low_open=True, unit="N m/A")
        self.motor_resistance = check_number(self.motor_resistance, "motor_resistance", 0.0, unit="ohm")
        for subject in subjects_to_check(self.fixed_subject, self.sampler, "knee"):
            self.check_integration(self.plant_for(subject))

    @staticmethod
    def _parse_disturbance(spec: Any) -> Callable[[float], float] | None:
        if spec is None:
            return None
        if callable(spec):
            return spec
        if isinstance(spec, (list, tuple)):
            try:
                impulses = tuple(i if isinstance(i, Impulse) else Impulse(**i) for i in spec)
            except TypeError as exc:
                raise ConfigError(f"disturbance: each impulse is {{time, torque, duration}}: {exc}") from exc
            return lambda t: sum(imp(t) for imp in impulses)
        raise ConfigError("disturbance must be None, a list of impulses {time, torque, duration} "
                          f"or a function t -> torque (N m), got {type(spec).__name__}")

    @classmethod
    def from_kwargs(cls, hybrid: bool, kwargs: Mapping[str, Any]) -> KneeConfig:
        allowed = [f.name for f in fields(cls) if f.init and f.name != "hybrid"]
        if not hybrid:
            allowed = [a for a in allowed if a not in ("i_max", "K_m", "motor_resistance")]
        check_env_kwargs(kwargs, allowed, f"knee {'hybrid' if hybrid else 'FES'}", ("render_mode",))
        return cls(hybrid=hybrid, **kwargs)

    # --- per-episode pieces ----------------------------------------------------------------
    def plant_for(self, subject: Subject) -> KneePlant:
        """The simulated plant for ``subject``, including any added load."""
        if self.load is not None and self.load.mass > 0:
            subject = subject_with_load(subject, self.load)
        return KneePlant(subject, K_m=self.K_m, fatigue=self.fatigue)

    def check_integration(self, plant: KneePlant) -> None:
        """Refuse ``dt``/``substeps`` whose RK4 step is unstable for this subject (see
        :mod:`fes_gym.plants.stability`): at knee angles across ``safe_knee_angle`` within 0-115 deg,
        at rest (``u = a = 0``) and under full stimulation (``u = a = 1``), ``mu = 1``."""
        lo = max(self.safe_knee_angle[0], _CHECKED_KNEE_ANGLE[0])
        hi = min(self.safe_knee_angle[1], _CHECKED_KNEE_ANGLE[1])
        phi = np.tile(np.linspace(lo, max(lo, hi), _STABILITY_ANGLES), 2)
        on = np.repeat([0.0, 1.0], _STABILITY_ANGLES)
        zero = np.zeros_like(phi)
        X = np.array([HALF_PI - plant.p[THETA_EQ] - phi, zero, on, zero + 1.0])
        U = np.array([on, zero])
        rhs = make_knee_rhs(NUMPY, plant.form)
        p = plant.p

        def rates(X: np.ndarray, U: np.ndarray) -> np.ndarray:
            return np.array(rhs(X[0], X[1], X[2], X[3], U[0], U[1], 0.0, p))

        def describe(k: int) -> str:
            return f"knee angle {math.degrees(phi[k]):.1f} deg, stimulation {on[k]:g}"

        assert isinstance(plant.subject, Subject)  # the plant loaded it
        check_rk4_step(rates, X, U, self.dt, self.substeps, plant.subject.id, describe)

    def time_grid(self) -> np.ndarray:
        n = int(round(self.task_obj.duration / self.dt))
        return np.arange(n + 1) * self.dt

    def disturbance_grid(self, times: np.ndarray) -> np.ndarray:
        tau = np.array([self.task_obj.disturbance(t) for t in times], dtype=float)
        if self.extra_disturbance is not None:
            try:
                tau = tau + np.array([float(self.extra_disturbance(t)) for t in times])
            except (TypeError, ValueError) as exc:
                raise ConfigError(f"disturbance: the function must return a torque (N m): {exc}") from exc
        bad = np.flatnonzero(~np.isfinite(tau))
        if bad.size:
            raise ConfigError(f"disturbance: the torque must be finite (N m), got {tau[bad[0]]!r} at t = "
                              f"{times[bad[0]]:g} s")
        return tau


def subject_with_load(subject: Subject, load: AddedLoad, g: float = 9.81) -> Subject:
    """``subject`` with a point mass on the shank: ``J += m d^2``, ``m g l_c += m g d``."""
    J = 1.0 / subject["alpha"]
    mgl = subject["beta"] * J
    J2 = J + load.mass * load.distance ** 2
    return subject.with_values(id=f"{subject.id}+{load.mass:g}kg",
                               alpha=1.0 / J2, beta=(mgl + load.mass * g * load.distance) / J2)
