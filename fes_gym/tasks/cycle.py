"""The FES-cycling tasks of seed 001 (Cousin 2019, ch. 3-6) and user cycling tasks.

A cycling task fixes a cadence reference (a smooth motor-only ramp from rest to the nominal
cadence, then constant), the time ``fes_start`` before which the env zeroes all stimulation (the
motor-only ramp of every protocol in ch. 3-6), and, per objective, a rider power target (ch. 3)
or a desired interaction torque with admittance parameters (ch. 4-6).

Admittance tasks (ch. 4 eqs. 4-1 to 4-4, ch. 5 eq. 5-6, ch. 6 eqs. 6-6/6-7): the env publishes
the desired interaction torque ``tau_d`` and the filter parameters ``M_d, B_d, K_d``
(:class:`Admittance`); the *controller* runs the admittance filter
``M_d q_a'' + B_d q_a' + K_d q_a = tau_int - tau_d`` on the measured power-meter torque
``tau_int`` and tracks ``q_a + q_d`` (eq. 4-3). The env's reward and info use the cadence
reference ``q_d'`` and, as the task's torque objective, the interaction-torque error
``tau_int - tau_d``; it does not integrate an admitted trajectory itself.

Motor-assisted spin-up (``spin_up``, ``split_admittance``): before ``fes_start`` the trike's own
motor controller adds ``i_s = K_q (q_d + q_s(0) - q_s) + K_v (q_d' - q_dot_s)`` amperes to each
crank's commanded motor current (:data:`SPIN_UP_GAINS`; ``q_s(0)`` the crank's angle at reset, so
the pedals keep their half turn), the sum limited to ``+-i_max``. It stands for the motor-only ramp
that every protocol of ch. 3-6 starts with (ch. 5 line 1403: "a smooth motor-only ramp to the
desired cadence"), run by the trike rather than left to the policy: on the split crank (ch. 5,
spec sec. 11) each motor carries one unbalanced leg, whose gravity (up to 12.9 N m, spec sec. 5)
turns a crank left without current backwards, from rest or from 50 RPM; the coupled crank's legs
balance each other (|G| <= 4.2 N m) and rest in place.

Values the text leaves open are marked *assumed* in each task's ``notes``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..errors import ConfigError
from ..units import RAD_S_PER_RPM
from ..validation import check_bool, check_number, check_window

# Spin-up controller gains (K_q in A/rad, K_v in A s/rad), assumed: with b_e = 0.93 N m/A and one
# leg on a 0.2 kg m^2 crank (spec sec. 11, 13) the loop is overdamped (natural frequency ~17 rad/s,
# damping ~1.8), 500 Hz sampling keeps K_v b_e dt / M below 0.2, and peak leg gravity bends the
# crank only ~8 deg off its reference.
SPIN_UP_GAINS = (100.0, 20.0)


@dataclass(frozen=True)
class Admittance:
    """Admittance filter parameters ``M_d q_a'' + B_d q_a' + K_d q_a = e_tau`` (eq. 4-2, 6-7).

    Attributes:
        M_d: desired inertia (N m s^2/rad), > 0.
        B_d: desired damping (N m s/rad), > 0.
        K_d: desired stiffness (N m/rad), >= 0 (ch. 4 and 5 have none; ch. 6 uses 0).
    """

    M_d: float = 2.0
    B_d: float = 2.5
    K_d: float = 0.0

    def __post_init__(self) -> None:
        check_number(self.M_d, "admittance: 'M_d'", 0, low_open=True, unit="N m s^2/rad")
        check_number(self.B_d, "admittance: 'B_d'", 0, low_open=True, unit="N m s/rad")
        check_number(self.K_d, "admittance: 'K_d'", 0, unit="N m/rad")


@dataclass(frozen=True)
class CycleTask:
    """What the cycle should do: cadence profile, objective, duration.

    The cadence reference rises from 0 to ``cadence_rpm`` over ``ramp_time`` with the smoothstep
    ``s(x) = 3x^2 - 2x^3`` (``x = t / ramp_time``; zero rate and acceleration at both ends) and then
    stays constant. :meth:`reference` also returns its integral, the crank-angle reference ``q_d``
    (rad, from 0 at ``t = 0``), for position-type error systems (eqs. 3-1, 4-3, 4-8).

    Attributes:
        name: identifier.
        duration: episode length (s).
        cadence_rpm: nominal cadence (RPM).
        ramp_time: length of the motor-only cadence ramp (s); ``0`` starts at the nominal cadence.
        fes_start: stimulation is zeroed by the env before this time (s).
        rider_power_W: rider power target from ``fes_start`` (W), ``None`` for none (ch. 3).
        interaction_torque: desired interaction torque ``tau_d`` (N m, power-meter sign), ``None``
            for tasks without an admittance objective (ch. 4-6).
        admittance: filter parameters of the admittance tasks.
        split: the task needs the split-crank cycle (ch. 5).
        spin_up: before ``fes_start`` the trike's spin-up controller adds its current to the
            policy's motor commands (see the module docstring).
        ss_window: ``(start, end)`` seconds over which steady-state errors are computed.
        chapter: where the task comes from.
        notes: choices the text leaves open.
    """

    name: str
    duration: float
    cadence_rpm: float = 50.0
    ramp_time: float = 10.0
    fes_start: float = 10.0
    rider_power_W: float | None = None
    interaction_torque: float | None = None
    admittance: Admittance | None = None
    split: bool = False
    spin_up: bool = False
    ss_window: tuple[float, float] = (0.0, math.inf)
    chapter: str = "user"
    notes: str = ""

    def __post_init__(self) -> None:
        where = f"task {self.name!r}:"
        check_number(self.duration, f"{where} 'duration'", 0, low_open=True, unit="s")
        check_number(self.cadence_rpm, f"{where} 'cadence_rpm'", 0, 120, unit="RPM")
        check_number(self.ramp_time, f"{where} 'ramp_time'", 0, unit="s")
        check_number(self.fes_start, f"{where} 'fes_start'", 0, unit="s")
        if self.rider_power_W is not None:
            check_number(self.rider_power_W, f"{where} 'rider_power_W'", -500, 500, unit="W")
        if self.interaction_torque is not None:
            check_number(self.interaction_torque, f"{where} 'interaction_torque'", -50, 50, unit="N m")
            if self.admittance is None:
                raise ConfigError(f"{where} an 'interaction_torque' target needs 'admittance' parameters")
        if self.rider_power_W is not None and self.interaction_torque is not None:
            raise ConfigError(f"{where} give a rider power or an interaction torque target, not both")
        if self.admittance is not None and not isinstance(self.admittance, Admittance):
            raise ConfigError(f"{where} 'admittance' must be an Admittance or a mapping {{M_d, B_d, K_d}}, "
                              f"got {self.admittance!r}")
        # frozen: set the checked floats (a list from YAML becomes the tuple)
        object.__setattr__(self, "ss_window", check_window(self.ss_window, f"{where} 'ss_window'"))
        check_bool(self.spin_up, f"task {self.name!r}: 'spin_up'")

    @property
    def cadence(self) -> float:
        """Nominal cadence (rad/s)."""
        return self.cadence_rpm * RAD_S_PER_RPM

    def reference(self, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q_d, q_d', q_d'')`` at ``t``: crank-angle reference (rad), cadence reference (rad/s)
        and its rate (rad/s^2), arrays shaped like ``t``."""
        t = np.asarray(t, dtype=float)
        w, T = self.cadence, self.ramp_time
        if T > 0:
            x = np.clip(t / T, 0.0, 1.0)
            ramp = t < T
            rate = w * x * x * (3.0 - 2.0 * x)
            accel = np.where(ramp, 6.0 * w * x * (1.0 - x) / T, 0.0)
            # integral of the smoothstep: T w (x^3 - x^4 / 2) during the ramp
            angle = np.where(ramp, T * w * (x ** 3 - 0.5 * x ** 4), 0.5 * T * w + w * (t - T))
        else:
            rate, accel, angle = np.full_like(t, w), np.zeros_like(t), w * t
        return angle, rate, accel

    def fes_enabled(self, t: Any) -> np.ndarray:
        """Whether stimulation may reach the rider at ``t`` (``t >= fes_start``, to 1e-9 s)."""
        return np.asarray(t, dtype=float) >= self.fes_start - 1e-9

    def spin_up_active(self, t: Any) -> np.ndarray:
        """Whether the spin-up controller assists the motors at ``t`` (``spin_up`` and before
        ``fes_start``: the motor-only phase)."""
        return ~self.fes_enabled(t) if self.spin_up else np.zeros(np.shape(t), dtype=bool)

    def rider_power_reference(self, t: Any) -> np.ndarray:
        """Rider power target (W): ``rider_power_W`` from ``fes_start``, 0 before; NaN without one."""
        t = np.asarray(t, dtype=float)
        if self.rider_power_W is None:
            return np.full_like(t, np.nan)
        return np.where(self.fes_enabled(t), self.rider_power_W, 0.0)

    def interaction_torque_reference(self, t: Any) -> np.ndarray:
        """Desired interaction torque ``tau_d`` (N m) at all times (ch. 6 runs the admittance
        filter from ``t = 0``); NaN for tasks without one."""
        t = np.asarray(t, dtype=float)
        return np.full_like(t, np.nan if self.interaction_torque is None else self.interaction_torque)


