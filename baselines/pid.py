"""PD and PID stimulation feedback of seed 000 (Kirsch 2016), ch. 3.5 (PD) and ch. 4.3 (PID).

Both controllers close the loop on the tracking error ``e = reference - theta`` and command a
stimulation *current* amplitude, as on the rig (current-controlled 35 Hz, 400 us pulses)::

    I = I_t + Kp e + Kd e_dot [+ Ki int e] [+ (I_s - I_t) u_ff]     e in deg, I in mA
    u = clip((I - I_t) / (I_s - I_t), 0, 1)                           (recruitment, eq. 4.5 / 7.3)

Table 3.1 prints the PD gains without units or the mapping from gains to current; its gains
(``Kp`` 1.6-3, ``Kd`` 0.2-0.9) only give currents in the rig's 20-80 mA range for errors in degrees
and currents in mA, so they are read as mA/deg and mA s/deg. The text does not say whether the
feedback is added to the threshold; we add it to ``I_t`` (as the ``+ v_min`` offset of the ch. 3
law, eq. 3.45, does), so that any positive error recruits muscle. Without that offset the Table 3.1
PD needs about ``I_t / Kp`` = 12 deg of error before any fibre is recruited.

The controller's own threshold and saturation ``(I_t, I_s)`` (the offset above, the span of the
feedforward and of the anti-windup test) are the model subject's given at reset (else the env's
subject), or ``current_range`` when configured (Table 3.1 lists its own ``v_min``/``v_max`` per
leg). The commanded current reaches the plant as on the rig: the env's action is recruitment, so
the current is turned into it with the env subject's ``(I_t, I_s)`` (:func:`stimulator_map`), the
person's true recruitment curve. With ``current_range`` unset and a model equal to the plant the
two coincide.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.errors import ConfigError
from fes_gym.physiology import recruitment
from fes_gym.plants.knee import InfeasibleTargetError
from fes_gym.units import RAD_PER_DEG
from fes_gym.validation import check_bool, check_number

from .base import Policy

# Table 3.1, Subject 1 right leg: the default PD gains.
KP_S1_RL = 1.9  # mA/deg
KD_S1_RL = 0.5  # mA s/deg


def _check_gain(name: str, value: Any) -> float:
    return check_number(value, name, 0.0)


def check_current_range(current_range: Sequence[float] | None) -> tuple[float, float] | None:
    """Validate an ``(I_t, I_s)`` pair in mA (``0 <= I_t < I_s``); ``None`` passes through."""
    if current_range is None:
        return None
    try:
        lo, hi = (float(v) for v in current_range)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"current_range must be a pair (I_t, I_s) in mA, got {current_range!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
        raise ConfigError(f"current_range must satisfy 0 <= I_t < I_s (finite, mA), got {current_range!r}")
    return lo, hi


def subject_current_range(description: EnvDescription, model: Any | None) -> tuple[float, float]:
    """``(I_t, I_s)`` of the model's subject, or of the env's subject without a model."""
    subject = model.subject if model is not None else description.subject
    return float(subject["I_t"]), float(subject["I_s"])


def stimulator_map(description: EnvDescription) -> tuple[float, float]:
    """``(I_t, I_s)`` through which a current command becomes the env's normalized stimulation.

    This is the stimulation interface of the env (its subject's recruitment curve, eq. 4.5), not a
    model: the current a controller commands is applied, and the person's own threshold and
    saturation decide what it recruits.
    """
    return float(description.subject["I_t"]), float(description.subject["I_s"])


class PDController(Policy):
    """Proportional-derivative stimulation control (ch. 3.5, Table 3.1; default Subject 1 RL).

    Args:
        kp: proportional gain (mA/deg), Table 3.1 range 1.6-3.
        kd: derivative gain (mA s/deg), Table 3.1 range 0.2-0.9.
        current_range: the controller's ``(I_t, I_s)`` in mA (threshold offset and recruitment
            span); ``None`` uses the model subject's (or the env subject's without a model).
        feedforward: add the model's static holding stimulation at the reference
            (:meth:`~fes_gym.plants.KneePlant.equilibrium_input`, rested muscle); needs a model.
        motor_gains: ``(kp, kd)`` in A/deg and A s/deg for a motor PD on the same error (hybrid env
            only); ``(0, 0)`` (default) leaves the motor off, as in the text.

    The derivative acts on the error rate ``reference_dot - angular_velocity`` from ``info``.
    """

    name = "pd"
    plants = ("knee",)

    def __init__(self, kp: float = KP_S1_RL, kd: float = KD_S1_RL,
                 current_range: Sequence[float] | None = None, feedforward: bool = False,
                 motor_gains: Sequence[float] = (0.0, 0.0)) -> None:
        self.kp = _check_gain("kp", kp)
        self.kd = _check_gain("kd", kd)
        self.current_range = check_current_range(current_range)
        self.feedforward = check_bool(feedforward, "feedforward")
        if len(motor_gains) != 2:
            raise ConfigError(f"motor_gains must be a pair (kp [A/deg], kd [A s/deg]), got {motor_gains!r}")
        self.motor_kp = _check_gain("motor_gains[0]", motor_gains[0])
        self.motor_kd = _check_gain("motor_gains[1]", motor_gains[1])

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        if self.feedforward and model is None:
            raise ConfigError(f"{type(self).__name__}: feedforward=True needs a model (KneePlant) at reset")
        if (self.motor_kp or self.motor_kd) and not description.hybrid:
            raise ConfigError(f"{type(self).__name__}: motor_gains need a motor (fes_gym/KneeHybrid-v0), "
                              f"env is {description.env_id}")
        self._I_t, self._I_s = self.current_range or subject_current_range(description, model)
        self._span = self._I_s - self._I_t
        self._plant_I_t, self._plant_I_s = stimulator_map(description)
        self._dt = float(description.dt)
        self.last_current_mA = 0.0
        self._reset_integral()

    def _reset_integral(self) -> None:
        """Hook for the integral state of :class:`PIDController`."""

    def _holding_stimulation(self, reference: float) -> float:
        """Static stimulation that holds ``reference`` with a rested muscle, in [0, 1]."""
        try:
            u = self.model.equilibrium_input(reference)[0]
        except InfeasibleTargetError:
            # beyond the muscle's static reach: saturate (or nothing, if gravity holds it there)
            u = 1.0 if self.model.holding_torque(reference) > 0 else 0.0
        return min(max(u, 0.0), 1.0)

    def _integral_term(self, e_deg: float, pd_mA: float) -> float:
        """Integral contribution in mA (none for PD), given the other terms ``pd_mA``."""
        return 0.0

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        e = (info["reference"] - info["angle"]) / RAD_PER_DEG
        e_dot = (info["reference_dot"] - info["angular_velocity"]) / RAD_PER_DEG
        pd = self.kp * e + self.kd * e_dot
        if self.feedforward:
            pd += self._span * self._holding_stimulation(float(info["reference"]))
        delta = pd + self._integral_term(e, pd)  # mA above the controller's threshold
        # no feedback demand: no current; otherwise never beyond the controller's saturation
        self.last_current_mA = 0.0 if delta <= 0.0 else min(self._I_t + delta, self._I_s)
        u = recruitment(self.last_current_mA, self._plant_I_t, self._plant_I_s)
        motor = self.motor_kp * e + self.motor_kd * e_dot
        return self.to_action(u, motor)


class PIDController(PDController):
    """PID stimulation control for the ch. 4.3 regulation comparison with NMPC (Fig. 4.5).

    The text gives no PID gains. Defaults (our choice): the Table 3.1 Subject 1 RL PD gains plus
    ``ki`` = 2 mA/(deg s), which settle the ch. 4 step and hold the ch. 4 loaded minute while
    fatigue is compensated by rising current (``REPRODUCTION.md``, "Ch. 4.3: loaded one-minute
    regulation").

    The integral is ``Ki int e dt`` (rectangle rule at the env period) with clamping anti-windup:
    the integrator holds whenever the commanded current is saturated (below ``I_t`` or above
    ``I_s``) and the error would drive it further into saturation, and the integral term itself is
    bounded to ``[-integral_limit, integral_limit]`` of the recruitment span (default one full span).

    Args:
        ki: integral gain (mA/(deg s)).
        integral_limit: bound of the integral term as a fraction of ``I_s - I_t`` (> 0).
        **kwargs: the :class:`PDController` arguments.
    """

    name = "pid"

    def __init__(self, kp: float = KP_S1_RL, kd: float = KD_S1_RL, ki: float = 2.0,
                 integral_limit: float = 1.0, **kwargs: Any) -> None:
        super().__init__(kp=kp, kd=kd, **kwargs)
        self.ki = _check_gain("ki", ki)
        limit = _check_gain("integral_limit", integral_limit)
        if limit == 0.0:
            raise ConfigError("integral_limit must be > 0 (fraction of I_s - I_t), got 0")
        self.integral_limit = limit

    def _reset_integral(self) -> None:
        self._integral = 0.0  # mA

    def _integral_term(self, e_deg: float, pd_mA: float) -> float:
        candidate = self._integral + self.ki * e_deg * self._dt
        total = pd_mA + candidate
        winding_up = (total > self._span and e_deg > 0) or (total < 0.0 and e_deg < 0)
        if not winding_up:
            bound = self.integral_limit * self._span
            self._integral = min(max(candidate, -bound), bound)
        return self._integral

    @property
    def stats(self) -> dict[str, Any]:
        return {"integral_mA": self._integral}


__all__ = ["PDController", "PIDController", "check_current_range", "stimulator_map", "subject_current_range"]
