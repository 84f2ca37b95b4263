"""The ``paper`` section of a reproduce config: the dissertation's printed numbers for one experiment
and the explanations of where ours differ (parsed and validated against the config's sweeps).

The ``paper`` section of an experiment config::

    paper:
      title: Ch. 4.3 NMPC regulation to 40 deg          # section heading (required)
      source: seed 000 ch. 4.3, Table 4.1, Fig. 4.2     # where the printed numbers are (required)
      kind: experiment                                  # of the printed numbers: experiment | simulation
      order: 4                                          # optional: position in the report (then by name)
      opt_in: false                                     # optional: true runs only when named by --only
      analyses: [{name: poincare, entry: "module:function", args: {...}}]   # optional (.reproduce_analyses)
      summary: what was run and how it maps to the text  # optional
      notes: [explanations that hold for every row]     # optional
      rows:                                             # required, one table row group each
        - id: nmpc_exact                                # optional; ratio rows refer to it
          quantity: SS-RMS error 10-30 s (deg)          # required
          sweeps: exact                                 # sweep name(s) whose runs the row reads
          policy: NMPC                                  # policy label in those sweeps
          metric: ss_rmse_deg                           # a harness metric or one of DERIVED_METRICS
          window: [10, 30]                              # optional (ss_rmse_deg only): recompute over it
          index: 0                                      # optional: element of a list-valued metric
                                                        # (per step or iteration; 0 first, -1 last)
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
        - quantity: fixed point (m/s)
          analysis: poincare                            # reads a value of an analysis instead of runs
          metric: fixed_point_mps                       # one of the values the analysis declares
          paper: 1.037
          note: ...

Rows may use any metric of their sweeps' envs (each env's metric kind, :mod:`.metrics`); ``window``
only recomputes the knee's ``ss_rmse_deg``. A list-valued metric (per step, per iteration) without
``index`` is shown as the list; with ``index`` its element is the row's value (none where the list is
shorter). An analysis row's subject is its analysis's ``args.subject``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, TypedDict

from ..errors import ConfigError
from ..validation import check_keys
from .metrics import all_metrics, env_metric_kind, metric_table
from .report import format_value
from .reproduce_analyses import Analysis, parse_analysis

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

_SECTION_KEYS = ("title", "source", "kind", "order", "opt_in", "summary", "notes", "analyses", "rows")
_ROW_KEYS = ("id", "quantity", "sweeps", "policy", "metric", "window", "index", "model_subject", "paper", "approx",
             "kind", "ref", "acceptance", "note", "ratio", "analysis")
_ACCEPT_KEYS = ("op", "value", "subjects")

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
    ``paper`` maps ``"mean"`` and/or subject ids to the printed numbers. An analysis row has
    ``analysis`` (its name) and, as ``policy``, the analysis's label.
    """

    quantity: str
    note: str
    id: str | None = None
    sweeps: tuple[str, ...] = ()
    policy: str | None = None
    metric: str | None = None
    window: tuple[float, float] | None = None
    index: int | None = None
    model_subject: Any = None
    model_subject_ids: tuple[str | None, ...] = (None,)
    paper: Mapping[str, float] = field(default_factory=dict)
    approx: bool = False
    kind: str | None = None
    ref: str = ""
    acceptance: Acceptance | None = None
    ratio: tuple[str, str] | None = None
    analysis: str | None = None

    @property
    def key(self) -> str | None:
        """The metric's name in a run's values (window metrics are named ``metric@start-end``)."""
        if self.metric is None:
            return None
        if self.window is None:
            return self.metric
        return f"{self.metric}@{self.window[0]:g}-{self.window[1]:g}"

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"quantity": self.quantity}
        for name in ("id", "policy", "metric", "index", "kind", "analysis"):
            if getattr(self, name) is not None and not (name == "policy" and self.analysis is not None):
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
    order: int | None = None
    opt_in: bool = False
    analyses: tuple[Analysis, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"title": self.title, "source": self.source, "kind": self.kind}
        if self.order is not None:
            out["order"] = self.order
        if self.opt_in:
            out["opt_in"] = True
        if self.analyses:
            out["analyses"] = [a.to_dict() for a in self.analyses]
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


def _model_ids(sweep: Any) -> set[str | None]:
    from ..subjects import load_subject

    return {None if s is None else load_subject(s).id for s in sweep.model_subjects}


def _parse_acceptance(data: Any, where: str, subjects: set[str]) -> Acceptance:
    check_keys(data, where, _ACCEPT_KEYS)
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


class _RowCommon(TypedDict):
    """The fields a ratio row and a sweep row share."""

    id: str | None
    quantity: str
    note: str
    kind: str | None
    ref: str
    approx: bool


def _parse_index(data: Mapping[str, Any], where: str) -> int | None:
    value = data.get("index")
    if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
        raise ConfigError(f"{where}.index must be an integer (0 first, -1 last element), got {value!r}")
    if value is not None and "window" in data:
        raise ConfigError(f"{where}: index picks an element of a list-valued metric; window recomputes a "
                          "scalar one; drop one")
    return value


