"""PNG figures comparing the policies: one figure per plant x subject x task, and one per task of the
distribution over subjects where a sweep ran a policy on several (:func:`plot_populations`).

Each plant record's ``plots`` entry draws its figures (:mod:`.knee_plots`, :mod:`.cycle_plots`):
``plot(path, task, subject, records, trajectories) -> path``. Each line is the lowest seed of one
(sweep, env, policy, model subject); the legend names whatever varies within the figure. The
figures use matplotlib's Agg canvas directly, so no display or global backend is touched.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..registry import load_entry, plant_of_env
from . import results as rs


def line_label(rec: Mapping[str, Any], varying: set[str]) -> str:
    spec = rec["spec"]
    label = spec["policy"]["label"]
    extra = []
    if "env" in varying:
        extra.append(spec["env"].split("/")[-1])
    if "model" in varying and rec.get("model_subject"):
        extra.append(f"model {rec['model_subject']}")
    if "sweep" in varying:
        extra.append(spec["sweep"])
    return f"{label} ({', '.join(extra)})" if extra else label


def figure_groups(records: Sequence[Mapping[str, Any]]) -> dict[tuple[str, str, str], list[Mapping[str, Any]]]:
    """(plant, task, subject) -> the lowest-seed record of each line."""
    lines: dict[tuple, Mapping[str, Any]] = {}
    for rec in records:
        spec = rec["spec"]
        key = (plant_of_env(spec["env"]).name, rec["task"], rec["subject"], spec["sweep"], spec["env"],
               spec["policy"]["label"], rec.get("model_subject"))
        if key not in lines or spec["seed"] < lines[key]["spec"]["seed"]:
            lines[key] = rec
    groups: dict[tuple[str, str, str], list] = defaultdict(list)
    for key, rec in lines.items():
        groups[key[:3]].append(rec)
    return groups


def varying_labels(recs: Sequence[Mapping[str, Any]]) -> set[str]:
    """What distinguishes the lines of one figure (for their labels)."""
    varying = {name for name, get in (("env", lambda r: r["spec"]["env"]), ("model", lambda r: r.get("model_subject")))
               if len({get(r) for r in recs}) > 1}
    if len({line_label(r, varying) for r in recs}) < len(recs):  # same policy from several sweeps
        varying.add("sweep")
    return varying


def finish_figure(fig: Any, axes: Any, legend_ax: Any, title: str, recs: Sequence[Mapping[str, Any]],
                  path: Path) -> Path:
    """Grid every axis, the legend on ``legend_ax``, the title with the runs' seeds (and a note when a
    run terminated, drawn dotted), then save."""
    for ax in axes:
        ax.grid(True, alpha=0.3)
    legend_ax.legend(loc="best", fontsize=8)
    seeds = sorted({r["spec"]["seed"] for r in recs})
    ended = "; dotted: terminated" if any(r["metrics"].get("terminated") for r in recs) else ""
    fig.suptitle(f"{title} (seed {', '.join(map(str, seeds))}{ended})")
    return save_figure(fig, path)


def save_figure(fig: Any, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(path)
    return path


def plot_experiment(out_dir: Path, records: Sequence[Mapping[str, Any]]) -> list[Path]:
    """One figure per plant x subject x task under ``out_dir/plots`` (plants with a ``plots`` entry); the paths."""
    out_dir = Path(out_dir)
    paths = []
    for (_plant, task, subject), recs in sorted(figure_groups(records).items()):
        entry = plant_of_env(recs[0]["spec"]["env"]).plots
        if entry is None:
            continue
        trajs = [rs.load_trajectory(out_dir / "runs" / r["run_id"]) for r in recs]
        name = f"{rs.slug(task)}__{rs.slug(subject)}.png"
        paths.append(load_entry(entry)(out_dir / "plots" / name, task, subject, recs, trajs))
    return paths


def plot_populations(out_dir: Path, records: Sequence[Mapping[str, Any]], metric: str) -> list[Path]:
    """Per task with a population (:func:`.report.population_groups`): ``metric`` of each subject (its
    seed mean, one dot) and the median (a bar) per sweep x model subject x policy, to
    ``out_dir/plots/population__<task>.png``; the paths."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .report import population_groups, subject_means

    groups = population_groups(records)
    paths = []
    for task in dict.fromkeys(k[0] for k in groups):
        rows = [(f"{label}, model {model or 'same'} ({sweep})", subject_means(by_subject, metric))
                for (t, sweep, _env, model, label), by_subject in groups.items() if t == task]
        rows = [(name, means) for name, means in rows if means]
        if not rows:
            continue
        fig = Figure(figsize=(8, 0.5 * len(rows) + 1.4), layout="constrained")
        FigureCanvasAgg(fig)
        ax = fig.subplots()
        for y, (_name, means) in enumerate(rows):
            values = sorted(means.values())
            ax.plot(values, [y] * len(values), "o", color="C0", alpha=0.7)
            median = float(np.median(values))
            ax.plot([median, median], [y - 0.3, y + 0.3], color="C3", lw=2)
        ax.set_yticks(range(len(rows)), [name for name, _ in rows], fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel(f"{metric} (one dot per subject, bar: median)")
        ax.grid(True, axis="x", alpha=0.3)
        fig.suptitle(f"{task}: distribution over subjects")
        paths.append(save_figure(fig, Path(out_dir) / "plots" / f"population__{rs.slug(task)}.png"))
    return paths
