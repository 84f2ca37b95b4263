"""The allocation front: motor energy against final fatigue reserve at fixed tracking bounds (issue 10).

An experiment whose runs include the ``optimal_allocation`` ORACLE (records with
``policy_stats["oracle"]``) traces, per env, task, subject and tracking bound, the least motor
energy that keeps ``|e| <= bound`` after the rise and ends with a given reserve ``mu(T)``. The oracle
knows the plant: the front is a limit no real controller reaches, so every other policy's distance
to it is what its allocation leaves on the table.

Placing a policy: its tracking is ``ss_max_abs_error_deg`` (the largest ``|e|`` after the rise, the
task's ``ss_window``) and its reserve ``final_fatigue``. It is compared with the front of the
tightest traced bound it meets, at its own reserve: ``excess = E / E_front(mu) - 1``.
``E_front`` interpolates the oracle points linearly in ``mu`` (above the convex front, so the excess
is not overstated); below the reserve of the free optimum it is the free optimum (the reserve
constraint is inactive there); beyond the largest traced reserve it is unknown. A policy that meets
no traced bound gets no excess (the table says so).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import results as rs
from .report import format_value

TRACKING_METRIC = "ss_max_abs_error_deg"
FRONT_METRICS = ("motor_energy_J", "final_fatigue", TRACKING_METRIC)
"""The metrics an experiment must compute for its front (config ``metrics``)."""
BOUND_TOLERANCE = 0.05
"""Relative slack on a bound when placing a policy: the oracle's own bound holds on its 0.02 s plan
grid and its replay lands up to a few per cent above it at the 0.01 s samples."""

GroupKey = tuple[str, str, str]
"""``(env, task, subject)``."""


@dataclass(frozen=True)
class Front:
    """The oracle's points of one group and bound, sorted by reserve (``reserve``, ``energy_J``)."""

    bound_deg: float
    reserve: np.ndarray
    energy_J: np.ndarray

    def energy_at(self, reserve: float) -> float | None:
        """Least motor energy (J) that ends with ``reserve`` (interpolated; ``None`` beyond the front)."""
        if reserve > self.reserve[-1] + 1e-6:
            return None
        if reserve <= self.reserve[0]:
            return float(self.energy_J[0])
        return float(np.interp(reserve, self.reserve, self.energy_J))


def is_oracle(rec: Mapping[str, Any]) -> bool:
    return bool(rec.get("policy_stats", {}).get("oracle"))


def _key(rec: Mapping[str, Any]) -> GroupKey:
    return rec["spec"]["env"], rec["task"], rec["subject"]


def _number(rec: Mapping[str, Any], metric: str) -> float | None:
    v = rec["metrics"].get(metric)
    return float(v) if isinstance(v, (int, float)) and np.isfinite(v) else None


def fronts(records: Sequence[Mapping[str, Any]]) -> dict[GroupKey, list[Front]]:
    """Group -> its fronts by bound (ascending), from the oracle records that solved.

    A front keeps its Pareto points only: an oracle point with more energy and no more reserve than
    another one of the same bound is dominated and left out.
    """
    points: dict[GroupKey, dict[float, list[tuple[float, float]]]] = defaultdict(lambda: defaultdict(list))
    for rec in records:
        stats = rec.get("policy_stats", {})
        if not is_oracle(rec) or not stats.get("ocp_success"):
            continue
        mu, energy = _number(rec, "final_fatigue"), _number(rec, "motor_energy_J")
        if mu is not None and energy is not None:
            points[_key(rec)][float(stats["bound_deg"])].append((mu, energy))
    out: dict[GroupKey, list[Front]] = {}
    for key, by_bound in points.items():
        out[key] = []
        for bound in sorted(by_bound):
            kept: list[tuple[float, float]] = []
            for mu, energy in sorted(by_bound[bound], key=lambda p: (-p[0], p[1])):
                if not kept or energy < kept[-1][1]:
                    kept.append((mu, energy))
            kept.reverse()
            out[key].append(Front(bound, np.array([p[0] for p in kept]), np.array([p[1] for p in kept])))
    return out


@dataclass(frozen=True)
class Placement:
    """One policy run placed against the front of its group."""

    record: Mapping[str, Any]
    tracking_deg: float | None
    reserve: float | None
    energy_J: float | None
    bound_deg: float | None
    front_J: float | None

    @property
    def excess(self) -> float | None:
        """``E / E_front - 1`` (``None`` where the run meets no traced bound or lies beyond the front)."""
        if self.energy_J is None or self.front_J is None or self.front_J <= 0:
            return None
        return self.energy_J / self.front_J - 1.0


def place(records: Sequence[Mapping[str, Any]]) -> list[Placement]:
    """Every non-oracle run of a group with a front, placed on it."""
    by_group = fronts(records)
    out = []
    for rec in records:
        key = _key(rec)
        if is_oracle(rec) or key not in by_group:
            continue
        tracking, mu, energy = (_number(rec, m) for m in (TRACKING_METRIC, "final_fatigue", "motor_energy_J"))
        met = [f for f in by_group[key] if tracking is not None and tracking <= f.bound_deg * (1 + BOUND_TOLERANCE)]
        front = met[0] if met else None
        front_J = front.energy_at(mu) if front is not None and mu is not None else None
        out.append(Placement(rec, tracking, mu, energy, front.bound_deg if front else None, front_J))
    return out


