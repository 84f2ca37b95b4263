"""Reproduction of the dissertations' experiments: seed 000 (Kirsch 2016, knee, ch. 3-6) and seed
001 (Cousin 2019, FES cycling, ch. 3-6).

``fes-gym reproduce`` runs every experiment config of the reproduce folder through the harness
(:func:`~fes_gym.evaluation.run_experiment`, so finished runs are reused) and writes
``REPRODUCTION.md``: per experiment, the dissertation's printed number (marked experiment or
simulation, with its table or figure) beside ours, the difference, and an explanation for each
difference. The printed numbers and the explanations live in each config's ``paper`` section;
our numbers are read from the run results only.

The report has one part per dissertation (:data:`PARTS`): the knee configs are the ``*.yaml``
files of ``configs/reproduce/`` itself, the cycling configs those of ``configs/reproduce/cousin2019/``.
Experiment names (file stems) are unique across parts: each names its results folder.

The ``paper`` section of an experiment config::

    paper:
      title: Ch. 4.3 NMPC regulation to 40 deg          # section heading (required)
      source: seed 000 ch. 4.3, Table 4.1, Fig. 4.2     # where the printed numbers are (required)
      kind: experiment                                  # of the printed numbers: experiment | simulation
      order: 4                                          # optional: position in the report (then by name)
      summary: what was run and how it maps to the text  # optional
      notes: [explanations that hold for every row]     # optional
      rows:                                             # required, one table row group each
        - id: nmpc_exact                                # optional; ratio rows refer to it
          quantity: SS-RMS error 10-30 s (deg)          # required
          sweeps: exact                                 # sweep name(s) whose runs the row reads
          policy: NMPC                                  # policy label in those sweeps
          metric: ss_rmse_deg                           # a harness metric or one of DERIVED_METRICS
          window: [10, 30]                              # optional (ss_rmse_deg only): recompute over it
          model_subject: same                           # optional: 'same' (default), a subject, or a list
          paper: {mean: 1.33, kirsch2016/P1: 0.841}     # optional: a number, or per subject and/or mean
          approx: false                                 # the printed value is read off a figure or prose
          kind: experiment                              # optional, overrides the section's
          ref: Table 4.1                                # optional table/figure of this number
          acceptance: {op: "<", value: 2, subjects: [kirsch2016/P1]}   # optional check (default: all subjects;
                                                                       # op: < <= > >= or abs<, |ours| < value)
          note: why ours differs                        # required
        - quantity: FES-only / DCA SS-RMS
          ratio: [fes_only, dca]                        # ours = value of row a / value of row b, per subject
          paper: 5.44
          note: ...

Rows may use any metric of their sweeps' envs (knee or cycle, :mod:`.metrics`); ``window`` only
recomputes the knee's ``ss_rmse_deg``.

Values: per subject, the mean over seeds; the headline ("mean") is the mean over subjects of
those means. A ratio row divides per subject and averages the ratios. ``approx`` renders the
printed value as ``~x``. Relative subject-file paths in a reproduce config (a controller model
built for the loaded ch. 4.3 task, for example) are resolved against the working directory, else
the repository root.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np
import yaml

from ..errors import ConfigError
from . import results as rs
from .metric_common import MetricParams
from .metrics import all_metrics, compute_metrics, env_metric_kind, metric_table
from .report import aggregate, format_value

REPRODUCE_DIR = "configs/reproduce"
REPORT_FILE = "REPRODUCTION.md"


@dataclass(frozen=True)
class ReproductionPart:
    """One dissertation's part of ``REPRODUCTION.md``.

    Attributes:
        key: short name (``kirsch2016``).
        folder: its configs' folder inside the reproduce folder (``""``: the folder itself).
        heading: the part's top-level heading.
        intro: paragraphs after the heading, before the overview table.
    """

    key: str
    folder: str
    heading: str
    intro: tuple[str, ...]


PARTS: tuple[ReproductionPart, ...] = (
    ReproductionPart(
        key="kirsch2016", folder="", heading="Reproduction of Kirsch (2016), ch. 3-6, on the fes-gym knee rig",
        intro=("Reading the tables: *dissertation* is the number printed in the seed text, marked *experiment* "
               "(measured on people) or *simulation*, with its table or figure; *ours* is our simulation, the mean "
               "over seeds per subject and, in the first line of a row, the mean over subjects; the difference is "
               "ours minus the dissertation's. `~` marks a number read off a figure or the prose; `–` means none "
               "is printed or none applies. Every run is a simulation; unless a row names another model subject, "
               "each controller's model is the plant's own subject (exact model knowledge).",)),
    ReproductionPart(
        key="cousin2019", folder="cousin2019",
        heading="Cousin (2019), ch. 3-6, on the fes-gym FES cycle",
        intro=("Seed 001 (Cousin 2019) reports experiments on people only: able-bodied riders and riders with "
               "neurological conditions on a motorized recumbent tricycle (coupled crank, ch. 3, 4, 6; split crank, "
               "ch. 5). Ours are simulations of the rider model of `shared/spec/cycle.md`, whose geometry, "
               "passive-leg, muscle, recruitment and fatigue parameters are marked there as stated [S], derived "
               "[D] or assumed [A]; two riders stand in for the participants: `cousin2019/AB` (sensate, "
               "comfort-limited) for the able-bodied means and `cousin2019/SCI` (atrophied) for the participant "
               "with a spinal cord injury where the text has one. No rider in the simulation is volitional, "
               "spastic or hemiparetic, and the controllers' gains are picked from the text's ranges, not tuned "
               "per rider as in the experiments.",
               "Reading the tables: as in the first part. *ours* is the mean over seeds of a statistic over the "
               "steady-state window of each run (the task's window after the motor-only ramp, stated per "
               "experiment); the text's *mean ± std* columns are split into a mean row and a std row. "
               "Cousin's std is over the samples of one trial; ours is the same statistic of one simulated trial, "
               "and the `±` in *ours* is the spread over seeds.")),
)
"""The report's parts, in order (each experiment config belongs to the part of its folder)."""
KINDS = ("experiment", "simulation")
OPERATORS: dict[str, Callable[[float, float], bool]] = {
    "<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b,
    "abs<": lambda a, b: abs(a) < b,
}
"""Acceptance operators: ``ours op value``; ``abs<`` is ``|ours| < value`` (a mean error near zero)."""
DERIVED_METRICS: dict[str, str] = {
    "switches_to_motor": "number of FES -> motor switches (policy stats 'modes', ch. 5 switching)",
    "switches_to_fes": "number of motor -> FES switches (policy stats 'modes')",
    "switch_log": "each switch with its time, from the policy stats 'modes' and 'switch_times'",
}
"""Row metrics computed here from a run's stored trajectory (its ``stats__*`` arrays)."""

