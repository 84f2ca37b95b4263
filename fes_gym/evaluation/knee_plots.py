"""The knee rig's comparison figure (the knee record's ``plots`` entry).

Panels on a shared time axis: shank angle ``theta`` and its reference (deg); normalized
stimulation; motor current (A, only if a run has a motor); fatigue ``mu``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..units import DEG_PER_RAD
from .plots import finish_figure, line_label, varying_labels


def plot_knee_group(path: Path, task: str, subject: str, recs: Sequence[Mapping[str, Any]],
               trajs: Sequence[Mapping[str, np.ndarray]]) -> Path:
    """Write the comparison figure of the knee runs of one subject x task to ``path`` (module docstring)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    varying = varying_labels(recs)
    # A hybrid rig has a second action channel (the motor); draw its current even when it stayed at 0.
    has_motor = any(np.any(t.get("motor_current", np.zeros(1)) != 0) or np.shape(t["action"])[-1] > 1 for t in trajs)
    panels = ["angle", "stimulation"] + (["motor"] if has_motor else []) + ["fatigue"]
    fig = Figure(figsize=(9, 2.2 * len(panels) + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    axes = dict(zip(panels, fig.subplots(len(panels), 1, sharex=True)))
    longest = max(range(len(trajs)), key=lambda i: len(trajs[i]["time"]))
    ref = trajs[longest]
    axes["angle"].plot(ref["time"], ref["reference"] * DEG_PER_RAD, "k--", lw=1.2, label="reference", zorder=5)
    for rec, traj in zip(recs, trajs):
        label = line_label(rec, varying)
        t = traj["time"]
        (line,) = axes["angle"].plot(t, traj["angle"] * DEG_PER_RAD, lw=1.0, label=label)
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
    return finish_figure(fig, axes.values(), axes["angle"], f"{task} - plant {subject}", recs, path)
