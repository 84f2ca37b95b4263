"""Loading subjects from registered ids, files or mappings."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import Any

import yaml

from .schema import Subject

DATA_DIR = Path(__file__).parent / "data"
_FILE_KEYS = {"id", "plant", "muscle_form", "description", "assumptions", "parameters"}
_PARAM_KEYS = {"value", "unit", "source"}

SubjectLike = str | Path | Mapping[str, Any] | Subject


class _Yaml12FloatLoader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e-10`` (no dot) as a float, as YAML 1.2 and JSON do."""


_Yaml12FloatLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _registered() -> dict[str, Path]:
    """Subject id -> file, over fes-gym's data and every registered plant's ``subject_data``."""
    from ..registry import PLANTS

    return _scan((DATA_DIR, *(Path(r.subject_data) for r in PLANTS.values() if r.subject_data)))


@cache
def _scan(folders: tuple[Path, ...]) -> dict[str, Path]:
    return {f"{p.parent.name}/{p.stem}": p for folder in folders for p in sorted(folder.glob("*/*.yaml"))}


def list_subjects(plant: str | None = None) -> list[str]:
    """Ids of the registered subjects (``kirsch2016/P1`` ...: fes-gym's and the plants' own
    ``subject_data``), optionally of one plant."""
    ids = list(_registered())
    return ids if plant is None else [i for i in ids if _load_registered(i).plant == plant]


def subject_from_mapping(data: Mapping[str, Any], where: str = "subject mapping") -> Subject:
    """Build a :class:`Subject` from the file schema.

    ``parameters`` maps names to numbers or to ``{value, unit, source}``; ``plant`` defaults to
    ``"knee"`` and ``muscle_form`` to ``"quadratic"``.
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: expected a mapping, got {type(data).__name__}")
    unknown = sorted(set(data) - _FILE_KEYS)
    if unknown:
        raise ValueError(f"{where}: unknown field(s) {unknown}; allowed: {sorted(_FILE_KEYS)}")
    if "parameters" not in data:
        raise ValueError(f"{where}: missing field 'parameters'")
    params = data["parameters"]
    if not isinstance(params, Mapping):
        raise ValueError(f"{where}: field 'parameters' must be a mapping, got {type(params).__name__}")
    values: dict[str, Any] = {}
    sources: dict[str, str] = {}
    for name, entry in params.items():
        if isinstance(entry, Mapping):
            bad = sorted(set(entry) - _PARAM_KEYS)
            if bad:
                raise ValueError(f"{where}: parameter '{name}' has unknown field(s) {bad}; "
                                 f"allowed: {sorted(_PARAM_KEYS)}")
            if "value" not in entry:
                raise ValueError(f"{where}: parameter '{name}' is missing field 'value'")
            values[name] = entry["value"]
            sources[name] = str(entry.get("source", ""))
        else:
            values[name] = entry
    for key in ("id", "plant", "muscle_form", "description"):
        if key in data and not isinstance(data[key], str):
            raise ValueError(f"{where}: field '{key}' must be a string, got {type(data[key]).__name__}")
    assumptions = data.get("assumptions", [])
    if not isinstance(assumptions, list) or not all(isinstance(a, str) for a in assumptions):
        raise ValueError(f"{where}: field 'assumptions' must be a list of strings")
    return Subject(
        id=data.get("id", where),
        plant=data.get("plant", "knee"),
        muscle_form=data.get("muscle_form", "quadratic"),
        values=values,
        sources=sources,
        description=data.get("description", ""),
        assumptions=tuple(assumptions),
    )


def load_subject_file(path: str | Path) -> Subject:
    """Read a YAML or JSON subject file."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"subject file {path} does not exist")
    text = path.read_text()
    try:
        data = json.loads(text) if path.suffix == ".json" else yaml.load(text, Loader=_Yaml12FloatLoader)
    except (yaml.YAMLError, json.JSONDecodeError) as exc:
        raise ValueError(f"subject file {path}: not valid {'JSON' if path.suffix == '.json' else 'YAML'}: {exc}") from exc
    return subject_from_mapping(data, where=f"subject file {path}")


@cache
def _load_registered(subject_id: str) -> Subject:
    return load_subject_file(_registered()[subject_id])


def load_subject(subject: SubjectLike) -> Subject:
    """Resolve a registered id, a path to a YAML/JSON file, a mapping, or a :class:`Subject`."""
    if isinstance(subject, Subject):
        return subject
    if isinstance(subject, Mapping):
        return subject_from_mapping(subject)
    if isinstance(subject, (str, Path)):
        key = str(subject)
        if key in _registered():
            return _load_registered(key)
        path = Path(key)
        if path.suffix in (".yaml", ".yml", ".json"):
            return load_subject_file(path)
        raise ValueError(f"unknown subject {key!r}: use one of {list_subjects()}, "
                         "a path to a .yaml/.json file, or a mapping")
    raise ValueError(f"subject must be an id, a path, a mapping or a Subject, got {type(subject).__name__}")