_SECTION_KEYS = ("title", "source", "kind", "order", "summary", "notes", "rows")
_ROW_KEYS = ("id", "quantity", "sweeps", "policy", "metric", "window", "model_subject", "paper", "approx",
             "kind", "ref", "acceptance", "note", "ratio")
_ACCEPT_KEYS = ("op", "value", "subjects")


# --- the paper section ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Acceptance:
    """A claim checked on our per-subject values: ``value op bound`` for each listed subject."""

    op: str
    value: float
    subjects: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {"op": self.op, "value": self.value, **({"subjects": list(self.subjects)} if self.subjects else {})}

    def describe(self) -> str:
        if self.op == "abs<":
            return f"|value| < {format_value(self.value)}"
        return f"{self.op} {format_value(self.value)}"


@dataclass(frozen=True)
class PaperRow:
    """One quantity of a ``paper`` section (see the module docstring for the fields).

    ``model_subject_ids`` are the resolved ids of the models the row reads (``None``: the plant's own);
    a list lets one row cover per-subject models (e.g. each subject's own loaded model).
    ``paper`` maps ``"mean"`` and/or subject ids to the printed numbers.
    """

    quantity: str
    note: str
    id: Optional[str] = None
    sweeps: tuple[str, ...] = ()
    policy: Optional[str] = None
    metric: Optional[str] = None
    window: Optional[tuple[float, float]] = None
    model_subject: Any = None
    model_subject_ids: tuple[Optional[str], ...] = (None,)
    paper: Mapping[str, float] = field(default_factory=dict)
    approx: bool = False
    kind: Optional[str] = None
    ref: str = ""
    acceptance: Optional[Acceptance] = None
    ratio: Optional[tuple[str, str]] = None

    @property
    def key(self) -> Optional[str]:
        """The metric's name in a run's values (window metrics are named ``metric@start-end``)."""
        if self.metric is None:
            return None
        if self.window is None:
            return self.metric
        return f"{self.metric}@{self.window[0]:g}-{self.window[1]:g}"

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"quantity": self.quantity}
        for name in ("id", "policy", "metric", "kind"):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        if self.sweeps:
            out["sweeps"] = list(self.sweeps)
        if self.window is not None:
            out["window"] = list(self.window)
        if self.model_subject is not None:
            out["model_subject"] = self.model_subject
        if self.paper:
            out["paper"] = dict(self.paper)
        if self.approx:
            out["approx"] = True
        if self.ref:
            out["ref"] = self.ref
        if self.acceptance is not None:
            out["acceptance"] = self.acceptance.to_dict()
        if self.ratio is not None:
            out["ratio"] = list(self.ratio)
        out["note"] = self.note
        return out


