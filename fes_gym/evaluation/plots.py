"""PNG figures comparing the policies: one figure per plant subject x task.

Panels (shared time axis): shank angle ``theta`` and its reference (deg); normalized stimulation;
motor current (A, only if a run has a motor); fatigue ``mu``. Each line is the lowest seed of one
(sweep, env, policy, model subject); the legend names whatever varies within the figure. Uses
matplotlib's Agg canvas directly, so no display or global backend is touched.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from . import results as rs
from .metrics import RAD2DEG


def _line_label(rec: Mapping[str, Any], varying: set[str]) -> str:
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


def _figure_groups(records: Sequence[Mapping[str, Any]]) -> dict[tuple[str, str], list[Mapping[str, Any]]]:
    """(task, subject) -> the lowest-seed record of each line."""
    lines: dict[tuple, Mapping[str, Any]] = {}
    for rec in records:
        spec = rec["spec"]
        key = (rec["task"], rec["subject"], spec["sweep"], spec["env"], spec["policy"]["label"], rec.get("model_subject"))
        if key not in lines or spec["seed"] < lines[key]["spec"]["seed"]:
            lines[key] = rec
    groups: dict[tuple[str, str], list] = defaultdict(list)
    for key, rec in lines.items():
        groups[key[:2]].append(rec)
    return groups


def plot_group(path: Path, task: str, subject: str, recs: Sequence[Mapping[str, Any]],
               trajs: Sequence[Mapping[str, np.ndarray]]) -> Path:
    """Write the comparison figure of one subject x task to ``path``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    varying = {name for name, get in (("env", lambda r: r["spec"]["env"]), ("model", lambda r: r.get("model_subject")))
               if len({get(r) for r in recs}) > 1}
    if len({_line_label(r, varying) for r in recs}) < len(recs):  # same policy from several sweeps
        varying.add("sweep")
    has_motor = any(np.any(t.get("motor_current", np.zeros(1)) != 0) or "Hybrid" in r["spec"]["env"]
                    for r, t in zip(recs, trajs))
    panels = ["angle", "stimulation"] + (["motor"] if has_motor else []) + ["fatigue"]
    fig = Figure(figsize=(9, 2.2 * len(panels) + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    axes = dict(zip(panels, fig.subplots(len(panels), 1, sharex=True)))
    longest = max(range(len(trajs)), key=lambda i: len(trajs[i]["time"]))
    ref = trajs[longest]
    axes["angle"].plot(ref["time"], ref["reference"] * RAD2DEG, "k--", lw=1.2, label="reference", zorder=5)
    for rec, traj in zip(recs, trajs):
        label = _line_label(rec, varying)
        t = traj["time"]
        (line,) = axes["angle"].plot(t, traj["angle"] * RAD2DEG, lw=1.0, label=label)
        color = line.get_color()
        # Inputs at sample k were applied over (t_{k-1}, t_k]: draw them as steps ending at t_k.
        axes["stimulation"].step(t[1:], traj["stimulation"][1:], where="pre", color=color, lw=0.9)
        if has_motor:
            axes["motor"].step(t[1:], traj["motor_current"][1:], where="pre", color=color, lw=0.9)
        axes["fatigue"].plot(t, traj["fatigue"], color=color, lw=1.0)
        if rec["metrics"].get("terminated"):
            axes["angle"].axvline(t[-1], color=color, ls=":", lw=1.0)
    axes["angle"].set_ylabel("theta (deg)")
    axes["stimulation"].set_ylabel("stimulation (norm.)")
    axes["stimulation"].set_ylim(-0.05, 1.05)
    if has_motor:
        axes["motor"].set_ylabel("motor current (A)")
    axes["fatigue"].set_ylabel("fatigue mu")
    axes["fatigue"].set_ylim(0.0, 1.05)
    axes[panels[-1]].set_xlabel("time (s)")
    for ax in axes.values():
        ax.grid(True, alpha=0.3)
    axes["angle"].legend(loc="best", fontsize=8)
    seeds = sorted({r["spec"]["seed"] for r in recs})
    ended = "; dotted: terminated" if any(r["metrics"].get("terminated") for r in recs) else ""
    fig.suptitle(f"{task} - plant {subject} (seed {', '.join(map(str, seeds))}{ended})")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(path)
    return path


def plot_experiment(out_dir: Path, records: Sequence[Mapping[str, Any]]) -> list[Path]:
    """One figure per subject x task under ``out_dir/plots``; returns the paths."""
    out_dir = Path(out_dir)
    paths = []
    for (task, subject), recs in sorted(_figure_groups(records).items()):
        trajs = [rs.load_trajectory(out_dir / "runs" / r["run_id"]) for r in recs]
        name = f"{rs.slug(task)}__{rs.slug(subject)}.png"
        paths.append(plot_group(out_dir / "plots" / name, task, subject, recs, trajs))
    return paths

