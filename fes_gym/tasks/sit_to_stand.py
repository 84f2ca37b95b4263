"""Tasks of the sit-to-stand plant (``shared/spec/sit_to_stand.md`` sec. 9; seed 002 ch. 4-5).

A task is an *iteration protocol*: ``iterations`` trials of ``trial_s`` seconds each, run as one
episode of ``iterations * trial_s`` seconds. Each trial starts seated at rest; after ``start_s``
the reference rises from sitting to standing over ``rise_s`` and then holds standing. Between two
trials the subject rests ``rest_s`` (M20 ch. 4: 60 s), which the env applies at the trial boundary:
the body is seated again at rest, the activations are 0 and each leg's fatigue recovers as eq. 5.25
does without stimulation, ``mu <- 1 - (1 - mu) exp(-rest_s / T_r)``. So a single harness run of a
protocol task yields every iteration (``info["trial"]``), and the per-iteration metrics (RMSE per
joint per trial, improvement from the first to the last) come out of one command.

Reference profiles (knee and hip flexion, rad), over the rise phase ``w = (t - start_s) / rise_s``
clipped to [0, 1]:

* ``bezier`` (M20 eqs. 4.5-4.6 with ``M = 5``): ``h_d(w) = sum_k rho_k C(5, k) w^k (1 - w)^(5 - k)``
  per joint, control points ``bezier_knee`` and ``bezier_hip``. The default points lean the trunk
  forward by about 33 deg before the knees extend (seat-off with the centre of mass brought
  forward), which the spec's actuators need: an upright rise asks about 240 N m of the knees at
  seat-off. They are set by hand [ASSUMED]. The minimum-effort design of spec sec. 9
  (:mod:`fes_gym.plants.sit_to_stand_design`, stored in :data:`BEZIER_DATA`) is the task
  ``sts_c_min_effort``; it is not the default because ``rnnilsc`` does not yet complete the rise
  on it (its deeper trunk flexion ends the first trial). The phase is time, not a monotone state function ``theta(q)`` as in M20 eq. 4.7.
* ``cubic`` (NA17's time-based blend, spec sec. 9): ``phi(t) = phi_sit + (phi_stand - phi_sit)
  (3 w^2 - 2 w^3)`` in joint space (NA17 blends knee angle and COM position; the joint-space form
  keeps the task independent of the subject's segments). Without a trunk lean it is a hard task:
  the knees must lift the upright body.

====================  ======  =====  ==========  =====================================================
task                  trials  rise   trial (s)   source
====================  ======  =====  ==========  =====================================================
``sts_rise``          1       6 s    20          STS-C: rise in 5-10 s, then hold (one trial)
``sts_a``             4       10 s   20          STS-A, M20 ch. 4: 4 iterations, 60 s rest
``sts_b``             4       5.5 s  20          STS-B, M20 ch. 5: rise in 5-6 s, hold to 15 s after it
``sts_b_sim``         10      5.5 s  20          STS-B as M20's simulation (10 iterations)
``sts_c``             4       7.5 s  20          STS-C, this project: rise in 5-10 s, hold to 20 s
``sts_c_cubic``       4       7.5 s  20          STS-C with the time-based cubic (the second profile)
``sts_c_min_effort``  4       7.5 s  20          STS-C with the minimum-effort Bezier design (data)
====================  ======  =====  ==========  =====================================================
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from fes_gym.errors import ConfigError
from fes_gym.validation import check_choice, check_int, check_number, check_numbers, check_window

PROFILES = ("bezier", "cubic")
SITTING_RAD = (math.pi / 2, math.pi / 2)
"""Knee and hip flexion of the nominal seated pose (spec sec. 9)."""
BEZIER_KNEE = (math.pi / 2, math.pi / 2, math.pi / 2, 0.8, 0.09, 0.09)
BEZIER_HIP = (math.pi / 2, 2.3, 2.4, 1.2, 0.05, 0.05)
"""Default Bezier control points (rad): sitting to the standing target of spec sec. 9 with a lean."""
BEZIER_DATA = Path(__file__).resolve().parent / "data" / "sit_to_stand_bezier.json"
"""The minimum-effort design of spec sec. 9 (written by ``python -m fes_gym.plants.sit_to_stand_design``)."""
MIN_EFFORT = json.loads(BEZIER_DATA.read_text())


@dataclass(frozen=True)
class SitToStandTask:
    """One iteration protocol (see the module docstring).

    Attributes:
        name: task name.
        duration: episode length (s), ``iterations * trial_s`` unless an env's ``duration`` cuts it.
        trial_s: one trial (s).
        iterations: trials in the protocol.
        rest_s: rest between trials (s), during which fatigue recovers.
        start_s: seated time before the rise starts (s).
        rise_s: rise time of the reference (s).
        stand_knee_rad, stand_hip_rad: the standing target (knee, hip flexion; spec sec. 9).
        profile: reference profile, one of :data:`PROFILES`.
        bezier_knee, bezier_hip: the six Bezier control points per joint (rad; ``bezier``).
        ss_window: the standing window within a trial (s) for the hold metrics.
    """

    name: str
    duration: float
    trial_s: float = 20.0
    iterations: int = 4
    rest_s: float = 60.0
    start_s: float = 0.5
    rise_s: float = 7.5
    stand_knee_rad: float = 0.09
    stand_hip_rad: float = 0.05
    profile: str = "bezier"
    bezier_knee: tuple[float, ...] = BEZIER_KNEE
    bezier_hip: tuple[float, ...] = BEZIER_HIP
    ss_window: tuple[float, float] = (10.0, 20.0)

    def phase(self, t_trial: np.ndarray) -> np.ndarray:
        """The rise phase ``w`` in [0, 1] at trial times ``t_trial`` (s)."""
        return np.clip((np.asarray(t_trial, dtype=float) - self.start_s) / self.rise_s, 0.0, 1.0)

    def reference(self, times: np.ndarray) -> np.ndarray:
        """Knee and hip flexion references ``(2, len(times))`` (rad) at episode times ``times``
        (a trial boundary is the next trial's start: seated)."""
        return self.trial_reference(np.mod(times, self.trial_s))

    def trial_reference(self, t_trial: np.ndarray) -> np.ndarray:
        """Knee and hip flexion references ``(2, len(t_trial))`` (rad) at times ``t_trial`` within a
        trial (s, ``0`` to ``trial_s``: the end of a trial is standing)."""
        w = self.phase(t_trial)
        if self.profile == "bezier":
            return np.stack([bezier(self.bezier_knee, w), bezier(self.bezier_hip, w)])
        b = w * w * (3.0 - 2.0 * w)
        knee = SITTING_RAD[0] + (self.stand_knee_rad - SITTING_RAD[0]) * b
        hip = SITTING_RAD[1] + (self.stand_hip_rad - SITTING_RAD[1]) * b
        return np.stack([knee, hip])


def bezier(points: tuple[float, ...], w: np.ndarray) -> np.ndarray:
    """The Bezier polynomial of M20 eq. 4.6 with control points ``points`` at phases ``w``."""
    m = len(points) - 1
    w = np.asarray(w, dtype=float)
    out = np.zeros_like(w)
    for k, c in enumerate(points):
        out = out + c * math.comb(m, k) * w ** k * (1.0 - w) ** (m - k)
    return out


def _task(name: str, iterations: int, rise_s: float, start_s: float = 0.5, profile: str = "bezier") -> SitToStandTask:
    trial = 20.0
    return SitToStandTask(name, iterations * trial, trial, iterations, 60.0, start_s, rise_s, profile=profile,
                          ss_window=(start_s + rise_s + 1.0, trial))


STS_TASKS: dict[str, SitToStandTask] = {t.name: t for t in (
    _task("sts_rise", 1, 6.0),
    _task("sts_a", 4, 10.0, start_s=0.0),
    _task("sts_b", 4, 5.5),
    _task("sts_b_sim", 10, 5.5),
    _task("sts_c", 4, 7.5),
    _task("sts_c_cubic", 4, 7.5, profile="cubic"),
    replace(_task("sts_c_min_effort", 4, 7.5), bezier_knee=tuple(MIN_EFFORT["bezier_knee"]),
            bezier_hip=tuple(MIN_EFFORT["bezier_hip"])),
)}
DEFAULT_TASK = "sts_c"


def make_task(task: str | SitToStandTask | Mapping[str, Any], duration: float | None = None) -> SitToStandTask:
    """A task by name, as given, or from a mapping of :class:`SitToStandTask` fields over the
    default (``sts_c``; ``duration`` follows ``iterations * trial_s`` unless given)."""
    if isinstance(task, str):
        if task not in STS_TASKS:
            raise ValueError(f"unknown sit-to-stand task {task!r}; known: {list(STS_TASKS)}")
        task = STS_TASKS[task]
    elif isinstance(task, Mapping):
        allowed = [f.name for f in fields(SitToStandTask)]
        unknown = sorted(set(task) - set(allowed))
        if unknown:
            raise ValueError(f"task: unknown field(s) {unknown}; allowed: {allowed}")
        base = STS_TASKS[DEFAULT_TASK]
        changes = {"name": "custom", **task}
        if "duration" not in task:
            trial = changes.get("trial_s", base.trial_s)
            n = changes.get("iterations", base.iterations)
            if isinstance(trial, (int, float)) and isinstance(n, int) and not isinstance(n, bool):
                changes["duration"] = trial * n
        task = replace(base, **changes)
    elif not isinstance(task, SitToStandTask):
        raise ValueError(f"task must be a name of {list(STS_TASKS)}, a SitToStandTask or a mapping, got {task!r}")
    task = _checked(task)
    if duration is not None:
        task = replace(task, duration=check_number(duration, "duration", 0.0, low_open=True, unit="s"))
    return task


def _checked(t: SitToStandTask) -> SitToStandTask:
    where = f"task {t.name!r}"
    trial = check_number(t.trial_s, f"{where}: trial_s", 0.0, 600.0, low_open=True, unit="s")
    start = check_number(t.start_s, f"{where}: start_s", 0.0, trial, unit="s")
    rise = check_number(t.rise_s, f"{where}: rise_s", 0.0, trial, low_open=True, unit="s")
    return replace(
        t, trial_s=trial, start_s=start, rise_s=rise,
        duration=check_number(t.duration, f"{where}: duration", 0.0, low_open=True, unit="s"),
        iterations=check_int(t.iterations, f"{where}: iterations", 1, 100),
        rest_s=check_number(t.rest_s, f"{where}: rest_s", 0.0, 3600.0, unit="s"),
        stand_knee_rad=check_number(t.stand_knee_rad, f"{where}: stand_knee_rad", -0.1, 1.0, unit="rad"),
        stand_hip_rad=check_number(t.stand_hip_rad, f"{where}: stand_hip_rad", -0.4, 1.0, unit="rad"),
        profile=check_choice(t.profile, f"{where}: profile", PROFILES),
        bezier_knee=_points(t.bezier_knee, f"{where}: bezier_knee"),
        bezier_hip=_points(t.bezier_hip, f"{where}: bezier_hip"),
        ss_window=check_window(t.ss_window, f"{where}: ss_window"))


def _points(value: object, name: str) -> tuple[float, ...]:
    points = check_numbers(value, name, (1,))
    if not (2 <= len(points) <= 12 and np.all((points >= -0.4) & (points <= 2.4))):
        raise ConfigError(f"{name} must be 2 to 12 control points in [-0.4, 2.4] rad, got {value!r}")
    return tuple(float(x) for x in points)