@dataclass(frozen=True)
class PaperSection:
    """The dissertation's numbers for one experiment config and the explanations of the differences."""

    title: str
    source: str
    kind: str
    rows: tuple[PaperRow, ...]
    summary: str = ""
    notes: tuple[str, ...] = ()
    order: Optional[int] = None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"title": self.title, "source": self.source, "kind": self.kind}
        if self.order is not None:
            out["order"] = self.order
        if self.summary:
            out["summary"] = self.summary
        if self.notes:
            out["notes"] = list(self.notes)
        out["rows"] = [r.to_dict() for r in self.rows]
        return out


def _text(value: Any, where: str, required: bool = True) -> str:
    if value is None and not required:
        return ""
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(f"{where} must be a non-empty string, got {value!r}")
    return " ".join(value.split())


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(f"{where} must be a finite number, got {value!r}")
    return float(value)


def _kind(value: Any, where: str) -> str:
    if value not in KINDS:
        raise ConfigError(f"{where} must be one of {list(KINDS)}, got {value!r}")
    return value


def _subject_ids(sweep: Any) -> set[str]:
    from ..subjects import load_subject

    return {load_subject(s).id for s in sweep.subjects if s is not None}


def _model_ids(sweep: Any) -> set[Optional[str]]:
    from ..subjects import load_subject

    return {None if s is None else load_subject(s).id for s in sweep.model_subjects}


def _parse_acceptance(data: Any, where: str, subjects: set[str]) -> Acceptance:
    from .config import _check_unknown

    _check_unknown(data, _ACCEPT_KEYS, where)
    op = data.get("op")
    if op not in OPERATORS:
        raise ConfigError(f"{where}.op must be one of {list(OPERATORS)}, got {op!r}")
    chosen = data.get("subjects") or []
    if not isinstance(chosen, (list, tuple)) or not all(isinstance(s, str) for s in chosen):
        raise ConfigError(f"{where}.subjects must be a list of subject ids, got {chosen!r}")
    unknown = sorted(set(chosen) - subjects) if subjects else []
    if unknown:
        raise ConfigError(f"{where}.subjects: {unknown} are not subjects of the row's sweeps {sorted(subjects)}")
    return Acceptance(op=op, value=_number(data.get("value"), f"{where}.value"), subjects=tuple(chosen))


def _parse_paper_values(value: Any, where: str, subjects: set[str]) -> dict[str, float]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        return {"mean": _number(value, where)}
    allowed = sorted(subjects | {"mean"})
    unknown = sorted(set(value) - set(allowed)) if subjects else []
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; allowed: {allowed}")
    if not value:
        raise ConfigError(f"{where} must not be empty")
    return {str(k): _number(v, f"{where}.{k}") for k, v in value.items()}


