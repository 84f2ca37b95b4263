"""Keyword arguments of the cycling environments, parsed and validated once for single and vector envs."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..plants.cycle import DEFAULT_REGION_FRACTION, DEFAULT_T_LEAD, MUSCLES, PI, PW_LIMIT, CyclePlant, cycle_model
from ..subjects import Subject
from ..tasks.cycle import CycleTask, make_cycle_task
from ..units import RAD_S_PER_RPM
from ..validation import check_bool, check_number
from ._checks import (
    check_env_kwargs,
    check_interval,
    check_rk4_step,
    check_timing_and_reward,
    resolve_subject,
    subjects_to_check,
)

REWARD_TERMS = ("cadence", "stimulation", "motor_power", "fatigue", "rider_power", "interaction_torque")
DEFAULT_REWARD_WEIGHTS = {"cadence": 1.0, "stimulation": 0.05, "motor_power": 0.002, "fatigue": 0.1,
                          "rider_power": 0.001, "interaction_torque": 0.01}

# Rehastim pulse train of seed 001 (lines 277-279): 60 Hz, amplitude fixed at 90 / 80 / 70 mA for
# quadriceps / hamstrings / gluteals (order MUSCLES), and an assumed skin-electrode load, for the
# FES power P = (f_s w_p I)^2 R_s of shared/design.md ("Metrics the field reports").
STIM_FREQUENCY_HZ = 60.0
STIM_AMPLITUDE_MA = np.array([90.0, 80.0, 70.0, 90.0, 80.0, 70.0])
ELECTRODE_RESISTANCE_OHM = 1000.0  # assumed, as for the knee env

# States of the RK4 stability check: crank angles over a revolution at rest and at the fastest
# safe cadence, muscles at rest without stimulation and fully activated at the pulse-width limit.
_STABILITY_ANGLES = 24

MAX_CADENCE = 30.0  # rad/s (286 RPM): observation bound of cadences and their reference
MAX_SAFE_CADENCE_RPM = 250.0  # safe_cadence_rpm must lie inside, so one step cannot pass MAX_CADENCE


@dataclass
class CycleConfig:
    """Validated cycling-environment settings (see the env docstring for meanings)."""

    split: bool
    subject: Any = "cousin2019/AB"
    task: Any = None
    duration: float | None = None
    dt: float = 0.002
    substeps: int = 2
    observe: str = "measured"
    reward_weights: Mapping[str, float] = field(default_factory=dict)
    pw_max: Any = PW_LIMIT
    i_max: float | None = None  # 10 A coupled, 20 A split (see __post_init__)
    motor_resistance: float = 0.3
    stimulation_regions: bool = True
    t_lead: float = DEFAULT_T_LEAD
    region_fraction: float = DEFAULT_REGION_FRACTION
    fatigue: bool = True
    initial_fatigue: Any = 1.0
    initial_crank_angle: float = 0.0
    initial_angle_noise: float = 0.0
    disturbance: Any = None
    disturbance_noise: float = 0.0
    safe_cadence_rpm: tuple[float, float] = (-20.0, 100.0)

    # Derived in __post_init__.
    task_obj: CycleTask = field(init=False)
    weights: dict = field(init=False)
    pw_max_us: np.ndarray = field(init=False)
    mu0: np.ndarray = field(init=False)
    safe_cadence: tuple[float, float] = field(init=False)
    sampler: Callable | None = field(init=False, default=None)
    fixed_subject: Subject | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        if self.task is None:
            self.task = "split_admittance" if self.split else "cycle_cadence"
        self.sampler, self.fixed_subject = resolve_subject(self.subject, "cycle", "'cousin2019/AB', 'cousin2019/SCI'")
        self.duration, self.dt, self.substeps, self.weights = check_timing_and_reward(
            self.duration, self.dt, 0.05, self.substeps, self.observe, self.reward_weights, REWARD_TERMS,
            DEFAULT_REWARD_WEIGHTS)
        try:
            self.task_obj = make_cycle_task(self.task, self.duration)
        except ValueError as exc:
            raise ConfigError(str(exc)) from exc
        if self.task_obj.split and not self.split:
            raise ConfigError(f"task {self.task_obj.name!r} needs the split crank: use fes_gym/SplitCrankCycle-v0")
        pw = np.broadcast_to(np.asarray(self.pw_max, dtype=float), (6,)) if np.ndim(self.pw_max) == 0 \
            else np.asarray(self.pw_max, dtype=float)
        if pw.shape != (6,) or not np.all((pw > 0) & (pw <= PW_LIMIT)):
            raise ConfigError(f"pw_max must be one value or 6 values (order {list(MUSCLES)}) in (0, {PW_LIMIT:g}] us, "
                              f"got {self.pw_max!r}")
        self.pw_max_us = pw.copy()
        if self.i_max is None:
            # Split crank: one unbalanced leg needs up to 12.9 N m against gravity (spec sec. 14),
            # more than 10 A x 0.93 N m/A; with 10 A both cranks stall at the bottom.
            self.i_max = 20.0 if self.split else 10.0
        self.i_max = check_number(self.i_max, "i_max", 0.0, 50.0, low_open=True, unit="A")
        self.motor_resistance = check_number(self.motor_resistance, "motor_resistance", 0.0, unit="ohm")
        self.stimulation_regions = check_bool(self.stimulation_regions, "stimulation_regions")
        self.fatigue = check_bool(self.fatigue, "fatigue")
        self.t_lead = check_number(self.t_lead, "t_lead", 0.0, 0.5, unit="s")
        self.region_fraction = check_number(self.region_fraction, "region_fraction", 0.0, 1.0, low_open=True)
        self.mu0 = self.parse_fatigue(self.initial_fatigue, "initial_fatigue")
        self.initial_crank_angle = check_number(self.initial_crank_angle, "initial_crank_angle", unit="rad")
        self.initial_angle_noise = check_number(self.initial_angle_noise, "initial_angle_noise", 0.0, math.pi,
                                                unit="rad")
        if not (self.disturbance is None or callable(self.disturbance)):
            try:
                self.disturbance = check_number(self.disturbance, "disturbance", unit="N m")
            except ConfigError as exc:
                raise ConfigError("disturbance must be None, a constant torque (N m) or a function t -> N m "
                                  f"(split: -> (tau_R, tau_L)), got {self.disturbance!r}") from exc
        self.disturbance_noise = check_number(self.disturbance_noise, "disturbance_noise", 0.0, 10.0, unit="N m")
        lo, hi = check_interval(self.safe_cadence_rpm, "safe_cadence_rpm", "RPM")
        if not (-MAX_SAFE_CADENCE_RPM <= lo < 0.0 < hi <= MAX_SAFE_CADENCE_RPM):
            raise ConfigError(f"safe_cadence_rpm must be (low, high) with -{MAX_SAFE_CADENCE_RPM:g} <= low < 0 < "
                              f"high <= {MAX_SAFE_CADENCE_RPM:g} RPM, got {self.safe_cadence_rpm!r}")
        self.safe_cadence = (lo * RAD_S_PER_RPM, hi * RAD_S_PER_RPM)
        for subject in subjects_to_check(self.fixed_subject, self.sampler, "cycle"):
            self.check_integration(self.plant_for(subject))

    @staticmethod
    def parse_fatigue(value: Any, where: str) -> np.ndarray:
        """Initial fatigue ``mu`` (one value or 6, each in (0, 1]) as 6 floats."""
        mu = np.asarray(value, dtype=float) if not isinstance(value, str) else np.array([np.nan])
        if mu.ndim == 0:
            mu = np.full(6, float(mu))
        if mu.shape != (6,) or not np.all((mu > 0.0) & (mu <= 1.0)):
            raise ConfigError(f"{where} must be one value or 6 values (order {list(MUSCLES)}) in (0, 1], got {value!r}")
        return mu

    @classmethod
    def from_kwargs(cls, split: bool, kwargs: Mapping[str, Any]) -> CycleConfig:
        allowed = [f.name for f in fields(cls) if f.init and f.name != "split"]
        check_env_kwargs(kwargs, allowed, f"{'split-crank ' if split else ''}cycle", ("render_mode",))
        return cls(split=split, **kwargs)

    # --- per-episode pieces ----------------------------------------------------------------
    def plant_for(self, subject: Subject) -> CyclePlant:
        """The simulated plant for ``subject`` with this env's lead, regions and fatigue switch."""
        return CyclePlant(subject, split=self.split, fatigue=self.fatigue, t_lead=float(self.t_lead),
                          region_fraction=float(self.region_fraction), pw_max=float(self.pw_max_us.max()))

    def check_integration(self, plant: CyclePlant) -> None:
        """Refuse ``dt``/``substeps`` whose RK4 step is unstable for this rider (see
        :mod:`fes_gym.plants.stability`): at crank angles over a revolution, at rest and at the high
        end of ``safe_cadence_rpm``, with the muscles at rest (no stimulation) and fully activated at
        ``pw_max``, ``mu = 1``."""
        n = _STABILITY_ANGLES
        q = np.tile(np.linspace(0.0, 2.0 * PI, n, endpoint=False), 4)
        qd = np.tile(np.repeat([0.0, self.safe_cadence[1]], n), 2)
        on = np.repeat([0.0, 1.0], 2 * n)
        X = np.repeat(plant.initial_state()[:, None], len(q), axis=1)
        X[0], X[1] = q, qd
        if self.split:
            X[2], X[3] = q + PI, qd
        X[plant.a0:plant.mu0] = on
        U = np.zeros((plant.n_u, len(q)))
        U[:6] = on * self.pw_max_us[:, None]
        rhs, p = cycle_model("numpy", self.split).rhs, plant.p

        def rates(X: np.ndarray, U: np.ndarray) -> np.ndarray:
            return np.array(rhs(X, U, (0.0, 0.0) if self.split else 0.0, p))

        def describe(k: int) -> str:
            return (f"crank angle {math.degrees(q[k]):.0f} deg, cadence {qd[k] / RAD_S_PER_RPM:.0f} RPM, "
                    f"{'full' if on[k] else 'no'} stimulation")

        assert isinstance(plant.subject, Subject)  # the plant loaded it
        check_rk4_step(rates, X, U, self.dt, self.substeps, plant.subject.id, describe)

    def time_grid(self) -> np.ndarray:
        n = int(round(self.task_obj.duration / self.dt))
        return np.arange(n + 1) * self.dt

    def disturbance_grid(self, times: np.ndarray) -> np.ndarray:
        """The deterministic disturbance per control step: ``(len(times),)``, split ``(len, 2)``."""
        shape = (len(times), 2) if self.split else (len(times),)
        spec = self.disturbance
        if spec is None:
            return np.zeros(shape)
        if not callable(spec):
            return np.full(shape, float(spec))
        try:
            tau = np.array([np.broadcast_to(np.asarray(spec(float(t)), dtype=float), shape[1:]) for t in times])
        except ValueError as exc:
            raise ConfigError(f"disturbance: the function must return a torque (N m)"
                              f"{' or (tau_R, tau_L)' if self.split else ''}: {exc}") from exc
        if not np.all(np.isfinite(tau)):
            raise ConfigError("disturbance: the function returned a non-finite torque")
        return tau
