"""``summary.md``: mean +/- std over seeds per policy x subject x task for the headline metrics, and,
where a sweep runs a policy on several subjects, the median and range over those subjects."""

from __future__ import annotations

import math
import os
from collections import defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import results as rs


def format_value(x: float) -> str:
    """Compact number: 3 significant digits, no exponent for everyday magnitudes."""
    if x == 0:
        return "0"
    ax = abs(x)
    if ax >= 1e5 or ax < 1e-3:
        return f"{x:.2e}"
    if ax >= 100:
        return f"{x:.0f}"
    return f"{x:#.3g}" if ax < 1 else f"{x:.2f}"


def _numbers(values: Sequence[Any]) -> list[float]:
    return [float(v) for v in values if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)]


def aggregate(values: Sequence[Any]) -> str:
    """``mean +/- std`` of the numeric values (sample std, ddof = 1); booleans as ``k/n`` true.

    ``-`` if no value applies; ``(m/n)`` appended when only ``m`` of the ``n`` seeds have one.
    """
    n = len(values)
    if values and all(isinstance(v, bool) for v in values):
        return f"{sum(values)}/{n}"
    nums = _numbers(values)
    if not nums:
        return "-"
    text = format_value(float(np.mean(nums)))
    if len(nums) > 1:
        text += f" ± {format_value(float(np.std(nums, ddof=1)))}"
    if len(nums) < n:
        text += f" ({len(nums)}/{n})"
    return text


def _window(params: Mapping[str, Any]) -> str:
    start, end = params["ss_window"]
    return f"{format_value(start)}-{'end' if end is None else format_value(end)} s"


def summary_table(records: Sequence[Mapping[str, Any]], metric_names: Sequence[str]) -> list[str]:
    """Markdown lines: one table per task, one row per env x subject x model subject x policy.

    A task's columns are the ``metric_names`` its runs computed (knee and cycle runs compute the
    metrics of their own kind, :mod:`.metrics`).
    """
    groups: dict[tuple, list[Mapping[str, Any]]] = defaultdict(list)
    for rec in records:
        spec = rec["spec"]
        groups[(rec["task"], spec["env"], rec["subject"], rec.get("model_subject") or "", spec["policy"]["label"],
                spec["sweep"])].append(rec)
    lines: list[str] = []
    for task in dict.fromkeys(k[0] for k in groups):
        keys = [k for k in groups if k[0] == task]
        windows = sorted({_window(r["metric_params"]) for k in keys for r in groups[k]})
        lines += [f"### {task}", "", f"Steady-state window: {', '.join(windows)}.", ""]
        columns = [m for m in metric_names if any(m in r["metrics"] for k in keys for r in groups[k])]
        header = ["env", "subject", "model subject", "policy", "seeds"] + columns
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for key in keys:
            recs = groups[key]
            _, env, subject, model, label, _ = key
            cells = [env.split("/")[-1], subject, model or "same", label, str(len(recs))]
            cells += [aggregate([r["metrics"].get(m) for r in recs]) for m in columns]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def population_aggregate(per_subject: Sequence[Sequence[Any]]) -> str:
    """``median [min, max]`` over subjects of each subject's mean over seeds; booleans as ``k/n`` true.

    ``per_subject`` holds one list of seed values per subject. Which end of the range is the worst
    depends on the metric (the largest error, the lowest fatigue state), so both are shown.
    ``-`` if no subject has a value; ``(m/n)`` appended when only ``m`` of the ``n`` subjects have one.
    """
    flat = [v for values in per_subject for v in values]
    if flat and all(isinstance(v, bool) for v in flat):
        return f"{sum(flat)}/{len(flat)}"
    means = [float(np.mean(nums)) for nums in map(_numbers, per_subject) if nums]
    if not means:
        return "-"
    text = f"{format_value(float(np.median(means)))} [{format_value(min(means))}, {format_value(max(means))}]"
    if len(means) < len(per_subject):
        text += f" ({len(means)}/{len(per_subject)})"
    return text


PopulationKey = tuple[str, str, str, str, str]
"""``(task, sweep, env, model subject or "", policy label)``."""


def population_groups(records: Sequence[Mapping[str, Any]]
                      ) -> dict[PopulationKey, dict[str, list[Mapping[str, Any]]]]:
    """Key -> subject -> its records (seeds), for the keys whose runs cover at least two subjects."""
    groups: dict[PopulationKey, dict[str, list[Mapping[str, Any]]]] = defaultdict(lambda: defaultdict(list))
    for rec in records:
        spec = rec["spec"]
        key = (rec["task"], spec["sweep"], spec["env"], rec.get("model_subject") or "", spec["policy"]["label"])
        groups[key][rec["subject"]].append(rec)
    return {k: dict(v) for k, v in groups.items() if len(v) > 1}