def _parse_row(data: Any, index: int, sweeps: Mapping[str, Any], ids: Mapping[str, PaperRow],
               where: str) -> PaperRow:
    from .config import _check_unknown

    where = f"{where}.rows[{index}]"
    _check_unknown(data, _ROW_KEYS, where)
    row_id = data.get("id")
    if row_id is not None and (not isinstance(row_id, str) or not row_id):
        raise ConfigError(f"{where}.id must be a non-empty string, got {row_id!r}")
    if row_id in ids:
        raise ConfigError(f"{where}.id {row_id!r} is used by an earlier row")
    quantity = _text(data.get("quantity"), f"{where}.quantity")
    note = _text(data.get("note"), f"{where}.note")
    kind = _kind(data["kind"], f"{where}.kind") if "kind" in data else None
    ref = _text(data.get("ref"), f"{where}.ref", required=False)
    approx = data.get("approx", False)
    if not isinstance(approx, bool):
        raise ConfigError(f"{where}.approx must be true or false, got {approx!r}")
    common = dict(id=row_id, quantity=quantity, note=note, kind=kind, ref=ref, approx=approx)
    if "ratio" in data:
        clash = sorted({"sweeps", "policy", "metric", "window", "model_subject"} & set(data))
        if clash:
            raise ConfigError(f"{where}: a ratio row takes its runs from the rows it divides; drop {clash}")
        pair = data["ratio"]
        if not (isinstance(pair, (list, tuple)) and len(pair) == 2 and all(p in ids for p in pair)):
            raise ConfigError(f"{where}.ratio must name two earlier rows by id, one of {sorted(ids)}; got {pair!r}")
        subjects = _row_subjects(ids[pair[0]], sweeps) | _row_subjects(ids[pair[1]], sweeps)
        return PaperRow(**common, ratio=(pair[0], pair[1]),
                        paper=_parse_paper_values(data.get("paper"), f"{where}.paper", subjects),
                        acceptance=(_parse_acceptance(data["acceptance"], f"{where}.acceptance", subjects)
                                    if "acceptance" in data else None))
    names = data.get("sweeps")
    names = [names] if isinstance(names, str) else names
    if not (isinstance(names, (list, tuple)) and names and all(n in sweeps for n in names)):
        raise ConfigError(f"{where}.sweeps must be one or more sweep names of {sorted(sweeps)}, "
                          f"got {data.get('sweeps')!r}")
    policy = data.get("policy")
    for name in names:
        labels = [p.label for p in sweeps[name].policies]
        if policy not in labels:
            raise ConfigError(f"{where}.policy must be a policy label of sweep {name!r}: {labels}, got {policy!r}")
    metric = data.get("metric")
    if metric not in all_metrics() and metric not in DERIVED_METRICS:
        raise ConfigError(f"{where}.metric: unknown metric {metric!r}; "
                          f"allowed: {all_metrics() + list(DERIVED_METRICS)}")
    if metric not in DERIVED_METRICS:
        for name in names:
            for env in sweeps[name].envs:
                kind = env_metric_kind(env)
                if metric not in metric_table(kind):
                    raise ConfigError(f"{where}.metric {metric!r} does not apply to env {env!r} of sweep {name!r}; "
                                      f"its {kind} metrics: {list(metric_table(kind))}")
    window = data.get("window")
    if window is not None:
        if metric != "ss_rmse_deg":
            raise ConfigError(f"{where}.window recomputes ss_rmse_deg over [start, end]; metric is {metric!r}")
        if not (isinstance(window, (list, tuple)) and len(window) == 2):
            raise ConfigError(f"{where}.window must be [start, end] in seconds, got {window!r}")
        window = (_number(window[0], f"{where}.window start"), _number(window[1], f"{where}.window end"))
        if not 0 <= window[0] < window[1]:
            raise ConfigError(f"{where}.window must satisfy 0 <= start < end, got {list(window)}")
    model = data.get("model_subject", "same")
    model_ids = tuple(_model_id(m, f"{where}.model_subject") for m in (model if isinstance(model, list) else [model]))
    for name in names:
        if not set(model_ids) & _model_ids(sweeps[name]):
            allowed = ["same" if m is None else m for m in _model_ids(sweeps[name])]
            raise ConfigError(f"{where}.model_subject {model!r} names no model subject of sweep {name!r}: {allowed}")
    subjects = set().union(*(_subject_ids(sweeps[n]) for n in names))
    return PaperRow(**common, sweeps=tuple(names), policy=policy, metric=metric, window=window,
                    model_subject=None if model in (None, "same") else model, model_subject_ids=model_ids,
                    paper=_parse_paper_values(data.get("paper"), f"{where}.paper", subjects),
                    acceptance=(_parse_acceptance(data["acceptance"], f"{where}.acceptance", subjects)
                                if "acceptance" in data else None))


