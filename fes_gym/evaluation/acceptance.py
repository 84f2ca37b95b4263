"""Our values for the rows of a ``paper`` section and the acceptance checks on them.

Values: per subject, the mean over seeds; the headline ("mean") is the mean over subjects of
those means. A ratio row divides per subject and averages the ratios. An analysis row reads the
run-like record of its analysis (:func:`.reproduce_analyses.analysis_record`); a row with ``index``
takes that element of a list-valued metric.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from .metric_common import MetricParams
from .metrics import compute_metrics, env_metric_kind
from .paper import DERIVED_METRICS, OPERATORS, PaperRow, PaperSection
from .report import format_value


def _row_matches(row: PaperRow, record: Mapping[str, Any]) -> bool:
    spec = record["spec"]
    if row.analysis is not None or "analysis" in spec:
        return spec.get("analysis") == row.analysis
    return (spec["sweep"] in row.sweeps and spec["policy"]["label"] == row.policy
            and record.get("model_subject") in row.model_subject_ids)


def derived_values(section: PaperSection, record: Mapping[str, Any],
                   trajectory: Callable[[], Mapping[str, Any]]) -> dict[str, Any]:
    """The window and :data:`DERIVED_METRICS` values the section's rows need from one run.

    ``trajectory`` loads the run's stored trajectory (called at most once, only if needed).
    """
    rows = [r for r in section.rows if r.metric is not None and _row_matches(r, record)
            and (r.window is not None or r.metric in DERIVED_METRICS)]
    if not rows:
        return {}
    traj = trajectory()
    out: dict[str, Any] = {}
    for row in rows:
        if row.window is not None:
            metric, key = row.metric, row.key
            assert metric is not None and key is not None  # rows were chosen with a metric
            params = dict(record["metric_params"])
            params["ss_window"] = row.window
            kind = record.get("metric_kind") or env_metric_kind(record["spec"]["env"])
            out[key] = compute_metrics(traj, MetricParams(**params), [metric], kind=kind)[metric]
        else:
            modes = [str(m) for m in np.asarray(traj.get("stats__modes", []))]
            times = [float(t) for t in np.asarray(traj.get("stats__switch_times", []), dtype=float)]
            out["switches_to_motor"] = modes.count("motor")
            out["switches_to_fes"] = modes.count("fes")
            out["switch_log"] = "; ".join(f"to {m} at {t:.2f} s" for m, t in zip(modes, times)) or "no switch"
    return out


def row_values(row: PaperRow, records: Sequence[Mapping[str, Any]],
               derived: Mapping[str, Mapping[str, Any]]) -> dict[str, list[Any]]:
    """Subject id -> the row's value of each matching run (one per seed), in record order."""
    out: dict[str, list[Any]] = {}
    for rec in records:
        if not _row_matches(row, rec):
            continue
        values = {**rec.get("metrics", {}), **derived.get(rec["run_id"], {})}
        out.setdefault(rec["subject"], []).append(_element(values.get(row.key), row.index))
    return out


def _element(value: Any, index: int | None) -> Any:
    """``value[index]`` of a list-valued metric (``None`` where the list is shorter or ``value`` is not a
    list); ``value`` itself without an index."""
    if index is None:
        return value
    if isinstance(value, (list, tuple)) and -len(value) <= index < len(value):
        return value[index]
    return None


def numbers(values: Sequence[Any]) -> list[float]:
    """The finite numbers among ``values`` (booleans and ``None`` left out)."""
    return [float(v) for v in values
            if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)]


def subject_means(row: PaperRow, rows_by_id: Mapping[str, PaperRow], records: Sequence[Mapping[str, Any]],
                  derived: Mapping[str, Mapping[str, Any]]) -> dict[str, float | None]:
    """Subject id -> mean over seeds of the row's value (a ratio row: ratio of its rows' means)."""
    if row.ratio is not None:
        num, den = (subject_means(rows_by_id[r], rows_by_id, records, derived) for r in row.ratio)
        return {s: _ratio(num[s], den[s]) for s in num if s in den}
    out: dict[str, float | None] = {}
    for subject, values in row_values(row, records, derived).items():
        nums = numbers(values)
        out[subject] = float(np.mean(nums)) if nums else None
    return out


def _ratio(num: float | None, den: float | None) -> float | None:
    return None if num is None or den is None or den == 0.0 else num / den


def mean_of(values: Sequence[float | None]) -> float | None:
    """Mean of the finite numbers among ``values`` (``None`` if there are none)."""
    nums = numbers(list(values))
    return float(np.mean(nums)) if nums else None


def check_acceptance(row: PaperRow, means: Mapping[str, float | None]) -> tuple[bool | None, str]:
    """``(passed, text)`` of the row's acceptance claim on our per-subject means (``None``: no data)."""
    acc = row.acceptance
    if acc is None:
        return None, ""
    subjects = list(acc.subjects) or sorted(means)
    found = {s: means.get(s) for s in subjects}
    missing = [s for s, v in found.items() if v is None]
    if not subjects or missing:
        return None, f"{acc.describe()}: no value for {missing or 'any subject'}"
    values = {s: v for s, v in found.items() if v is not None}
    failed = [s for s, v in values.items() if not OPERATORS[acc.op](v, acc.value)]
    detail = ", ".join(f"{s} {format_value(v)}" for s, v in values.items())
    return not failed, f"{acc.describe()} on {', '.join(subjects)}: {detail}"



__all__ = ["check_acceptance", "derived_values", "mean_of", "numbers", "row_values", "subject_means"]
