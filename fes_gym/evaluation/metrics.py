"""Episode metrics: pure functions of a recorded trajectory.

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
* ``dt`` (s) and ``terminated`` (bool) are scalars.

## Sample convention
Every metric is evaluated on the step samples ``k = 1..N`` (the states reached under the
controller's actions; the reset sample is excluded) and integrals use the rectangle rule
``integral x dt ~ dt * sum_{k=1..N} x_k``. The env reports at sample ``k`` the inputs applied over
``(t_{k-1}, t_k]`` and the state at ``t_k``, so sample ``k`` of ``stimulation``, ``motor_current``
and the powers describes step ``k``. The tracking error is ``e_k = reference_k - angle_k`` (rad,
``info["error"]``), converted to degrees where the name says ``_deg``.

Metrics that do not apply return ``None`` (e.g. a steady-state window that the episode never
reaches, solve times of a non-optimizing policy).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Callable, Mapping, Optional, Sequence

import numpy as np

from ..errors import ConfigError

RAD2DEG = 180.0 / math.pi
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


# --- helpers ------------------------------------------------------------------------------------
def _steps(traj: Trajectory, key: str) -> np.ndarray:
    """Samples ``k = 1..N`` of an info signal."""
    return np.asarray(traj[key], dtype=float)[1:]


def _dt(traj: Trajectory) -> float:
    return float(np.asarray(traj["dt"]))


def _rms(x: np.ndarray) -> Optional[float]:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else None


def _error(traj: Trajectory) -> np.ndarray:
    return _steps(traj, "error")


def _percentile(traj: Trajectory, key: str, q: float) -> Optional[float]:
    if key not in traj:
        return None
    x = np.asarray(traj[key], dtype=float).ravel()
    return float(np.percentile(x, q)) if x.size else None


# --- metrics --------------------------------------------------------------------------------------
def rmse_deg(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Tracking RMSE (deg): ``sqrt(mean_{k=1..N} e_k^2) * 180/pi``."""
    return _rms(_error(traj) * RAD2DEG)