def _model_id(value: Any, where: str) -> Optional[str]:
    if value in (None, "same"):
        return None
    from ..subjects import load_subject

    try:
        return load_subject(value).id
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"{where}: {exc}") from exc


def _row_subjects(row: PaperRow, sweeps: Mapping[str, Any]) -> set[str]:
    return set().union(*(_subject_ids(sweeps[n]) for n in row.sweeps)) if row.sweeps else set()


def parse_paper_section(data: Any, sweeps: Sequence[Any], where: str = "config") -> PaperSection:
    """Validate a config's ``paper`` mapping against its sweeps (raises :class:`ConfigError`)."""
    from .config import _check_unknown

    where = f"{where}.paper"
    _check_unknown(data, _SECTION_KEYS, where)
    by_name = {s.name: s for s in sweeps}
    raw_rows = data.get("rows")
    if not isinstance(raw_rows, (list, tuple)) or not raw_rows:
        raise ConfigError(f"{where}.rows must be a non-empty list of rows (keys: {list(_ROW_KEYS)})")
    rows: list[PaperRow] = []
    ids: dict[str, PaperRow] = {}
    for i, raw in enumerate(raw_rows):
        row = _parse_row(raw, i, by_name, ids, where)
        rows.append(row)
        if row.id is not None:
            ids[row.id] = row
    notes = data.get("notes") or []
    if not isinstance(notes, (list, tuple)):
        raise ConfigError(f"{where}.notes must be a list of strings, got {notes!r}")
    order = data.get("order")
    if order is not None and (isinstance(order, bool) or not isinstance(order, int)):
        raise ConfigError(f"{where}.order must be an integer, got {order!r}")
    return PaperSection(title=_text(data.get("title"), f"{where}.title"), order=order,
                        source=_text(data.get("source"), f"{where}.source"),
                        kind=_kind(data.get("kind"), f"{where}.kind"), rows=tuple(rows),
                        summary=_text(data.get("summary"), f"{where}.summary", required=False),
                        notes=tuple(_text(n, f"{where}.notes[{i}]") for i, n in enumerate(notes)))


# --- configs --------------------------------------------------------------------------------------
def default_reproduce_dir() -> Path:
    """``configs/reproduce`` in the working directory, else in the fes-gym source tree."""
    local = Path(REPRODUCE_DIR)
    if local.is_dir():
        return local
    source_tree = Path(__file__).resolve().parents[2] / REPRODUCE_DIR
    if source_tree.is_dir():
        return source_tree
    raise ConfigError(f"no {REPRODUCE_DIR} in {Path.cwd()} or the fes-gym source tree; pass --configs DIR")


def reproduce_configs(directory: Union[str, Path, None] = None) -> dict[str, Path]:
    """Experiment name (file stem) -> config file of every ``*.yaml`` in ``directory``, sorted.

    Only the folder itself (the knee part); :func:`reproduction_configs` adds the other parts.
    """
    directory = Path(directory) if directory is not None else default_reproduce_dir()
    files = sorted(directory.glob("*.yaml"))
    if not files:
        raise ConfigError(f"no *.yaml experiment configs in {directory}")
    return {f.stem: f for f in files}


def reproduction_configs(directory: Union[str, Path, None] = None) -> dict[str, tuple[str, Path]]:
    """Experiment name -> ``(part key, config file)`` over every part of :data:`PARTS`.

    A part's folder may be missing or empty; no config at all, or a name used by two parts,
    raises :class:`ConfigError`.
    """
    directory = Path(directory) if directory is not None else default_reproduce_dir()
    out: dict[str, tuple[str, Path]] = {}
    for part in PARTS:
        for f in sorted((directory / part.folder).glob("*.yaml")):
            if f.stem in out:
                raise ConfigError(f"experiment name {f.stem!r} is used by {out[f.stem][1]} and {f}; "
                                  "names must be unique across parts (they name the results folders)")
            out[f.stem] = (part.key, f)
    if not out:
        raise ConfigError(f"no *.yaml experiment configs in {directory} or its part folders "
                          f"{[p.folder for p in PARTS if p.folder]}")
    return out


