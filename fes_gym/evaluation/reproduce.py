"""Reproduction of the dissertations' experiments: seed 000 (Kirsch 2016, knee, ch. 3-6) and seed
001 (Cousin 2019, FES cycling, ch. 3-6).

``fes-gym reproduce`` runs every experiment config of the reproduce folder through the harness
(:func:`~fes_gym.evaluation.run_experiment`, so finished runs are reused) and writes
``REPRODUCTION.md``: per experiment, the dissertation's printed number (marked experiment or
simulation, with its table or figure) beside ours, the difference, and an explanation for each
difference. The printed numbers and the explanations live in each config's ``paper`` section
(schema: :mod:`.paper`); our numbers are read from the run results only (:mod:`.acceptance`), and
from the stored results of the section's analyses, computations that are not env episodes
(:mod:`.reproduce_analyses`). Configs and parts: :mod:`.reproduce_configs`; rendering:
:mod:`.reproduce_report`. A section marked ``opt_in`` (a long computation) runs only when named by
``only``; otherwise its stored results are reported.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

from ..errors import ConfigError
from . import results as rs
from .acceptance import check_acceptance, derived_values, row_values, subject_means
from .executors import Executor
from .paper import DERIVED_METRICS, PaperRow, PaperSection, parse_paper_section
from .reproduce_analyses import run_analysis, stored_analysis
from .reproduce_configs import (
    PARTS,
    REPORT_FILE,
    ReproductionPart,
    default_reproduce_dir,
    load_reproduction,
    reproduction_configs,
)
from .reproduce_report import ExperimentReport, render_experiment, render_reproduction
from .runner import default_log, plan, run_experiment


@dataclass
class ReproductionResult:
    """What :func:`run_reproduction` did: the per-experiment reports and the files written."""

    reports: list[ExperimentReport]
    report_paths: list[Path]
    wall_s: float

    def checks(self, outcome: bool | None) -> list[str]:
        """Acceptance claims with this outcome (``False``: fails, ``None``: no results yet), as
        ``experiment: quantity``."""
        return [f"{r.name}: {row.quantity}" for r in self.reports for row, ok, _ in r.acceptance() if ok is outcome]


def _stored_report(name: str, cfg: Any, path: Path, out: Path, part: str) -> ExperimentReport:
    """The report of an experiment from its stored runs and analyses (nothing is simulated)."""
    records, missing = [], []
    if cfg.sweeps:
        the_plan = plan(cfg, log=lambda msg: None)
        the_plan.envs.close()
        for spec in the_plan.runs:
            record = rs.read_record(out / "runs" / spec.run_id)
            if record is not None and record.get("spec") == spec.sim_spec():
                records.append(record)
            else:
                missing.append(spec.run_id)
    for a in cfg.paper.analyses:
        stored = stored_analysis(a, out)
        if stored is not None:
            records.append(stored)
        else:
            missing.append(a.run_id)
    return ExperimentReport(name=name, config=cfg, records=records, config_path=path, out_dir=out, missing=missing,
                            part=part)


def _with_derived(report: ExperimentReport, out: Path) -> ExperimentReport:
    """``report`` with the derived values of its runs stored under ``out``."""
    for rec in report.records:
        if "analysis" in rec["spec"]:
            continue
        run_dir = out / "runs" / rec["run_id"]
        values = derived_values(report.config.paper, rec, partial(rs.load_trajectory, run_dir))
        if values:
            report.derived[rec["run_id"]] = values
    return report


def run_reproduction(out_dir: str | Path | None = None, *, configs: str | Path | None = None,
                     only: Sequence[str] | None = None, force: bool = False, progress: bool = True,
                     plots: bool = True, report_paths: Sequence[str | Path] | None = None,
                     log: Callable[[str], None] | None = None, executor: Executor | None = None) -> ReproductionResult:
    """Run the reproduce configs (or only some) and write ``REPRODUCTION.md``.

    Args:
        out_dir: results folder; each experiment in ``out_dir/<name>`` (default ``results/reproduce``).
        configs: folder of the reproduce configs (default :func:`default_reproduce_dir`).
        only: experiment names to run; the report still covers every config, from the stored runs
            of the others (runs that are missing are listed as such). ``None``: every config but
            the opt-in ones.
        force: rerun finished runs.
        progress, plots: as for :func:`~fes_gym.evaluation.run_experiment`.
        report_paths: where to write the report besides ``out_dir/REPRODUCTION.md``. Default: nowhere
            else when ``out_dir`` is given; otherwise, with the default ``configs`` of a git checkout
            that is the working directory, also the checkout's ``REPRODUCTION.md`` (an installed
            package, or a checkout run from another folder, is never written).
        log: skip and failure messages (stderr by default).
        executor: where the runs execute (:mod:`.executors`), shared by the experiments; ``None``: here.
            Analyses always run here, one after the other.

    Runs and analyses that raise are recorded as failed (the report says so) rather than stopping
    the others.
    """
    log = log or default_log
    config_dir = Path(configs) if configs is not None else default_reproduce_dir()
    parts = reproduction_configs(config_dir)
    files = {name: path for name, (_, path) in parts.items()}
    selected = list(files) if not only else list(dict.fromkeys(only))
    unknown = [n for n in selected if n not in files]
    if unknown:
        raise ConfigError(f"--only: unknown experiment(s) {unknown}; available: {list(files)}")
    out = Path(out_dir) if out_dir is not None else Path("results") / "reproduce"
    loaded = {name: load_reproduction(path) for name, path in files.items()}  # validate all before running
    if not only:
        selected = [n for n in selected if not _opt_in(loaded[n])]
    start = time.perf_counter()
    reports = []
    for name, path in sorted(files.items(), key=lambda kv: (_order(loaded[kv[0]]), kv[0])):
        exp_out = out / name
        if name in selected:
            report = _run_experiment(name, loaded[name], path, exp_out, parts[name][0], force=force,
                                     progress=progress, plots=plots, log=log, executor=executor)
        else:
            report = _stored_report(name, loaded[name], path, exp_out, parts[name][0])
        reports.append(_with_derived(report, exp_out))
    wall = time.perf_counter() - start
    targets = [out / REPORT_FILE]
    if report_paths is not None:
        targets += [Path(p) for p in report_paths]
    elif configs is None and out_dir is None and _is_checkout_here(config_dir.resolve().parents[1]):
        targets.append(config_dir.resolve().parents[1] / REPORT_FILE)
    text = render_reproduction(reports, results_dir=_display_path(out)) + "\n"
    for target in dict.fromkeys(targets):
        rs.write_text(target, text)
    return ReproductionResult(reports=reports, report_paths=list(dict.fromkeys(targets)), wall_s=wall)


def _run_experiment(name: str, cfg: Any, path: Path, out: Path, part: str, *, force: bool, progress: bool,
                    plots: bool, log: Callable[[str], None], executor: Executor | None) -> ExperimentReport:
    """Run one experiment's sweeps (reusing finished runs) and its analyses (reusing stored results)."""
    report = ExperimentReport(name=name, config=cfg, records=[], config_path=path, out_dir=out, part=part)
    if cfg.sweeps:
        res = run_experiment(cfg, out, force=force, keep_going=True, progress=progress, plots=plots, log=log,
                             executor=executor)
        report.records, report.failed, report.ran = list(res.records), list(res.failed), list(res.ran)
    for a in cfg.paper.analyses:
        try:
            record, ran = run_analysis(a, out, force=force)
        except Exception as exc:  # a failed analysis is reported like a failed run
            report.failed.append({"run_id": a.run_id, "error": f"{type(exc).__name__}: {exc}"})
            log(f"[fes-gym] analysis {name}/{a.name} failed: {type(exc).__name__}: {exc}")
            continue
        report.records.append(record)
        if ran:
            report.ran.append(a.run_id)
    return report


def _is_checkout_here(root: Path) -> bool:
    """Whether ``root`` (the default configs' repository) is a git checkout and the working
    directory: only then is its ``REPRODUCTION.md`` the report being regenerated."""
    return root == Path.cwd().resolve() and (root / ".git").exists()


def _opt_in(cfg: Any) -> bool:
    return bool(cfg.paper.opt_in)


def _order(cfg: Any) -> float:
    order = cfg.paper.order
    return math.inf if order is None else order


def _display_path(path: Path) -> str:
    """``path`` relative to the working directory when inside it, else absolute."""
    try:
        rel = Path(os.path.relpath(path))
    except ValueError:  # another drive (Windows)
        return path.resolve().as_posix()
    return rel.as_posix() if rel.parts[:1] != ("..",) else path.resolve().as_posix()


__all__ = [
    "DERIVED_METRICS", "PARTS", "ExperimentReport", "PaperRow", "PaperSection", "ReproductionPart",
    "ReproductionResult", "check_acceptance", "default_reproduce_dir", "derived_values", "load_reproduction",
    "parse_paper_section", "render_experiment", "render_reproduction", "reproduction_configs",
    "row_values", "run_reproduction", "subject_means",
]
