"""Finite-state machine of the semi-active hybrid orthosis SEAHO (seed 000 ch. 8, Figs. 8.2-8.3).

SEAHO (sec. 8.1): hip motors in position feedback control, bang-bang stimulation of the
gastrocnemii, hamstrings and quadriceps switched by the hip angle, and wrap spring clutches that
lock the knees against flexion (``fes_gym/GaitSEAHO-v0``). Per step of the swing leg, the states
follow the regions of Fig. 8.3 as sec. 8.2 describes them:

1. ``push_off`` (Region 1): the clutch locked, the plantarflexors (``ae``, the gastrocnemius)
   stimulated for heel-off, until the hip leaves the region around its starting angle
   ``phi_h0 = -alpha``: it starts to flex (``phi_h >= phi_h0 + flex_onset_rad``, K16's "as the
   hip began to flex") or the body has rolled over the rear toe (``phi_h <= phi_h0 -
   heel_off_extension_rad``).
2. ``knee_flexion`` (Region 2): the clutch released and the knee flexors (``kf``, hamstrings)
   stimulated for foot clearance while the hip motor flexes the hip, until the hip passes
   ``extension_onset`` of its excursion from ``-alpha`` to ``alpha`` (K16: a hip angle of about
   30 deg, past this model's final 27 deg, so a fraction here).
3. ``knee_extension`` (Region 3): the clutch locked again (it still lets the knee extend) and the
   knee extensors (``ke``, quadriceps) stimulated until the knee is within ``knee_extended_rad``
   of full extension (the ratchet then holds it: K16's "less stimulation ... was required"),
   until heel strike: the swing heel's ground force above ``heel_strike_N``.
4. ``loading``: the clutch locked, the quadriceps on only while the knee is still flexed, until
   the env hands the step to the other leg; the machine then starts again at ``push_off`` for the
   other leg (K16's user pressed a button on the walker between steps; the env's step timing does
   it here).

Hip motor: PD on a hip reference (K16 used RISE on a hip trajectory recorded in the brace),
``i_h = (hip_kp e + hip_kd e_dot) / K_m``, saturated at ``i_max``; the knee motor stays off. The
reference is the task's profile (:meth:`fes_gym.tasks.gait.GaitTask.reference`) over the
machine's own ``cadence_s`` from the step's start, held at its end, so an env step longer than
the cadence only lengthens loading (K16's user set the pace). Walker (the user's arms, sec. 8.2),
saturated at ``walker_max``: in push-off a PD on the same profile's stance angle; while the swing
knee is bent, a PD toward ``swing_hold_rad`` (the arms hold the body until the leg is straight,
and pull it back off a loaded, bent knee); once it is straight, the body is lowered onto it at
``landing_rate_radps``, slowing to rest at the final ``-alpha`` (a soft heel strike).
Stimulation is bang-bang at ``stimulation`` (normalized; K16 used the most comfortable maximum).

Beyond the tested SEAHO (which has hip motors only), the ankle motor is used: it plantarflexes
with ``push_off_ankle_current_A`` in push-off (with this model's assumed 56 N m plantarflexors
alone the heel never leaves the ground, GAIT.md) and, from then on, holds the ankle by PD at
``ankle_swing_rad`` of dorsiflexion while the knee is bent (clearance) and level (foot horizontal)
once it is straight (a flat landing). Defaults are the result of a coarse search on
``kirsch2016/gait`` (GAIT.md, "fsm_seaho"); the walk there also needs a longer step than K16's
0.75 s and a walker bound above 200 N m.

The machine reads the measured joint angles and rates, the absolute shank angle, the reference,
the ground forces and the step count from ``info``; never the fatigue.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from fes_gym.envs import EnvDescription
from fes_gym.plants.gait_subject import GROUPS, step_angle
from fes_gym.validation import check_number

from .base import Policy

STATES = ("push_off", "knee_flexion", "knee_extension", "loading")
PUSH_OFF, KNEE_FLEXION, KNEE_EXTENSION, LOADING = range(len(STATES))
# Stimulated groups per state (Fig. 8.2), the quadriceps only while the knee is bent.
STATE_GROUPS = {PUSH_OFF: ("ae",), KNEE_FLEXION: ("kf",), KNEE_EXTENSION: ("ke",), LOADING: ()}
STATE_LOCKED = {PUSH_OFF: True, KNEE_FLEXION: False, KNEE_EXTENSION: True, LOADING: True}
LANDING_BAND_RAD = 0.1  # the landing rate tapers to 0 over the last 0.1 rad before -alpha
LANDING_GAIN = 4.0  # walker rate gain while landing, in walker_kd: a stiff rate loop


class FSMSEAHO(Policy):
    """SEAHO's hip-angle finite-state machine (module docstring).

    Args:
        hip_kp, hip_kd: hip motor PD gains (N m/rad, N m s/rad).
        walker_kp, walker_kd: walker PD gains on the stance angle (N m/rad, N m s/rad).
        flex_onset_rad: hip flexion past the step's start that ends push-off (rad).
        extension_onset: fraction of the hip's excursion (0 at the start, 1 at the end) that ends
            knee flexion.
        knee_extended_rad: knee flexion below which the knee counts as straight: the quadriceps
            stop, the walker lowers the body, the ankle levels the foot (rad).
        heel_strike_N: swing heel ground force that counts as heel strike (N).
        stimulation: bang-bang stimulation level of every stimulated group (0-1].
        push_off_ankle_current_A: ankle motor current plantarflexing in push-off (A; 0: SEAHO's
            hip-motors-only device).
        heel_off_extension_rad: hip extension past the step's start that ends push-off (rad).
        swing_hold_rad: stance angle the walker holds while the swing knee is bent (rad).
        ankle_kp, ankle_kd: ankle motor PD gains after push-off (N m/rad, N m s/rad).
        ankle_swing_rad: ankle dorsiflexion held while the swing knee is bent (rad).
        landing_rate_radps: stance-angle rate the walker lowers the body at onto the straight
            leg (rad/s, <= 0).
        cadence_s: the machine's step time for its hip and stance references (s).
    """

    name = "fsm_seaho"
    plants: ClassVar[tuple[str, ...]] = ("gait",)
    motors: ClassVar[tuple[int, ...] | None] = (3,)

    def __init__(self, hip_kp: float = 400.0, hip_kd: float = 30.0, walker_kp: float = 1500.0,
                 walker_kd: float = 150.0, flex_onset_rad: float = 0.05, extension_onset: float = 0.6,
                 knee_extended_rad: float = 0.05, heel_strike_N: float = 50.0, stimulation: float = 0.7,
                 push_off_ankle_current_A: float = 9.0, heel_off_extension_rad: float = 0.1,
                 swing_hold_rad: float = -0.2,
                 ankle_kp: float = 100.0, ankle_kd: float = 5.0, ankle_swing_rad: float = 0.4,
                 landing_rate_radps: float = -0.6, cadence_s: float = 1.5) -> None:
        self.cadence_s = check_number(cadence_s, "cadence_s", 0.0, low_open=True, unit="s")
        self.landing_rate_radps = check_number(landing_rate_radps, "landing_rate_radps", -5.0, 0.0, unit="rad/s")
        self.ankle_swing_rad = check_number(ankle_swing_rad, "ankle_swing_rad", -0.8, 0.6, unit="rad")
        self.ankle_kp = check_number(ankle_kp, "ankle_kp", 0.0, unit="N m/rad")
        self.ankle_kd = check_number(ankle_kd, "ankle_kd", 0.0, unit="N m s/rad")
        self.swing_hold_rad = check_number(swing_hold_rad, "swing_hold_rad", -1.0, 1.0, unit="rad")
        self.hip_kp = check_number(hip_kp, "hip_kp", 0.0, unit="N m/rad")
        self.hip_kd = check_number(hip_kd, "hip_kd", 0.0, unit="N m s/rad")
        self.walker_kp = check_number(walker_kp, "walker_kp", 0.0, unit="N m/rad")
        self.walker_kd = check_number(walker_kd, "walker_kd", 0.0, unit="N m s/rad")
        self.flex_onset_rad = check_number(flex_onset_rad, "flex_onset_rad", 0.0, 1.0, unit="rad")
        self.extension_onset = check_number(extension_onset, "extension_onset", 0.0, 1.0)
        self.knee_extended_rad = check_number(knee_extended_rad, "knee_extended_rad", 0.0, 1.0, unit="rad")
        self.heel_strike_N = check_number(heel_strike_N, "heel_strike_N", 0.0, unit="N")
        self.stimulation = check_number(stimulation, "stimulation", 0.0, 1.0, low_open=True)
        self.push_off_ankle_current_A = check_number(push_off_ankle_current_A, "push_off_ankle_current_A", 0.0,
                                                     unit="A")
        self.heel_off_extension_rad = check_number(heel_off_extension_rad, "heel_off_extension_rad", 0.0, 1.0,
                                                   unit="rad")

    @classmethod
    def applicable(cls, description: EnvDescription) -> bool:
        """The gait plant with its three motors and the knee clutch (``fes_gym/GaitSEAHO-v0``)."""
        return super().applicable(description) and any(a.kind == "clutch" for a in description.actuators)

    def reset(self, description: EnvDescription, model: Any | None = None) -> None:
        super().reset(description, model)
        names = [a.name for a in description.actuators]
        self._walker = names.index("walker")
        self._hip = names.index("motor_hip")
        self._ankle = names.index("motor_ankle")
        self._clutch = names.index("knee_clutch")
        self._stim = {g: names.index(f"stimulation_{g}") for g in GROUPS}
        acts = description.actuators
        self._low = np.array([a.low for a in acts])
        self._span = np.array([a.high - a.low for a in acts])
        self._K_m = float(description.K_m or 1.0)
        self._alpha = step_angle(description.subject.values)
        self._task = description.task
        self.state, self._steps = PUSH_OFF, 0
        self.transitions: list[tuple[float, int, str]] = []  # (time s, step, new state)

    def _reference(self, phase: float) -> tuple[np.ndarray, np.ndarray]:
        """The task's reference shape ``[q1, phi_h, phi_k, phi_a]`` over the machine's own
        ``cadence_s`` and its rate (rad/s) at ``phase`` of it."""
        ds = 1e-4
        ref = self._task.reference(phase, self._alpha)
        ahead = self._task.reference(min(phase + ds, 1.0), self._alpha)
        behind = self._task.reference(max(phase - ds, 0.0), self._alpha)
        span = (min(phase + ds, 1.0) - max(phase - ds, 0.0)) * self.cadence_s
        return ref, (ahead - behind) / span

    def _advance(self, info: Mapping[str, Any]) -> None:
        """The state machine's transitions on this step's measurements."""
        steps = int(info["steps_completed"])
        if steps != self._steps:  # the env handed the step over: the other leg swings
            self._steps = steps
            self._enter(PUSH_OFF, info)
        phi_h = float(info["joint_angle"][0])
        heel_fz = float(info["ground_force"][1])
        excursion = (phi_h + self._alpha) / (2.0 * self._alpha)
        if self.state == PUSH_OFF and not (-self._alpha - self.heel_off_extension_rad < phi_h
                                           < -self._alpha + self.flex_onset_rad):
            self._enter(KNEE_FLEXION, info)
        if self.state == KNEE_FLEXION and excursion >= self.extension_onset:
            self._enter(KNEE_EXTENSION, info)
        if self.state == KNEE_EXTENSION and heel_fz > self.heel_strike_N:
            self._enter(LOADING, info)

    def _enter(self, state: int, info: Mapping[str, Any]) -> None:
        self.state = state
        self.transitions.append((float(info["time"]), self._steps, STATES[state]))

    def act(self, obs: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        self._advance(info)
        elapsed_s = float(obs[8]) * self._task.step_time_s  # since the env's step began
        ref, ref_dot = self._reference(min(elapsed_s / self.cadence_s, 1.0))
        q1, q1_dot = float(info["q"][0]), float(info["q_dot"][0])
        phi_h, phi_h_dot = float(info["joint_angle"][0]), float(info["joint_velocity"][0])
        physical = self._low.copy()
        extended = float(info["joint_angle"][1]) <= self.knee_extended_rad
        if self.state == PUSH_OFF:
            tau_w = self.walker_kp * (ref[0] - q1) + self.walker_kd * (ref_dot[0] - q1_dot)
        elif not extended:  # hold the body until the swing knee is straight
            tau_w = self.walker_kp * (self.swing_hold_rad - q1) - self.walker_kd * q1_dot
        else:  # lower it onto the straight leg, slowing to rest at -alpha
            rate = self.landing_rate_radps * min(max((q1 + self._alpha) / LANDING_BAND_RAD, 0.0), 1.0)
            tau_w = LANDING_GAIN * self.walker_kd * (rate - q1_dot)
        physical[self._walker] = tau_w
        hip_moment = self.hip_kp * (ref[1] - phi_h) + self.hip_kd * (ref_dot[1] - phi_h_dot)
        physical[self._hip] = hip_moment / self._K_m
        for i, a in enumerate(self.description.actuators):
            if a.kind == "motor" and i != self._hip:
                physical[i] = 0.0
        if self.state == PUSH_OFF:
            physical[self._ankle] = -self.push_off_ankle_current_A
        else:  # the foot dorsiflexed for clearance while the knee is bent, then level to land flat
            phi_a, phi_a_dot = float(info["joint_angle"][2]), float(info["joint_velocity"][2])
            level = -float(info["q"][2])  # the ankle angle that puts the foot horizontal (q4 = pi/2)
            target_a = self.ankle_swing_rad if self.state != LOADING and not extended else level
            physical[self._ankle] = (self.ankle_kp * (target_a - phi_a) - self.ankle_kd * phi_a_dot) / self._K_m
        groups = STATE_GROUPS[self.state]
        if self.state == LOADING and not extended:
            groups = ("ke",)  # the quadriceps finish the extension the clutch then holds
        elif self.state == KNEE_EXTENSION and extended:
            groups = ()  # straight: the locked clutch holds it
        for g in groups:
            physical[self._stim[g]] = self.stimulation
        physical[self._clutch] = 1.0 if STATE_LOCKED[self.state] else 0.0
        physical = np.minimum(np.maximum(physical, self._low), self._low + self._span)
        return (2.0 * (physical - self._low) / self._span - 1.0).astype(np.float32)

    @property
    def stats(self) -> dict[str, Any]:
        return {"transitions": len(self.transitions)}


__all__ = ["FSMSEAHO", "STATES"]