def _repository_root(path: Path) -> Path:
    """The folder holding ``configs/`` above a config file (else the file's grandparent)."""
    resolved = path.resolve()
    for parent in resolved.parents:
        if parent.name == "configs":
            return parent.parent
    return resolved.parents[2] if len(resolved.parents) > 2 else resolved.parent


def _resolve_paths(data: Any, root: Path) -> Any:
    """Subject-file paths of the sweeps and rows, relative to the working directory else to ``root``."""
    from ..subjects import list_subjects

    registered = set(list_subjects())

    def fix(value: Any) -> Any:
        if (isinstance(value, str) and value not in registered and Path(value).suffix in (".yaml", ".yml", ".json")
                and not Path(value).is_absolute() and not Path(value).is_file() and (root / value).is_file()):
            return os.path.relpath(root / value)
        return value

    def fix_keys(items: Any, keys: Sequence[str]) -> None:
        for item in items if isinstance(items, list) else []:
            for key in keys if isinstance(item, dict) else ():
                if isinstance(item.get(key), list):
                    item[key] = [fix(v) for v in item[key]]
                elif key in item:
                    item[key] = fix(item[key])

    fix_keys(data.get("sweeps"), ("subjects", "model_subjects"))
    paper = data.get("paper")
    fix_keys(paper.get("rows") if isinstance(paper, Mapping) else None, ("model_subject",))
    return data


def load_reproduction(path: Union[str, Path]) -> Any:
    """Read a reproduce config (an experiment config that must have a ``paper`` section)."""
    from .config import config_from_mapping

    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"config file {path}: {exc}") from exc
    if not isinstance(data, Mapping) or "paper" not in data:
        raise ConfigError(f"config {path.name}: a reproduce config needs a 'paper' section (see "
                          "fes_gym.evaluation.reproduce)")
    cfg = config_from_mapping(_resolve_paths(data, _repository_root(path)), where=f"config {path.name}")
    if cfg.name != path.stem:
        raise ConfigError(f"config {path.name}: name must equal the file stem {path.stem!r} (the results folder), "
                          f"got {cfg.name!r}")
    return cfg


# --- values ---------------------------------------------------------------------------------------
def _row_matches(row: PaperRow, record: Mapping[str, Any]) -> bool:
    spec = record["spec"]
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
            params = dict(record["metric_params"])
            params["ss_window"] = row.window
            kind = record.get("metric_kind") or env_metric_kind(record["spec"]["env"])
            out[row.key] = compute_metrics(traj, MetricParams(**params), [row.metric], kind=kind)[row.metric]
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
        out.setdefault(rec["subject"], []).append(values.get(row.key))
    return out


def _numbers(values: Sequence[Any]) -> list[float]:
    return [float(v) for v in values
            if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)]


def subject_means(row: PaperRow, rows_by_id: Mapping[str, PaperRow], records: Sequence[Mapping[str, Any]],
                  derived: Mapping[str, Mapping[str, Any]]) -> dict[str, Optional[float]]:
    """Subject id -> mean over seeds of the row's value (a ratio row: ratio of its rows' means)."""
    if row.ratio is not None:
        num, den = (subject_means(rows_by_id[r], rows_by_id, records, derived) for r in row.ratio)
        return {s: (num[s] / den[s] if num.get(s) is not None and den.get(s) not in (None, 0.0) else None)
                for s in num if s in den}
    out: dict[str, Optional[float]] = {}
    for subject, values in row_values(row, records, derived).items():
        nums = _numbers(values)
        out[subject] = float(np.mean(nums)) if nums else None
    return out


def _mean(values: Sequence[Optional[float]]) -> Optional[float]:
    nums = _numbers(list(values))
    return float(np.mean(nums)) if nums else None


