"""Rendering ``REPRODUCTION.md``: per part an overview, per experiment its runs, the comparison table
(dissertation beside ours), the acceptance checks and the explanations of the differences."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .acceptance import check_acceptance, mean_of, numbers, row_values, subject_means
from .paper import DERIVED_METRICS, PaperRow, PaperSection
from .report import aggregate, format_value
from .reproduce_configs import PARTS, REPRODUCE_DIR, ReproductionPart


@dataclass
class ExperimentReport:
    """What the report needs of one reproduce experiment.

    Attributes:
        name: experiment name (the config's file stem).
        config: the validated config (its ``paper`` section holds the rows).
        records: finished run records (``metrics.json`` contents).
        derived: run id -> values from :func:`derived_values`.
        config_path: the YAML file (shown in the report).
        out_dir: the experiment's results folder.
        missing: planned runs without a finished record (not run yet).
        failed: runs that raised.
        ran: runs simulated by this call.
        part: the key of its part of the report (:data:`PARTS`).
    """

    name: str
    config: Any
    records: list[dict[str, Any]]
    derived: dict[str, dict[str, Any]] = field(default_factory=dict)
    config_path: Path | None = None
    out_dir: Path | None = None
    missing: list[str] = field(default_factory=list)
    failed: list[dict[str, Any]] = field(default_factory=list)
    ran: list[str] = field(default_factory=list)
    part: str = PARTS[0].key

    @property
    def wall_s(self) -> float:
        """Summed wall time of the runs (as recorded when they were simulated)."""
        return float(sum(r.get("wall_s") or 0.0 for r in self.records))

    def acceptance(self) -> list[tuple[PaperRow, bool | None, str]]:
        """Every acceptance claim of the section with its outcome."""
        section = self.config.paper
        by_id = {r.id: r for r in section.rows if r.id is not None}
        out = []
        for row in section.rows:
            if row.acceptance is not None:
                means = subject_means(row, by_id, self.records, self.derived)
                out.append((row, *check_acceptance(row, means)))
        return out


def _cell(value: Any) -> str:
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return format_value(float(value))
    return str(value).replace("|", "\\|")


def _paper_text(row: PaperRow, value: float | None, printed: bool = True) -> str:
    """A printed number as the text gives it (``:g``); a mean we derived in the report's format."""
    if value is None:
        return "–"
    return ("~" if row.approx else "") + (f"{value:g}" if printed else format_value(value))


def _source_cell(row: PaperRow, section: PaperSection) -> str:
    if not row.paper:
        return "–"
    kind = row.kind or section.kind
    return f"{kind}, {row.ref}" if row.ref else kind


def _list_text(value: Sequence[Any]) -> str:
    return "[" + ", ".join(_cell(v) for v in value) + "]"


def _ours_cell(row: PaperRow, values: Sequence[Any]) -> str:
    if any(isinstance(v, (list, tuple)) for v in values):  # a list-valued metric shown whole, per seed
        return "; ".join(_list_text(v) if isinstance(v, (list, tuple)) else _cell(v) for v in values)
    if row.metric in DERIVED_METRICS and len(set(map(str, values))) == 1:
        return _cell(values[0]) if not isinstance(values[0], int) else str(values[0])  # text, or one count
    if row.metric in DERIVED_METRICS and not numbers(values):
        return _cell("; ".join(map(str, values)))
    return aggregate(list(values)).replace("|", "\\|")


def _diff(ours: float | None, paper: float | None) -> str:
    if ours is None or paper is None:
        return "–"
    d = ours - paper
    return ("+" if d > 0 else "") + format_value(d)


def _row_lines(n: int, row: PaperRow, report: ExperimentReport, by_id: Mapping[str, PaperRow]) -> list[str]:
    """Table lines of one row: a single subject on one line, else the mean first, then each subject."""
    section = report.config.paper
    means = subject_means(row, by_id, report.records, report.derived)
    raw = {} if row.ratio is not None else row_values(row, report.records, report.derived)
    subjects = sorted(set(means) | {k for k in row.paper if k != "mean"})
    if row.ratio is not None:
        policy = f"{by_id[row.ratio[0]].policy} / {by_id[row.ratio[1]].policy}"
    else:
        models = [m for m in row.model_subject_ids if m is not None]
        assert row.policy is not None  # the paper parser gives every sweep row a policy
        policy = row.policy + (f" (model {', '.join(models)})" if models else "")
    head = f"| {n} | {row.quantity} | {policy} |"
    source = _source_cell(row, section)

    def ours(subject: str) -> str:
        if row.ratio is not None:
            return _cell(means.get(subject))
        return _ours_cell(row, raw.get(subject) or [None])

    if len(subjects) <= 1:
        subject = subjects[0] if subjects else "–"
        paper = row.paper.get(subject, row.paper.get("mean"))
        text = ours(subject) if subjects else "not run"
        return [f"{head} {subject} | {_paper_text(row, paper)} | {source} | {text} | "
                f"{_diff(means.get(subject), paper)} |"]
    printed = row.paper.get("mean")
    rows_mean = mean_of([row.paper.get(s) for s in subjects])
    paper_mean = printed if printed is not None else rows_mean
    suffix = " (mean of rows)" if printed is None and rows_mean is not None else ""
    ours_mean = mean_of([means.get(s) for s in subjects])
    n_ours = sum(1 for s in subjects if means.get(s) is not None)
    lines = [f"{head} mean of {n_ours} subjects | {_paper_text(row, paper_mean, not suffix)}{suffix} | {source} | "
             f"{_cell(ours_mean)} | {_diff(ours_mean, paper_mean)} |"]
    for subject in subjects:
        paper = row.paper.get(subject)
        lines.append(f"| | | | {subject} | {_paper_text(row, paper)} | | {ours(subject)} | "
                     f"{_diff(means.get(subject), paper)} |")
    return lines


def _setup_lines(cfg: Any) -> list[str]:
    lines = [f"- analysis `{a.name}` ({a.label}): `{a.entry}`" + (f" with {dict(a.args)}" if a.args else "")
             for a in cfg.paper.analyses]
    for sw in cfg.sweeps:
        subjects = ", ".join(s or "env default" for s in sw.subjects)
        tasks = ", ".join(str(t if isinstance(t, str) else (t or {}).get("name", "custom")) for t in sw.tasks)
        pols = ", ".join(p.label + (f" {dict(p.config)}" if p.config else "") for p in sw.policies)
        models = ", ".join("same" if m is None else m for m in sw.model_subjects)
        extra = f"; env {dict(sw.env_kwargs)}" if sw.env_kwargs else ""
        extra += f"; models: {models}" if sw.model_subjects != (None,) else ""
        lines.append(f"- `{sw.name}`: {', '.join(e.split('/')[-1] for e in sw.envs)}, {tasks}, {subjects}; "
                     f"{pols}; seeds {list(sw.seeds)}{extra}")
    return lines


def render_experiment(report: ExperimentReport) -> list[str]:
    """Markdown lines of one experiment: setup, comparison table, acceptance, explanations."""
    section = report.config.paper
    by_id = {r.id: r for r in section.rows if r.id is not None}
    lines = [f"## {section.title}", "", f"Config `{report.name}`"
             + (f" ({report.config_path.as_posix()})" if report.config_path else "")
             + f"; dissertation source: {section.source} ({section.kind}).", ""]
    if section.opt_in:
        lines += [f"Opt-in: `fes-gym reproduce` runs it only when named (`fes-gym reproduce --only {report.name}`); "
                  "otherwise this section shows its stored results.", ""]
    if section.summary:
        lines += [section.summary, ""]
    lines += ["Runs:"] + _setup_lines(report.config) + [""]
    if report.missing:
        lines += [f"**{len(report.missing)} planned run(s) have no results yet** (run `fes-gym reproduce --only "
                  f"{report.name}`): " + ", ".join(f"`{m}`" for m in report.missing[:5])
                  + (" ..." if len(report.missing) > 5 else ""), ""]
    for f in report.failed:
        lines += [f"**Failed** `{f['run_id']}`: {f['error']}", ""]
    lines += ["| # | quantity | policy | subject | dissertation | source | ours | ours − dissertation |",
              "|---|---|---|---|---|---|---|---|"]
    for n, row in enumerate(section.rows, start=1):
        lines += _row_lines(n, row, report, by_id)
    lines.append("")
    checks = report.acceptance()
    if checks:
        lines += ["Acceptance (our claims, checked on these results):", ""]
        for row, passed, text in checks:
            status = {True: "PASS", False: "**FAIL**", None: "NO DATA"}[passed]
            lines.append(f"- {status}: {row.quantity} ({row.policy or 'ratio'}) {text}")
        lines.append("")
    lines += ["Why the numbers differ:", ""]
    lines += [f"{n}. {row.note}" for n, row in enumerate(section.rows, start=1)]
    lines.append("")
    if section.notes:
        lines += ["Notes that apply to the whole experiment:", ""] + [f"- {note}" for note in section.notes] + [""]
    return lines


def _render_part(part: ReproductionPart, reports: Sequence[ExperimentReport], results_dir: str | None) -> list[str]:
    """One part of ``REPRODUCTION.md``: heading, how to read it, overview table, the experiments."""
    from .. import __version__

    checks = [(r.name, c) for r in reports for c in r.acceptance()]
    passed = sum(1 for _, c in checks if c[1] is True)
    folder = f"{REPRODUCE_DIR}/{part.folder}" if part.folder else REPRODUCE_DIR
    lines = [f"# {part.heading}", "",
             f"Generated by `fes-gym reproduce` (fes-gym {__version__}) from `{folder}/*.yaml`"
             + (f"; run files in `{results_dir}`" if results_dir else "") + ". Do not edit by hand: the "
             "dissertation's numbers and the explanations are the `paper` sections of the configs, our numbers "
             "come from the run results.", ""]
    for paragraph in part.intro:
        lines += [paragraph, ""]
    lines += [f"Acceptance claims: {passed} of {len(checks)} pass.", "",
              "| experiment | dissertation source | runs | simulated wall time (s) | acceptance |",
              "|---|---|---|---|---|"]
    for r in reports:
        own = [c for name, c in checks if name == r.name]
        acc = f"{sum(1 for c in own if c[1] is True)}/{len(own)}" if own else "–"
        runs = f"{len(r.records)}" + (f" ({len(r.missing)} missing)" if r.missing else "")
        opt_in = " (opt-in)" if r.config.paper.opt_in else ""
        lines.append(f"| [{r.config.paper.title}](#{_anchor(r.config.paper.title)}){opt_in} | {r.config.paper.source} | "
                     f"{runs} | {r.wall_s:.1f} | {acc} |")
    lines.append("")
    for r in reports:
        lines += render_experiment(r)
    return lines


def render_reproduction(reports: Sequence[ExperimentReport], results_dir: str | None = None) -> str:
    """``REPRODUCTION.md``: per part of :data:`PARTS` with reports, an overview and one section per experiment."""
    lines: list[str] = []
    for part in PARTS:
        own = [r for r in reports if r.part == part.key]
        if own:
            lines += _render_part(part, own, results_dir)
    return "\n".join(lines)


def _anchor(title: str) -> str:
    """GitHub's heading anchor: lower case, punctuation dropped, spaces as dashes."""
    kept = "".join(c for c in title.lower() if c.isalnum() or c in " -_")
    return kept.replace(" ", "-")



__all__ = ["ExperimentReport", "render_experiment", "render_reproduction"]