def _parse_analysis_row(data: Mapping[str, Any], common: _RowCommon, analyses: Mapping[str, Analysis],
                        where: str) -> PaperRow:
    clash = sorted({"sweeps", "policy", "window", "model_subject", "ratio"} & set(data))
    if clash:
        raise ConfigError(f"{where}: an analysis row reads its analysis, not runs; drop {clash}")
    name = data["analysis"]
    if name not in analyses:
        raise ConfigError(f"{where}.analysis must name an analysis of the section, one of {sorted(analyses)}; "
                          f"got {name!r}")
    a = analyses[name]
    metric = data.get("metric")
    if metric not in a.outputs:
        raise ConfigError(f"{where}.metric: analysis {name!r} ({a.entry}) gives {list(a.outputs)}, got {metric!r}")
    subjects = {a.subject} if a.subject else set()
    return PaperRow(**common, analysis=name, policy=a.label, metric=metric, index=_parse_index(data, where),
                    paper=_parse_paper_values(data.get("paper"), f"{where}.paper", subjects),
                    acceptance=(_parse_acceptance(data["acceptance"], f"{where}.acceptance", subjects)
                                if "acceptance" in data else None))


def _parse_row(data: Any, index: int, sweeps: Mapping[str, Any], ids: Mapping[str, PaperRow],
               where: str, analyses: Mapping[str, Analysis]) -> PaperRow:
    where = f"{where}.rows[{index}]"
    check_keys(data, where, _ROW_KEYS)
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
    common = _RowCommon(id=row_id, quantity=quantity, note=note, kind=kind, ref=ref, approx=approx)
    if "analysis" in data:
        return _parse_analysis_row(data, common, analyses, where)
    if "ratio" in data:
        clash = sorted({"sweeps", "policy", "metric", "window", "index", "model_subject"} & set(data))
        if clash:
            raise ConfigError(f"{where}: a ratio row takes its runs from the rows it divides; drop {clash}")
        pair = data["ratio"]
        if not (isinstance(pair, (list, tuple)) and len(pair) == 2 and all(p in ids for p in pair)):
            raise ConfigError(f"{where}.ratio must name two earlier rows by id, one of {sorted(ids)}; got {pair!r}")
        subjects = _row_subjects(ids[pair[0]], sweeps, analyses) | _row_subjects(ids[pair[1]], sweeps, analyses)
        return PaperRow(**common, ratio=(pair[0], pair[1]),
                        paper=_parse_paper_values(data.get("paper"), f"{where}.paper", subjects),
                        acceptance=(_parse_acceptance(data["acceptance"], f"{where}.acceptance", subjects)
                                    if "acceptance" in data else None))
    element = _parse_index(data, where)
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
                    index=element, model_subject=None if model in (None, "same") else model, model_subject_ids=model_ids,
                    paper=_parse_paper_values(data.get("paper"), f"{where}.paper", subjects),
                    acceptance=(_parse_acceptance(data["acceptance"], f"{where}.acceptance", subjects)
                                if "acceptance" in data else None))


def _model_id(value: Any, where: str) -> str | None:
    if value in (None, "same"):
        return None
    from ..subjects import load_subject

    try:
        return load_subject(value).id
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"{where}: {exc}") from exc


def _row_subjects(row: PaperRow, sweeps: Mapping[str, Any], analyses: Mapping[str, Analysis]) -> set[str]:
    if row.analysis is not None:
        subject = analyses[row.analysis].subject
        return {subject} if subject else set()
    return set().union(*(_subject_ids(sweeps[n]) for n in row.sweeps)) if row.sweeps else set()


def parse_paper_section(data: Any, sweeps: Sequence[Any], where: str = "config") -> PaperSection:
    """Validate a config's ``paper`` mapping against its sweeps (raises :class:`ConfigError`)."""
    where = f"{where}.paper"
    check_keys(data, where, _SECTION_KEYS)
    by_name = {s.name: s for s in sweeps}
    raw_analyses = data.get("analyses") or []
    if not isinstance(raw_analyses, (list, tuple)):
        raise ConfigError(f"{where}.analyses must be a list of analyses (keys: name, entry, args, label)")
    analyses: dict[str, Analysis] = {}
    for i, raw in enumerate(raw_analyses):
        a = parse_analysis(raw, f"{where}.analyses[{i}]")
        if a.name in analyses:
            raise ConfigError(f"{where}.analyses[{i}].name {a.name!r} is used by an earlier analysis")
        analyses[a.name] = a
    raw_rows = data.get("rows")
    if not isinstance(raw_rows, (list, tuple)) or not raw_rows:
        raise ConfigError(f"{where}.rows must be a non-empty list of rows (keys: {list(_ROW_KEYS)})")
    rows: list[PaperRow] = []
    ids: dict[str, PaperRow] = {}
    for i, raw in enumerate(raw_rows):
        row = _parse_row(raw, i, by_name, ids, where, analyses)
        rows.append(row)
        if row.id is not None:
            ids[row.id] = row
    notes = data.get("notes") or []
    if not isinstance(notes, (list, tuple)):
        raise ConfigError(f"{where}.notes must be a list of strings, got {notes!r}")
    order = data.get("order")
    if order is not None and (isinstance(order, bool) or not isinstance(order, int)):
        raise ConfigError(f"{where}.order must be an integer, got {order!r}")
    opt_in = data.get("opt_in", False)
    if not isinstance(opt_in, bool):
        raise ConfigError(f"{where}.opt_in must be true or false, got {opt_in!r}")
    return PaperSection(title=_text(data.get("title"), f"{where}.title"), order=order, opt_in=opt_in,
                        analyses=tuple(analyses.values()),
                        source=_text(data.get("source"), f"{where}.source"),
                        kind=_kind(data.get("kind"), f"{where}.kind"), rows=tuple(rows),
                        summary=_text(data.get("summary"), f"{where}.summary", required=False),
                        notes=tuple(_text(n, f"{where}.notes[{i}]") for i, n in enumerate(notes)))



__all__ = ["DERIVED_METRICS", "KINDS", "OPERATORS", "Acceptance", "PaperRow", "PaperSection", "parse_paper_section"]
