"""PNG figures comparing the policies: one figure per plant subject x task.

Knee runs, panels on a shared time axis: shank angle ``theta`` and its reference (deg); normalized
stimulation; motor current (A, only if a run has a motor); fatigue ``mu``.

Cycle runs (:func:`plot_cycle_group`): cadence and its reference (RPM); rider power and its target
(W); motor current (A); pulse width (us, the largest of the six muscles); then one small panel of
fatigue ``mu`` per muscle. Split crank: right side solid, left side dashed. Cadence, power and
current are drawn as centred moving averages over two crank revolutions at the nominal cadence
(2.4 s at 50 RPM, the filter of Table 3-2: it removes the crank-angle ripple that would hide the
trend), the pulse width as its trailing running maximum over one revolution (about the per-region
maximum that Cousin plots); the dotted vertical line is the FES start.

Each line is the lowest seed of one (sweep, env, policy, model subject); the legend names whatever
varies within the figure. Uses matplotlib's Agg canvas directly, so no display or global backend
is touched.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from . import results as rs
from .metrics import RAD2DEG, RPM, trajectory_kind

SMOOTH_S = 1.0  # s: cycle-plot smoothing window when the cadence reference is zero throughout
MUSCLE_NAMES = ("RQ", "RH", "RG", "LQ", "LH", "LG")  # fes_gym.plants.cycle.MUSCLES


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


def _varying(recs: Sequence[Mapping[str, Any]]) -> set[str]:
    """What distinguishes the lines of one figure (for their labels)."""
    varying = {name for name, get in (("env", lambda r: r["spec"]["env"]), ("model", lambda r: r.get("model_subject")))
               if len({get(r) for r in recs}) > 1}
    if len({_line_label(r, varying) for r in recs}) < len(recs):  # same policy from several sweeps
        varying.add("sweep")
    return varying


def _save(fig: Any, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(path)
    return path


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
    """Write the comparison figure of cycle runs of one subject x task to ``path`` (module docstring)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from scipy.ndimage import maximum_filter1d

    varying = _varying(recs)
    fig = Figure(figsize=(10, 11.5), layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(5, 6, height_ratios=[1, 1, 1, 1, 0.8])
    top = fig.add_subplot(grid[0, :])
    names = ("cadence", "power", "motor", "pw")
    axes = {"cadence": top, **{n: fig.add_subplot(grid[i, :], sharex=top) for i, n in enumerate(names[1:], 1)}}
    fatigue = [fig.add_subplot(grid[4, m]) for m in range(6)]
    longest = max(range(len(trajs)), key=lambda i: len(trajs[i]["time"]))
    ref = trajs[longest]
    axes["cadence"].plot(ref["time"], ref["cadence_reference"] / RPM, "k--", lw=1.2, label="reference", zorder=5)
    if "rider_power_reference_W" in ref:
        axes["power"].plot(ref["time"], ref["rider_power_reference_W"], "k--", lw=1.2, label="target", zorder=5)
    for rec, traj in zip(recs, trajs):
        label = _line_label(rec, varying)
        t = traj["time"]
        n = _revolution_samples(traj)  # one revolution; averages span two
        split = trajectory_kind(traj) == "split_cycle"
        sides = (("_R", "-"), ("_L", "--")) if split else (("", "-"),)
        color = None
        for suffix, style in sides:
            (line,) = axes["cadence"].plot(t, _moving_average(traj[f"cadence{suffix}"] / RPM, 2 * n), style, color=color,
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
    split_note = " (R solid, L dashed)" if any(trajectory_kind(t) == "split_cycle" for t in trajs) else ""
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
    for ax in axes.values():
        ax.grid(True, alpha=0.3)
    axes["cadence"].legend(loc="best", fontsize=8)
    seeds = sorted({r["spec"]["seed"] for r in recs})
    ended = "; dotted: terminated" if any(r["metrics"].get("terminated") for r in recs) else ""
    fig.suptitle(f"{task} - rider {subject} (seed {', '.join(map(str, seeds))}{ended})")
    return _save(fig, path)


def plot_group(path: Path, task: str, subject: str, recs: Sequence[Mapping[str, Any]],
               trajs: Sequence[Mapping[str, np.ndarray]]) -> Path:
    """Write the comparison figure of one subject x task to ``path`` (cycle runs: :func:`plot_cycle_group`)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if trajs and trajectory_kind(trajs[0]) != "knee":
        return plot_cycle_group(path, task, subject, recs, trajs)
    varying = _varying(recs)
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
    return _save(fig, path)


def plot_experiment(out_dir: Path, records: Sequence[Mapping[str, Any]]) -> list[Path]:
    """One figure per subject x task under ``out_dir/plots``; returns the paths."""
    out_dir = Path(out_dir)
    paths = []
    for (task, subject), recs in sorted(_figure_groups(records).items()):
        trajs = [rs.load_trajectory(out_dir / "runs" / r["run_id"]) for r in recs]
        name = f"{rs.slug(task)}__{rs.slug(subject)}.png"
        paths.append(plot_group(out_dir / "plots" / name, task, subject, recs, trajs))
    return paths