def _label(rec: Mapping[str, Any]) -> str:
    return str(rec["spec"]["policy"]["label"])


def front_section(records: Sequence[Mapping[str, Any]]) -> list[str]:
    """The summary's "Allocation front" section (empty without oracle runs)."""
    by_group = fronts(records)
    if not by_group:
        return []
    lines = ["## Allocation front", "",
             "ORACLE: `optimal_allocation` knows the plant, the whole task and the initial fatigue; its front "
             "is an upper bound no real controller can reach. Front: least motor energy (J) at each final "
             "reserve mu(T), per tracking bound |e| <= b after the rise.", ""]
    lines += ["| env | task | subject | bound (deg) | front: mu(T) -> motor energy (J) |", "|---|---|---|---|---|"]
    for (env, task, subject), fs in sorted(by_group.items()):
        for f in fs:
            pts = ", ".join(f"{mu:.2f} -> {format_value(e)}" for mu, e in zip(f.reserve, f.energy_J))
            lines.append(f"| {env.split('/')[-1]} | {task} | {subject} | {format_value(f.bound_deg)} | {pts} |")
    placements = place(records)
    if placements:
        lines += ["", "Policies on the front: tracking = max |e| after the rise (deg); compared with the front of "
                  f"the tightest bound they meet (within {BOUND_TOLERANCE:.0%}), at their own final reserve; "
                  "excess = motor energy / front - 1 (`-`: meets no traced bound, or a reserve beyond the traced "
                  "front).", "",
                  "| task | subject | policy | tracking (deg) | bound (deg) | mu(T) | motor energy (J) | front (J) | excess |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for p in sorted(placements, key=lambda p: (p.record["task"], p.record["subject"], _label(p.record))):
            cells = [p.record["task"], p.record["subject"], _label(p.record)]
            cells += [format_value(v) if v is not None else "-"
                      for v in (p.tracking_deg, p.bound_deg, p.reserve, p.energy_J, p.front_J)]
            cells.append(f"{100 * p.excess:+.1f} %" if p.excess is not None else "-")
            lines.append("| " + " | ".join(str(c) for c in cells) + " |")
        lines += _median_table(placements)
    lines.append("")
    return lines


def _median_table(placements: Sequence[Placement]) -> list[str]:
    groups: dict[tuple[str, str], list[Placement]] = defaultdict(list)
    for p in placements:
        groups[(p.record["task"], _label(p.record))].append(p)
    lines = ["", "Per task and policy, over subjects: median [min, max] excess over the front, and on how many "
             "subjects it meets a traced bound.", "",
             "| task | policy | excess | meets a bound |", "|---|---|---|---|"]
    for (task, label), ps in sorted(groups.items()):
        ex = [p.excess for p in ps if p.excess is not None]
        text = (f"{100 * float(np.median(ex)):+.1f} % [{100 * min(ex):+.1f}, {100 * max(ex):+.1f}]" if ex else "-")
        lines.append(f"| {task} | {label} | {text} | {sum(p.bound_deg is not None for p in ps)}/{len(ps)} |")
    return lines


def plot_fronts(out_dir: Path, records: Sequence[Mapping[str, Any]]) -> list[Path]:
    """Per task and bound: each subject's front (a line) and the policies that meet the bound (markers),
    to ``out_dir/plots/front__<task>__<bound>deg.png``; the paths."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .plots import save_figure

    by_group = fronts(records)
    placements = place(records)
    panels: dict[tuple[str, float], list[tuple[str, Front]]] = defaultdict(list)
    for (_env, task, subject), fs in by_group.items():
        for f in fs:
            panels[(task, f.bound_deg)].append((subject, f))
    labels = sorted({_label(p.record) for p in placements})
    markers = "osD^v<>pP*Xh"
    paths = []
    for (task, bound), subject_fronts in sorted(panels.items()):
        fig = Figure(figsize=(9.5, 6), layout="constrained")
        FigureCanvasAgg(fig)
        ax = fig.subplots()
        subjects = sorted(s for s, _ in subject_fronts)
        colors = {s: f"C{i % 10}" for i, s in enumerate(subjects)}
        for subject, f in sorted(subject_fronts, key=lambda sf: sf[0]):
            ax.plot(f.reserve, f.energy_J, ".-", color=colors[subject], lw=1.5, label=f"front {subject}")
        for i, label in enumerate(labels):
            for p in placements:
                if (_label(p.record) == label and p.record["task"] == task and p.bound_deg == bound
                        and p.reserve is not None and p.energy_J is not None):
                    ax.plot(p.reserve, p.energy_J, markers[i % len(markers)], color=colors.get(p.record["subject"], "k"),
                            mfc="none", ms=8)
            ax.plot([], [], markers[i % len(markers)], color="k", mfc="none", label=label)
        ax.set_xlabel("final fatigue reserve mu(T)")
        ax.set_ylabel("motor electrical energy (J)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2, loc="upper left")
        fig.suptitle(f"{task}: allocation front at |e| <= {bound:g} deg after the rise\n"
                     "lines: ORACLE optimal_allocation (an upper bound: it knows the plant); "
                     "markers: policies meeting the bound, colour = subject", fontsize=8)
        paths.append(save_figure(fig, Path(out_dir) / "plots" / f"front__{rs.slug(task)}__{bound:g}deg.png"))
    return paths
