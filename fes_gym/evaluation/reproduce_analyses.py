"""Analyses of a reproduce config: computations that are not episodes of an env (a Poincare fixed
point, a sequence of optimal-control solves), with their results stored like runs.

A config's ``paper`` section may list analyses::

    analyses:
      - name: poincare                                   # rows refer to it (required)
        entry: fes_gym.evaluation.reproduce_walker:zero_dynamics_poincare   # module:function (required)
        args: {subject: grizzle2001/walker3}             # keyword arguments (optional)
        label: zero dynamics                             # the report's policy column (default: name)

The function is an :func:`analysis`: it declares the names of the values it returns, so that a row
naming an unknown value fails when the config is loaded, not when the report is written. It returns
a mapping of those names to numbers or lists of numbers (a row's ``index`` picks one element).
``args["subject"]``, when given, is the subject the report shows. Results are stored as
``analyses/<name>.json`` in the experiment's results folder (with the entry, the arguments and the
wall time) and reused while the entry and arguments are unchanged, as finished runs are.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from ..errors import ConfigError
from ..registry import load_entry
from ..validation import check_keys
from . import results as rs

ANALYSIS_KEYS = ("name", "entry", "args", "label")
ANALYSIS_FOLDER = "analyses"

F = TypeVar("F", bound=Callable[..., Mapping[str, Any]])


def analysis(*outputs: str) -> Callable[[F], F]:
    """Mark a function as a reproduce analysis returning the values named ``outputs``."""
    def mark(fn: F) -> F:
        fn.analysis_outputs = tuple(outputs)  # type: ignore[attr-defined]
        return fn
    return mark


@dataclass(frozen=True)
class Analysis:
    """One analysis of a ``paper`` section (see the module docstring)."""

    name: str
    entry: str
    args: Mapping[str, Any] = field(default_factory=dict)
    label: str = ""
    outputs: tuple[str, ...] = ()
    subject: str | None = None

    @property
    def run_id(self) -> str:
        return f"{ANALYSIS_FOLDER}/{self.name}"

    def spec(self) -> dict[str, Any]:
        """What identifies a stored result (a changed entry or argument reruns it)."""
        return {"analysis": self.name, "entry": self.entry, "args": _plain(self.args)}

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "entry": self.entry}
        if self.args:
            out["args"] = dict(self.args)
        if self.label != self.name:
            out["label"] = self.label
        return out


def _plain(value: Any) -> Any:
    """``value`` as JSON gives it back (tuples as lists, numpy as plain numbers), so stored and planned
    specs compare equal."""
    return json.loads(json.dumps(rs.jsonable(value)))


def parse_analysis(data: Any, where: str) -> Analysis:
    """Validate one analysis mapping; its entry is imported to read the values it declares."""
    check_keys(data, where, ANALYSIS_KEYS)
    name, entry = data.get("name"), data.get("entry")
    if not isinstance(name, str) or not name or "/" in name:
        raise ConfigError(f"{where}.name must be a non-empty string without '/', got {name!r}")
    if not isinstance(entry, str):
        raise ConfigError(f"{where}.entry must be 'module:function', got {entry!r}")
    try:
        fn = load_entry(entry)
    except (ImportError, AttributeError) as exc:
        raise ConfigError(f"{where}.entry {entry!r} cannot be imported: {exc}") from exc
    outputs = getattr(fn, "analysis_outputs", None)
    if not callable(fn) or outputs is None:
        raise ConfigError(f"{where}.entry {entry!r} is not a reproduce analysis (decorate it with "
                          "fes_gym.evaluation.reproduce_analyses.analysis)")
    args = data.get("args") or {}
    if not isinstance(args, Mapping) or not all(isinstance(k, str) for k in args):
        raise ConfigError(f"{where}.args must be a mapping of keyword arguments, got {args!r}")
    label = data.get("label", name)
    if not isinstance(label, str) or not label:
        raise ConfigError(f"{where}.label must be a non-empty string, got {label!r}")
    subject = args.get("subject")
    if subject is not None:
        from ..subjects import load_subject

        try:
            subject = load_subject(subject).id
        except (ValueError, TypeError) as exc:
            raise ConfigError(f"{where}.args.subject: {exc}") from exc
    return Analysis(name=name, entry=entry, args=dict(args), label=label, outputs=tuple(outputs), subject=subject)


def analysis_record(a: Analysis, values: Mapping[str, Any], wall_s: float) -> dict[str, Any]:
    """A run-like record of an analysis result (what the report's rows read)."""
    return {"run_id": a.run_id, "spec": a.spec(), "subject": a.subject or "–", "model_subject": None,
            "metrics": _plain(dict(values)), "wall_s": wall_s}


def stored_analysis(a: Analysis, out_dir: Path) -> dict[str, Any] | None:
    """The stored result of ``a`` under the experiment folder ``out_dir`` if its spec still matches."""
    path = out_dir / f"{a.run_id}.json"
    if not path.exists():
        return None
    record = json.loads(path.read_text())
    return record if record.get("spec") == a.spec() else None


def run_analysis(a: Analysis, out_dir: Path, force: bool = False) -> tuple[dict[str, Any], bool]:
    """``(record, ran)``: the stored result of ``a``, else (or with ``force``) computed and stored."""
    if not force:
        stored = stored_analysis(a, out_dir)
        if stored is not None:
            return stored, False
    start = time.perf_counter()
    values = load_entry(a.entry)(**a.args)
    wall = time.perf_counter() - start
    missing = [k for k in a.outputs if k not in values]
    if missing:
        raise ConfigError(f"analysis {a.name!r} ({a.entry}) returned no {missing}; it declares {list(a.outputs)}")
    record = analysis_record(a, {k: values[k] for k in a.outputs}, wall)
    rs.write_text(out_dir / f"{a.run_id}.json", json.dumps(record, indent=1) + "\n")
    return record, True


__all__ = ["ANALYSIS_FOLDER", "Analysis", "analysis", "analysis_record", "parse_analysis", "run_analysis",
           "stored_analysis"]