def check_acceptance(row: PaperRow, means: Mapping[str, Optional[float]]) -> tuple[Optional[bool], str]:
    """``(passed, text)`` of the row's acceptance claim on our per-subject means (``None``: no data)."""
    acc = row.acceptance
    if acc is None:
        return None, ""
    subjects = list(acc.subjects) or sorted(means)
    values = {s: means.get(s) for s in subjects}
    missing = [s for s, v in values.items() if v is None]
    if not subjects or missing:
        return None, f"{acc.describe()}: no value for {missing or 'any subject'}"
    failed = [s for s, v in values.items() if not OPERATORS[acc.op](v, acc.value)]
    detail = ", ".join(f"{s} {format_value(v)}" for s, v in values.items())
    return not failed, f"{acc.describe()} on {', '.join(subjects)}: {detail}"


# --- the report -----------------------------------------------------------------------------------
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
    config_path: Optional[Path] = None
    out_dir: Optional[Path] = None
    missing: list[str] = field(default_factory=list)
    failed: list[dict[str, Any]] = field(default_factory=list)
    ran: list[str] = field(default_factory=list)
    part: str = PARTS[0].key

    @property
    def wall_s(self) -> float:
        """Summed wall time of the runs (as recorded when they were simulated)."""
        return float(sum(r.get("wall_s") or 0.0 for r in self.records))

    def acceptance(self) -> list[tuple[PaperRow, Optional[bool], str]]:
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


def _paper_text(row: PaperRow, value: Optional[float], printed: bool = True) -> str:
    """A printed number as the text gives it (``:g``); a mean we derived in the report's format."""
    if value is None:
        return "–"
    return ("~" if row.approx else "") + (f"{value:g}" if printed else format_value(value))


def _source_cell(row: PaperRow, section: PaperSection) -> str:
    if not row.paper:
        return "–"
    kind = row.kind or section.kind
    return f"{kind}, {row.ref}" if row.ref else kind


def _ours_cell(row: PaperRow, values: Sequence[Any]) -> str:
    if row.metric in DERIVED_METRICS and len(set(map(str, values))) == 1:
        return _cell(values[0]) if not isinstance(values[0], int) else str(values[0])  # text, or one count
    if row.metric in DERIVED_METRICS and not _numbers(values):
        return _cell("; ".join(map(str, values)))
    return aggregate(list(values)).replace("|", "\\|")


def _diff(ours: Optional[float], paper: Optional[float]) -> str:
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
    rows_mean = _mean([row.paper.get(s) for s in subjects])
    paper_mean = printed if printed is not None else rows_mean
    suffix = " (mean of rows)" if printed is None and rows_mean is not None else ""
    ours_mean = _mean([means.get(s) for s in subjects])
    n_ours = sum(1 for s in subjects if means.get(s) is not None)
    lines = [f"{head} mean of {n_ours} subjects | {_paper_text(row, paper_mean, not suffix)}{suffix} | {source} | "
             f"{_cell(ours_mean)} | {_diff(ours_mean, paper_mean)} |"]
    for subject in subjects:
        paper = row.paper.get(subject)
        lines.append(f"| | | | {subject} | {_paper_text(row, paper)} | | {ours(subject)} | "
                     f"{_diff(means.get(subject), paper)} |")
    return lines


def _setup_lines(cfg: Any) -> list[str]:
    lines = []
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


def _render_part(part: ReproductionPart, reports: Sequence[ExperimentReport], results_dir: Optional[str]) -> list[str]:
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
        lines.append(f"| [{r.config.paper.title}](#{_anchor(r.config.paper.title)}) | {r.config.paper.source} | "
                     f"{runs} | {r.wall_s:.1f} | {acc} |")
    lines.append("")
    for r in reports:
        lines += render_experiment(r)
    return lines


def render_reproduction(reports: Sequence[ExperimentReport], results_dir: Optional[str] = None) -> str:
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


# --- running --------------------------------------------------------------------------------------
@dataclass
class ReproductionResult:
    """What :func:`run_reproduction` did: the per-experiment reports and the files written."""

    reports: list[ExperimentReport]
    report_paths: list[Path]
    wall_s: float

    def checks(self, outcome: Optional[bool]) -> list[str]:
        """Acceptance claims with this outcome (``False``: fails, ``None``: no results yet), as
        ``experiment: quantity``."""
        return [f"{r.name}: {row.quantity}" for r in self.reports for row, ok, _ in r.acceptance() if ok is outcome]