def subject_means(by_subject: Mapping[str, Sequence[Mapping[str, Any]]], metric: str) -> dict[str, float]:
    """Subject -> the mean over its seeds of ``metric`` (subjects without a finite value left out)."""
    means = {}
    for subject, recs in by_subject.items():
        nums = _numbers([r["metrics"].get(metric) for r in recs])
        if nums:
            means[subject] = float(np.mean(nums))
    return means


def population_table(records: Sequence[Mapping[str, Any]], metric_names: Sequence[str]) -> list[str]:
    """Markdown lines: per task, one row per sweep x env x model subject x policy run on >= 2 subjects.

    Each cell is :func:`population_aggregate` over the row's subjects (each subject first averaged
    over its seeds). A model subject ``same`` is each plant's own subject. Empty if no policy of a
    sweep ran on more than one subject.
    """
    groups = population_groups(records)
    lines: list[str] = []
    for task in dict.fromkeys(k[0] for k in groups):
        keys = [k for k in groups if k[0] == task]
        columns = [m for m in metric_names
                   if any(m in r["metrics"] for k in keys for recs in groups[k].values() for r in recs)]
        header = ["sweep", "env", "model subject", "policy", "subjects"] + columns
        lines += [f"### {task}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for key in keys:
            by_subject = groups[key]
            _, sweep, env, model, label = key
            cells = [sweep, env.split("/")[-1], model or "same", label, str(len(by_subject))]
            cells += [population_aggregate([[r["metrics"].get(m) for r in recs] for recs in by_subject.values()])
                      for m in columns]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def write_summary(out_dir: Path, config: Any, result: Any, figures: Sequence[Path],
                  conventions: Mapping[str, str]) -> Path:
    """Write ``summary.md`` for an experiment result; returns its path."""
    from .. import __version__

    out_dir = Path(out_dir)
    lines = [f"# {config.name}", ""]
    if config.description:
        lines += [config.description.strip(), ""]
    lines += [f"fes-gym {__version__}: {len(result.records)} runs ({len(result.ran)} simulated now, "
              f"{len(result.reused)} reused from an earlier call), {len(result.skipped)} skipped, "
              f"{len(result.failed)} failed. Full results: `results.csv`, `results.json`; "
              "per run: `runs/<run>/trajectory.npz`, `metrics.json`.", ""]
    if result.records:
        lines += ["## Results", "", "Mean ± std over seeds (`-`: does not apply, e.g. no solve times for a "
                  "non-optimizing controller; `(m/n)`: only m of n seeds have a value).", ""]
        lines += summary_table(result.records, config.summary_metrics)
        population = population_table(result.records, config.summary_metrics)
        if population:
            lines += ["## Population", "", "Per policy run on several subjects in one sweep: median [min, max] over "
                      "the subjects of each subject's mean over seeds (`(m/n)`: only m of n subjects have a "
                      "value).", ""] + population
    from .allocation_front import front_section

    lines += front_section(result.records)
    terminated = [r for r in result.records if r["metrics"].get("terminated")]
    if terminated:
        lines += ["## Terminated runs", ""]
        lines += [f"- `{r['run_id']}` at t = {format_value(r['metrics'].get('episode_time_s') or 0)} s: "
                  f"{r.get('termination_reason') or 'terminated'}" for r in terminated]
        lines.append("")
    if result.skipped or result.failed:
        lines += ["## Not run", ""]
        lines += [f"- skipped `{s['policy']}` in sweep `{s['sweep']}`"
                  + (f" on `{s['env']}`" if s.get("env") else "") + f": {s['reason']}" for s in result.skipped]
        lines += [f"- failed `{f['run_id']}`: {f['error']}" for f in result.failed]
        lines.append("")
    lines += ["## Conventions", ""] + [f"- {k}: {v}" for k, v in conventions.items()] + [""]
    if figures:
        lines += ["## Plots", ""]
        for path in figures:
            rel = Path(os.path.relpath(path, out_dir)).as_posix()
            lines += [f"![{path.stem}]({rel})", ""]
    path = out_dir / "summary.md"
    rs.write_text(path, "\n".join(lines))
    return path

