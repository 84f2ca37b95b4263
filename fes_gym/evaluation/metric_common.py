"""What every plant's metrics share: the trajectory, the metric parameters, sample helpers and the
plant-independent metrics (timings, episode length and return, termination).

## The trajectory
A trajectory is a mapping of arrays recorded by :func:`fes_gym.evaluation.run_episode` (and stored
as ``trajectory.npz``). With ``N`` control steps of period ``dt``:

* every numeric ``info`` key (``time``, ``angle``, ``reference``, ``error``, ``stimulation`` ...)
  has ``N + 1`` samples: index 0 is the reset info at ``t_0 = 0``, index ``k`` the info returned
  by the ``k``-th ``step`` at ``t_k = k dt``;
* ``action`` (``N x n_act``, normalized), ``reward`` (``N``) and ``act_ms`` (``N``, wall time of
  each ``policy.act`` call) have one entry per step;
* ``solve_ms`` (optional): the per-solve times an optimizing controller reports in
  ``policy.stats["solve_ms"]``; its presence marks the policy as optimizing;
* ``dt`` (s) and ``terminated`` (bool) are scalars;
* ``plant`` and ``metric_kind`` (strings, added by the runner when it stores a run): the registry
  plant and the metric set of the env, so a reloaded run is scored without guessing.

## Sample convention
Every metric is evaluated on the step samples ``k = 1..N`` (the states reached under the
controller's actions; the reset sample is excluded) and integrals use the rectangle rule
``integral x dt ~ dt * sum_{k=1..N} x_k``. The env reports at sample ``k`` the inputs applied over
``(t_{k-1}, t_k]`` and the state at ``t_k``, so sample ``k`` of ``stimulation``, ``motor_current``
and the powers describes step ``k``.

Metrics that do not apply return ``None`` (e.g. a steady-state window that the episode never
reaches, solve times of a non-optimizing policy).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..errors import ConfigError

Trajectory = Mapping[str, Any]


@dataclass(frozen=True)
class MetricParams:
    """The stated choices behind the window- and threshold-based metrics.

    Attributes:
        ss_window: ``(start, end)`` seconds of the steady-state window, both inclusive; ``end``
            may be ``inf`` (to the end of the episode). Defaults to the task's ``ss_window``.
        failure_bound_deg: error bound (deg) of :func:`time_to_failure_s`.
        failure_hold_s: how long (s) the error must stay beyond the bound to count as failure.
    """

    ss_window: tuple[float, float] = (0.0, math.inf)
    failure_bound_deg: float = 5.0
    failure_hold_s: float = 2.0

    def __post_init__(self) -> None:
        start, end = (float(v) for v in self.ss_window)
        if not (math.isfinite(start) and start >= 0 and end > start):
            raise ConfigError(f"ss_window must be [start, end] seconds with 0 <= start < end, got {list(self.ss_window)}")
        object.__setattr__(self, "ss_window", (start, end))
        if not (math.isfinite(self.failure_bound_deg) and self.failure_bound_deg > 0):
            raise ConfigError(f"failure_bound_deg must be a positive angle in deg, got {self.failure_bound_deg!r}")
        if not (math.isfinite(self.failure_hold_s) and self.failure_hold_s >= 0):
            raise ConfigError(f"failure_hold_s must be >= 0 s, got {self.failure_hold_s!r}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (an infinite window end becomes ``None``)."""
        d = asdict(self)
        end = self.ss_window[1]
        d["ss_window"] = [self.ss_window[0], end if math.isfinite(end) else None]
        return d


MetricFn = Callable[[Trajectory, MetricParams], Any]
"""A metric: ``fn(trajectory, params) -> value`` (``None`` if it does not apply)."""


# --- helpers ------------------------------------------------------------------------------------
def step_samples(traj: Trajectory, key: str) -> np.ndarray:
    """Samples ``k = 1..N`` of an info signal."""
    return np.asarray(traj[key], dtype=float)[1:]


def time_step(traj: Trajectory) -> float:
    """The control period ``dt`` (s) of a trajectory."""
    return float(np.asarray(traj["dt"]))


def rms(x: np.ndarray) -> float | None:
    """Root mean square; ``None`` for no samples."""
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else None


def window_mask(t: np.ndarray, params: MetricParams, dt: float) -> np.ndarray:
    """Samples with ``start <= t <= end`` of ``params.ss_window``."""
    start, end = params.ss_window
    eps = 1e-9 * max(1.0, dt)  # sample times are k*dt in floating point
    return (t >= start - eps) & (t <= end + eps)


def _percentile(traj: Trajectory, key: str, q: float) -> float | None:
    if key not in traj:
        return None
    x = np.asarray(traj[key], dtype=float).ravel()
    return float(np.percentile(x, q)) if x.size else None


# --- plant-independent metrics ---------------------------------------------------------------------
def solve_ms_median(traj: Trajectory, params: MetricParams) -> float | None:
    """Median solve time per control step (ms) of an optimizing controller (``solve_ms``).

    ``None`` for policies that report no ``solve_ms``. Percentiles use linear interpolation
    between order statistics (``numpy.percentile``'s default).
    """
    return _percentile(traj, "solve_ms", 50.0)


def solve_ms_p95(traj: Trajectory, params: MetricParams) -> float | None:
    """95th percentile of the reported solve times (ms); ``None`` without ``solve_ms``."""
    return _percentile(traj, "solve_ms", 95.0)


def act_ms_median(traj: Trajectory, params: MetricParams) -> float | None:
    """Median wall time of one ``policy.act`` call (ms): the controller's compute time, any policy."""
    return _percentile(traj, "act_ms", 50.0)


def act_ms_p95(traj: Trajectory, params: MetricParams) -> float | None:
    """95th percentile of the ``policy.act`` wall time (ms)."""
    return _percentile(traj, "act_ms", 95.0)


def episode_time_s(traj: Trajectory, params: MetricParams) -> float | None:
    """Simulated time at the end of the episode, ``t_N`` (s): shorter than the task if terminated."""
    t = np.asarray(traj["time"], dtype=float)
    return float(t[-1])


def episode_return(traj: Trajectory, params: MetricParams) -> float | None:
    """Sum of the env's rewards over the episode (the RL objective, unitless)."""
    return float(np.sum(np.asarray(traj["reward"], dtype=float)))


def terminated(traj: Trajectory, params: MetricParams) -> bool:
    """Whether the env terminated the episode (safety limits) before the task's end."""
    return bool(np.asarray(traj.get("terminated", False)))


GENERIC_METRICS: tuple[MetricFn, ...] = (solve_ms_median, solve_ms_p95, act_ms_median, act_ms_p95, episode_time_s,
                                         episode_return, terminated)
"""The metrics every plant's table ends with, in report order."""
