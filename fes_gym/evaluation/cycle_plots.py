"""The FES cycle's comparison figure (the cycle record's ``plots`` entry).

Panels: cadence and its reference (RPM); rider power and its target (W); motor current (A); pulse
width (us, the largest of the six muscles); then one small panel of fatigue ``mu`` per muscle.
Split crank: right side solid, left side dashed. Cadence, power and current are drawn as centred
moving averages over two crank revolutions at the nominal cadence (2.4 s at 50 RPM, the filter of
Table 3-2: it removes the crank-angle ripple that would hide the trend), the pulse width as its
trailing running maximum over one revolution (about the per-region maximum that Cousin plots); the
dotted vertical line is the FES start.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..units import RAD_S_PER_RPM
from .plots import finish_figure, line_label, varying_labels

SMOOTH_S = 1.0  # s: smoothing window when the cadence reference is zero throughout
MUSCLE_NAMES = ("RQ", "RH", "RG", "LQ", "LH", "LG")  # fes_gym.plants.cycle.MUSCLES


def _moving_average(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving average over ``n`` samples (shorter windows at the ends)."""
    n = min(n, x.size)
    if n <= 1:
        return x
    kernel = np.ones(n)
    return np.convolve(x, kernel, mode="same") / np.convolve(np.ones_like(x), kernel, mode="same")


def _revolution_samples(traj: Mapping[str, np.ndarray]) -> int:
    """Samples of one crank revolution at the largest cadence reference (``SMOOTH_S`` if it is 0)."""
    dt = float(np.asarray(traj["dt"]))
    peak = float(np.max(traj["cadence_reference"], initial=0.0))
    period = 2.0 * np.pi / peak if peak > 0 else SMOOTH_S
    return max(1, int(round(period / dt)))


def plot_cycle_group(path: Path, task: str, subject: str, recs: Sequence[Mapping[str, Any]],
                     trajs: Sequence[Mapping[str, np.ndarray]]) -> Path:
    """Write the comparison figure of the cycle runs of one subject x task to ``path`` (module docstring)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from scipy.ndimage import maximum_filter1d

    varying = varying_labels(recs)
    fig = Figure(figsize=(10, 11.5), layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(5, 6, height_ratios=[1, 1, 1, 1, 0.8])
    top = fig.add_subplot(grid[0, :])
    names = ("cadence", "power", "motor", "pw")
    axes = {"cadence": top, **{n: fig.add_subplot(grid[i, :], sharex=top) for i, n in enumerate(names[1:], 1)}}
    fatigue = [fig.add_subplot(grid[4, m]) for m in range(6)]
    longest = max(range(len(trajs)), key=lambda i: len(trajs[i]["time"]))
    ref = trajs[longest]
    axes["cadence"].plot(ref["time"], ref["cadence_reference"] / RAD_S_PER_RPM, "k--", lw=1.2, label="reference", zorder=5)
    if "rider_power_reference_W" in ref:
        axes["power"].plot(ref["time"], ref["rider_power_reference_W"], "k--", lw=1.2, label="target", zorder=5)
    for rec, traj in zip(recs, trajs):
        label = line_label(rec, varying)
        t = traj["time"]
        n = _revolution_samples(traj)  # one revolution; averages span two
        split = "cadence_R" in traj  # the split crank records a cadence per side
        sides = (("_R", "-"), ("_L", "--")) if split else (("", "-"),)
        color = None
        for suffix, style in sides:
            (line,) = axes["cadence"].plot(t, _moving_average(traj[f"cadence{suffix}"] / RAD_S_PER_RPM, 2 * n), style, color=color,
                                           lw=1.0, label=label if suffix in ("", "_R") else None)
            color = line.get_color()
            axes["motor"].plot(t[1:], _moving_average(traj[f"motor_current{suffix}"][1:], 2 * n), style, color=color, lw=0.9)
        axes["power"].plot(t[1:], _moving_average(traj["rider_power_W"][1:], 2 * n), color=color, lw=0.9)
        pw = np.asarray(traj["pulse_width"], dtype=float)[1:].max(axis=1)
        axes["pw"].plot(t[1:], maximum_filter1d(pw, n, origin=(n - 1) // 2), color=color, lw=0.9)
        mu = np.asarray(traj["fatigue"], dtype=float)
        for m, ax in enumerate(fatigue):
            ax.plot(t, mu[:, m], color=color, lw=1.0)
        on = np.flatnonzero(np.asarray(traj.get("fes_enabled", []), dtype=bool))
        if on.size:
            for ax in axes.values():
                ax.axvline(t[on[0]], color="0.6", ls=":", lw=0.8)
        if rec["metrics"].get("terminated"):
            axes["cadence"].axvline(t[-1], color=color, ls=":", lw=1.0)
    split_note = " (R solid, L dashed)" if any("cadence_R" in t for t in trajs) else ""
    axes["cadence"].set_ylabel(f"cadence (RPM){split_note}")
    axes["power"].set_ylabel("rider power (W)")
    axes["motor"].set_ylabel(f"motor current (A){split_note}")
    axes["pw"].set_ylabel("pulse width (us), max of 6")
    axes["pw"].set_xlabel("time (s); cadence, power, current: two-revolution moving average; pulse width: "
                          "one-revolution running max")
    for m, ax in enumerate(fatigue):
        ax.set_title(MUSCLE_NAMES[m], fontsize=9)
        ax.set_ylim(0.0, 1.05)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
        if m:
            ax.tick_params(labelleft=False)
    fatigue[0].set_ylabel("fatigue mu")
    fatigue[0].set_xlabel("time (s)", fontsize=8)
    return finish_figure(fig, axes.values(), axes["cadence"], f"{task} - rider {subject}", recs, path)