_AB_RAMP = ("Motor-only smoothstep ramp 0 -> 50 RPM (the text says 'smooth' or 'exponential' ramp "
            "without a shape; smoothstep assumed). ")

CYCLE_TASKS: dict[str, CycleTask] = {
    t.name: t for t in (
        CycleTask("cycle_cadence", 120.0, ramp_time=10.0, fes_start=10.0, ss_window=(20.0, 120.0), chapter="3",
                  notes=_AB_RAMP + "Ramp and fes_start 10 s (assumed; ch. 3 ramps 'until the desired cadence "
                        "is reached'); then 50 RPM (ch. 3 line 760). Two minutes (assumed; the ch. 3 protocol is "
                        "180 s, see cycle_power). SS window 20-120 s assumed."),
        CycleTask("cycle_power", 180.0, ramp_time=10.0, fes_start=10.0, rider_power_W=10.0,
                  ss_window=(20.0, 180.0), chapter="3",
                  notes=_AB_RAMP + "180 s protocol (ch. 3 line 756), cadence 50 RPM and rider power 10 W "
                        "(ch. 3 summary, Controllers A/B/C, Table 3-2). The text ramps the power target "
                        "exponentially after the cadence ramp; a step to 10 W at fes_start = 10 s is assumed. "
                        "SS window 20-180 s assumed."),
        CycleTask("cycle_admittance", 120.0, ramp_time=20.0, fes_start=20.0, interaction_torque=0.5,
                  admittance=Admittance(M_d=2.0, B_d=2.5, K_d=0.0), ss_window=(20.0, 120.0), chapter="4",
                  notes=_AB_RAMP + "Two minutes with a 20 s motor-only ramp, then the admittance (4-6) and "
                        "cadence (4-11) controllers (ch. 4 line 1090). M_d = 2 N m s^2/rad, medium damping "
                        "B_d = 2.5 N m s/rad (Protocol B), tau_d = 0.5 N m (able-bodied P1-P3, Protocols "
                        "A-C); K_d = 0 (eq. 4-2 has no stiffness). Steady state after the ramp."),
        CycleTask("split_admittance", 180.0, ramp_time=20.0, fes_start=20.0, interaction_torque=0.5,
                  admittance=Admittance(M_d=2.0, B_d=1.0, K_d=0.0), split=True, spin_up=True,
                  ss_window=(20.0, 180.0), chapter="5",
                  notes=_AB_RAMP + "Split crank, 180 s with a 20 s motor-only ramp (ch. 5 line 1403). "
                        "B_d = 1 N m s/rad, M_d = 2 N m s^2/rad, tau_d = 0.5 N m (able-bodied P1) per side; "
                        "the admitted trajectory is the mean of the two sides' filters, "
                        "Xi = (q_a,L + q_a,R) / 2 (line 1405), which the controller computes; the pedals "
                        "should stay 180 deg apart. Steady state after the ramp. The ramp is assisted by the "
                        "trike's spin-up controller (spin_up; gains assumed, SPIN_UP_GAINS)."),
    )
}