def _stored_report(name: str, cfg: Any, path: Path, out: Path, part: str) -> ExperimentReport:
    """The report of an experiment from its stored runs (nothing is simulated)."""
    from .runner import plan

    the_plan = plan(cfg, log=lambda msg: None)
    the_plan.envs.close()
    records, missing = [], []
    for spec in the_plan.runs:
        record = rs.read_record(out / "runs" / spec.run_id)
        if record is not None and record.get("spec") == spec.sim_spec():
            records.append(record)
        else:
            missing.append(spec.run_id)
    return ExperimentReport(name=name, config=cfg, records=records, config_path=path, out_dir=out, missing=missing,
                            part=part)


def _with_derived(report: ExperimentReport) -> ExperimentReport:
    for rec in report.records:
        run_dir = report.out_dir / "runs" / rec["run_id"]
        values = derived_values(report.config.paper, rec, lambda: rs.load_trajectory(run_dir))
        if values:
            report.derived[rec["run_id"]] = values
    return report


def run_reproduction(out_dir: Union[str, Path, None] = None, *, configs: Union[str, Path, None] = None,
                     only: Optional[Sequence[str]] = None, force: bool = False, progress: bool = True,
                     plots: bool = True, report_paths: Optional[Sequence[Union[str, Path]]] = None,
                     log: Optional[Callable[[str], None]] = None) -> ReproductionResult:
    """Run the reproduce configs (or only some) and write ``REPRODUCTION.md``.

    Args:
        out_dir: results folder; each experiment in ``out_dir/<name>`` (default ``results/reproduce``).
        configs: folder of the reproduce configs (default :func:`default_reproduce_dir`).
        only: experiment names to run; the report still covers every config, from the stored runs
            of the others (runs that are missing are listed as such).
        force: rerun finished runs.
        progress, plots: as for :func:`~fes_gym.evaluation.run_experiment`.
        report_paths: where to write the report besides ``out_dir/REPRODUCTION.md`` (default: the
            repository root, the parent of ``configs/``, when ``configs`` is the default folder).
        log: skip and failure messages (stderr by default).

    Runs that raise are recorded as failed (the report says so) rather than stopping the others.
    """
    from .runner import _default_log, run_experiment

    log = log or _default_log
    config_dir = Path(configs) if configs is not None else default_reproduce_dir()
    parts = reproduction_configs(config_dir)
    files = {name: path for name, (_, path) in parts.items()}
    selected = list(files) if not only else list(dict.fromkeys(only))
    unknown = [n for n in selected if n not in files]
    if unknown:
        raise ConfigError(f"--only: unknown experiment(s) {unknown}; available: {list(files)}")
    out = Path(out_dir) if out_dir is not None else Path("results") / "reproduce"
    loaded = {name: load_reproduction(path) for name, path in files.items()}  # validate all before running
    start = time.perf_counter()
    reports = []
    for name, path in sorted(files.items(), key=lambda kv: (_order(loaded[kv[0]]), kv[0])):
        exp_out = out / name
        if name in selected:
            res = run_experiment(loaded[name], exp_out, force=force, keep_going=True, progress=progress,
                                 plots=plots, log=log)
            report = ExperimentReport(name=name, config=loaded[name], records=res.records, config_path=path,
                                      out_dir=exp_out, failed=res.failed, ran=res.ran, part=parts[name][0])
        else:
            report = _stored_report(name, loaded[name], path, exp_out, parts[name][0])
        reports.append(_with_derived(report))
    wall = time.perf_counter() - start
    targets = [out / REPORT_FILE]
    if report_paths is not None:
        targets += [Path(p) for p in report_paths]
    elif configs is None:
        targets.append(config_dir.resolve().parents[1] / REPORT_FILE)
    text = render_reproduction(reports, results_dir=_display_path(out)) + "\n"
    for target in dict.fromkeys(targets):
        rs.write_text(target, text)
    return ReproductionResult(reports=reports, report_paths=list(dict.fromkeys(targets)), wall_s=wall)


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
    "parse_paper_section", "render_experiment", "render_reproduction", "reproduce_configs", "reproduction_configs",
    "row_values", "run_reproduction", "subject_means",
]
