"""Result files: per-run trajectory and metrics, per-experiment ``results.json`` and ``results.csv``.

Layout of an experiment folder::

    OUT/
      runs/<run_id>/trajectory.npz   every numeric info key over time, actions, rewards, timings
      runs/<run_id>/metrics.json     the run's spec, metric parameters, metrics, diagnostics
      results.json                   config, conventions, every run's record, skipped and failed runs
      results.csv                    one row per run
      summary.md                     mean +/- std over seeds (see :mod:`.report`)
      plots/<task>__<subject>.png    one figure per subject x task (see :mod:`.plots`)

Every file is written to a temporary name and renamed into place, so an interrupted sweep leaves
only complete files; ``metrics.json`` is written after ``trajectory.npz`` and marks a run finished.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

TRAJECTORY_FILE = "trajectory.npz"
RECORD_FILE = "metrics.json"
RUN_COLUMNS = ("sweep", "env", "policy", "subject", "model_subject", "task", "seed")
PARAM_COLUMNS = ("ss_window_start_s", "ss_window_end_s", "failure_bound_deg", "failure_hold_s")


def slug(text: str) -> str:
    """File-name-safe form of a name (runs of other characters become ``-``)."""
    return re.sub(r"[^A-Za-z0-9._-]+", "-", str(text)).strip("-") or "x"


def _atomic_write(path: Path, write: Any, suffix: str = "") -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix + ".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    _atomic_write(Path(path), lambda fh: fh.write(text.encode()))


def jsonable(obj: Any) -> Any:
    """Plain JSON types: numpy scalars/arrays converted, non-finite floats as ``None``."""
    if isinstance(obj, Mapping):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    if obj is None or isinstance(obj, str):
        return obj
    return str(obj)


def write_json(path: Path, obj: Any) -> None:
    """Write ``obj`` as indented JSON atomically (see :func:`jsonable`)."""
    write_text(path, json.dumps(jsonable(obj), indent=2) + "\n")


def save_trajectory(path: Path, traj: Mapping[str, Any]) -> None:
    """``np.savez_compressed`` of the trajectory arrays, atomically."""
    arrays = {k: np.asarray(v) for k, v in traj.items()}
    # numpy's stub lets the ``**`` of arrays meet the ``allow_pickle: bool`` keyword (no key has that name).
    _atomic_write(Path(path), lambda fh: np.savez_compressed(fh, **arrays), suffix=".npz")  # type: ignore[arg-type]


def load_trajectory(path: Path) -> dict[str, np.ndarray]:
    """A stored trajectory (a run folder or its ``trajectory.npz``) as a dict of arrays."""
    path = Path(path)
    if path.is_dir():
        path = path / TRAJECTORY_FILE
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def read_record(run_dir: Path) -> dict[str, Any] | None:
    """The finished run's ``metrics.json`` (``None`` if the run has not finished)."""
    run_dir = Path(run_dir)
    if not (run_dir / RECORD_FILE).is_file() or not (run_dir / TRAJECTORY_FILE).is_file():
        return None
    try:
        return json.loads((run_dir / RECORD_FILE).read_text())
    except json.JSONDecodeError:
        return None


def csv_row(record: Mapping[str, Any], metric_names: Sequence[str]) -> dict[str, Any]:
    """The ``results.csv`` row of a run record."""
    spec, params = record["spec"], record["metric_params"]
    row = {
        "sweep": spec["sweep"], "env": spec["env"], "policy": spec["policy"]["label"],
        "subject": record["subject"], "model_subject": record.get("model_subject") or "",
        "task": record["task"], "seed": spec["seed"],
        "ss_window_start_s": params["ss_window"][0], "ss_window_end_s": params["ss_window"][1],
        "failure_bound_deg": params["failure_bound_deg"], "failure_hold_s": params["failure_hold_s"],
    }
    for name in metric_names:
        value = record["metrics"].get(name)
        row[name] = "" if value is None else value
    row["termination_reason"] = record.get("termination_reason") or ""
    row["run_dir"] = f"runs/{record['run_id']}"
    return row


def write_results(out_dir: Path, *, config: Mapping[str, Any], conventions: Mapping[str, Any],
                  records: Iterable[Mapping[str, Any]], metric_names: Sequence[str],
                  skipped: Sequence[Mapping[str, Any]], failed: Sequence[Mapping[str, Any]]) -> None:
    """Write ``results.json`` and ``results.csv`` for the finished runs."""
    records = list(records)
    out_dir = Path(out_dir)
    write_json(out_dir / "results.json", {"config": config, "conventions": conventions, "runs": records,
                                          "skipped": list(skipped), "failed": list(failed)})
    columns = list(RUN_COLUMNS + PARAM_COLUMNS) + list(metric_names) + ["termination_reason", "run_dir"]
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for rec in records:
        writer.writerow(jsonable(csv_row(rec, metric_names)))
    write_text(out_dir / "results.csv", buf.getvalue())