CycleTaskLike = str | CycleTask | Mapping[str, Any]
_TASK_FIELDS = {"name", "duration", "cadence_rpm", "ramp_time", "fes_start", "rider_power_W",
                "interaction_torque", "admittance", "split", "spin_up", "ss_window", "notes"}


def list_cycle_tasks() -> list[str]:
    """Names of the built-in cycling tasks."""
    return list(CYCLE_TASKS)


def make_cycle_task(task: CycleTaskLike, duration: float | None = None) -> CycleTask:
    """Resolve a task name, a :class:`CycleTask` or a mapping of its fields.

    A mapping may give ``admittance`` as ``{M_d, B_d, K_d}``; ``duration`` overrides the task's
    own (then ``ss_window`` is cut to the new duration).
    """
    if isinstance(task, str):
        if task not in CYCLE_TASKS:
            raise ValueError(f"unknown cycling task {task!r}; built-in tasks: {list_cycle_tasks()} "
                             "(or pass a CycleTask or a mapping)")
        base = CYCLE_TASKS[task]
    elif isinstance(task, CycleTask):
        base = task
    elif isinstance(task, Mapping):
        unknown = sorted(set(task) - _TASK_FIELDS)
        if unknown:
            raise ValueError(f"task: unknown field(s) {unknown}; allowed: {sorted(_TASK_FIELDS)}")
        fields = dict(task)
        fields.setdefault("name", "custom")
        if "duration" not in fields:
            if duration is None:
                raise ValueError("task: missing field 'duration' (s)")
            fields["duration"] = duration
        adm = fields.get("admittance")
        if isinstance(adm, Mapping):
            try:
                fields["admittance"] = Admittance(**adm)
            except ConfigError:
                raise
            except TypeError as exc:
                raise ValueError(f"task: 'admittance' must be {{M_d, B_d, K_d}}: {exc}") from exc
        try:
            base = CycleTask(**fields)
        except ConfigError:
            raise
        except TypeError as exc:  # an unexpected keyword from Python itself
            raise ValueError(f"task: {exc}") from exc
    else:
        raise ValueError(f"cycling task must be a name, a CycleTask or a mapping, got {type(task).__name__}")
    if duration is not None and duration != base.duration:
        lo, hi = base.ss_window
        base = replace(base, duration=float(duration), ss_window=(min(lo, float(duration)), min(hi, float(duration))))
    return base