def ss_rmse_deg(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Steady-state RMSE (deg): the RMSE over the samples with ``start <= t_k <= end``.

    ``(start, end)`` is ``params.ss_window`` (the task's window, e.g. 10-30 s for ``ch4_step``,
    Table 4.1). ``None`` if no sample falls inside (e.g. a shortened episode).
    """
    t = _steps(traj, "time")
    start, end = params.ss_window
    eps = 1e-9 * max(1.0, _dt(traj))  # sample times are k*dt in floating point
    inside = (t >= start - eps) & (t <= end + eps)
    return _rms(_error(traj)[inside] * RAD2DEG)


def max_abs_error_deg(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Largest tracking error (deg): ``max_{k=1..N} |e_k| * 180/pi``."""
    e = np.abs(_error(traj))
    return float(e.max() * RAD2DEG) if e.size else None


def stim_rms(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """RMS of the normalized stimulation ``u`` in [0, 1]: ``sqrt(mean_k u_k^2)``."""
    return _rms(_steps(traj, "stimulation"))


def stim_rms_mA(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """RMS of the stimulation amplitude (mA), ``info["stimulation_mA"]``."""
    return _rms(_steps(traj, "stimulation_mA"))


def motor_current_rms_A(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """RMS of the motor current (A): ``sqrt(mean_k i_k^2)`` (0 without motor)."""
    return _rms(_steps(traj, "motor_current"))


def motor_energy_J(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Electrical energy drawn by the motor (J): ``dt * sum_k max(P_k, 0)``.

    ``P_k = info["motor_power_W"] = R i^2 + K_m i theta_dot``; regenerated power (``P < 0``) is
    not credited, since a typical rig's drive does not store it.
    """
    return float(_dt(traj) * np.sum(np.maximum(_steps(traj, "motor_power_W"), 0.0)))


def fes_energy_J(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Stimulation electrical energy (J): ``dt * sum_k P_fes,k`` with ``P_fes = (f_s w_p I)^2 R_s``."""
    return float(_dt(traj) * np.sum(_steps(traj, "fes_power_W")))


def fes_torque_share(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Share of the delivered actuator torque produced by FES, in [0, 1].

    ``sum_k |tau_fes,k| / (sum_k |tau_fes,k| + sum_k |tau_motor,k|)`` (the common ``dt`` cancels);
    ``None`` if neither actuator produced torque.
    """
    fes = float(np.sum(np.abs(_steps(traj, "fes_torque"))))
    motor = float(np.sum(np.abs(_steps(traj, "motor_torque"))))
    total = fes + motor
    return fes / total if total > 0 else None


def final_fatigue(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Fatigue state ``mu`` (1 = fresh, eq. 3.6) at the end of the episode, ``mu_N``."""
    mu = _steps(traj, "fatigue")
    return float(mu[-1]) if mu.size else None


def min_fatigue(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Lowest fatigue state over the episode, ``min_{k=1..N} mu_k``."""
    mu = _steps(traj, "fatigue")
    return float(mu.min()) if mu.size else None


def time_to_failure_s(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """When the task fails (s): the first ``t_k`` after which ``|e|`` stays beyond the bound.

    A *violation run* is a maximal sequence of consecutive step samples ``k..m`` with
    ``|e_j| > failure_bound_deg``; it lasts ``(m - k + 1) dt`` (rectangle rule). The task fails at
    ``t_k`` of the first run that lasts at least ``failure_hold_s``, or that reaches the end of an
    episode that was *terminated* (the leg left the safe range while off track). A short run cut
    off by the episode's time limit does not count: it is censored, not a failure. ``None`` if
    the task never fails.
    """
    bad = np.abs(_error(traj)) * RAD2DEG > params.failure_bound_deg
    if not bad.any():
        return None
    t = _steps(traj, "time")
    dt = _dt(traj)
    was_terminated = bool(np.asarray(traj.get("terminated", False)))
    # Run boundaries from the edges of the padded boolean signal.
    edges = np.flatnonzero(np.diff(np.concatenate(([0], bad.astype(np.int8), [0]))))
    for start, stop in zip(edges[::2], edges[1::2]):  # run = samples start..stop-1
        lasts = (stop - start) * dt >= params.failure_hold_s - 1e-9 * dt
        if lasts or (stop == bad.size and was_terminated):
            return float(t[start])
    return None


def solve_ms_median(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Median solve time per control step (ms) of an optimizing controller (``solve_ms``).

    ``None`` for policies that report no ``solve_ms``. Percentiles use linear interpolation
    between order statistics (``numpy.percentile``'s default).
    """
    return _percentile(traj, "solve_ms", 50.0)


def solve_ms_p95(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """95th percentile of the reported solve times (ms); ``None`` without ``solve_ms``."""
    return _percentile(traj, "solve_ms", 95.0)


def act_ms_median(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Median wall time of one ``policy.act`` call (ms): the controller's compute time, any policy."""
    return _percentile(traj, "act_ms", 50.0)


def act_ms_p95(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """95th percentile of the ``policy.act`` wall time (ms)."""
    return _percentile(traj, "act_ms", 95.0)


def episode_time_s(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Simulated time at the end of the episode, ``t_N`` (s): shorter than the task if terminated."""
    t = np.asarray(traj["time"], dtype=float)
    return float(t[-1])


def episode_return(traj: Trajectory, params: MetricParams) -> Optional[float]:
    """Sum of the env's rewards over the episode (the RL objective, unitless)."""
    return float(np.sum(np.asarray(traj["reward"], dtype=float)))


def terminated(traj: Trajectory, params: MetricParams) -> bool:
    """Whether the env terminated the episode (safety limits) before the task's end."""
    return bool(np.asarray(traj.get("terminated", False)))


MetricFn = Callable[[Trajectory, MetricParams], Any]

METRICS: dict[str, MetricFn] = {f.__name__: f for f in (
    rmse_deg, ss_rmse_deg, max_abs_error_deg, stim_rms, stim_rms_mA, motor_current_rms_A,
    motor_energy_J, fes_energy_J, fes_torque_share, final_fatigue, min_fatigue, time_to_failure_s,
    solve_ms_median, solve_ms_p95, act_ms_median, act_ms_p95, episode_time_s, episode_return, terminated,
)}
"""Every metric by name, in report order."""

HEADLINE_METRICS: tuple[str, ...] = (
    "rmse_deg", "ss_rmse_deg", "max_abs_error_deg", "stim_rms", "motor_energy_J", "fes_torque_share",
    "final_fatigue", "time_to_failure_s", "solve_ms_median",
)
"""The metrics of the summary table unless a config chooses others."""


def list_metrics() -> list[str]:
    """Names of all metrics."""
    return list(METRICS)


def check_metric_names(names: Sequence[str], where: str = "metrics") -> tuple[str, ...]:
    """Validate metric names; unknown ones raise :class:`~fes_gym.errors.ConfigError`."""
    if isinstance(names, str) or not isinstance(names, Sequence):
        raise ConfigError(f"{where} must be a list of metric names, got {names!r}; allowed: {list_metrics()}")
    unknown = [n for n in names if n not in METRICS]
    if unknown:
        raise ConfigError(f"{where}: unknown metric(s) {unknown}; allowed: {list_metrics()}")
    return tuple(names)


def compute_metrics(traj: Trajectory, params: Optional[MetricParams] = None,
                    names: Optional[Sequence[str]] = None) -> dict[str, Any]:
    """Evaluate the metrics ``names`` (default: all of :data:`METRICS`) on ``traj``."""
    params = params or MetricParams()
    selected = check_metric_names(names) if names is not None else tuple(METRICS)
    return {name: METRICS[name](traj, params) for name in selected}
