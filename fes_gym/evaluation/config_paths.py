"""Where the shipped configs and models are, and relative paths in experiment configs.

fes-gym ships ``configs/`` and ``models/`` with the package: a wheel holds them as
``fes_gym/shipped/{configs,models}`` (pyproject ``package-dir``), a source checkout (editable
install, ``PYTHONPATH``) beside the package, at the repository root. :func:`shipped_root` is that
folder; :func:`shipped_path` looks a relative path up in the working directory first, then there.

Relative paths inside a config are resolved against the working directory, else the config's
root: the folder holding the ``configs/`` folder above it (else the file's grandparent). Subject
files (``subjects``, ``model_subjects``, a ``paper`` row's ``model_subject``) and the paths of
prefixed policy specs (``ppo:models/...``) that do not exist relative to the working directory but
do under the root are rewritten relative to the working directory; a rewritten policy keeps its
original spec as its label, so results are named as before.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import ConfigError

SUBJECT_SUFFIXES = (".yaml", ".yml", ".json")

PACKAGE = "fes_gym"
SHIPPED_FOLDER = "shipped"
"""The folder of the package that holds ``configs/`` and ``models/`` in a wheel."""


def shipped_root() -> Path:
    """The folder holding the shipped ``configs/`` and ``models/``: the installed package's
    ``shipped`` folder (a wheel), else the source checkout the package was imported from."""
    package = resources.files(PACKAGE)
    data = package / SHIPPED_FOLDER
    if isinstance(data, Path) and data.is_dir():
        return data
    return Path(str(package)).resolve().parent


def find_shipped(relative: str | Path, directory: bool = False) -> Path | None:
    """``relative`` in the working directory, else among the shipped files (:func:`shipped_root`;
    an absolute path is itself), else ``None``."""
    for candidate in (Path(relative), shipped_root() / relative):
        if candidate.is_dir() if directory else candidate.is_file():
            return candidate
    return None


def shipped_path(relative: str | Path, directory: bool, flag: str) -> Path:
    """:func:`find_shipped`, or ``ConfigError`` naming ``flag`` (the option that picks another one)."""
    found = find_shipped(relative, directory)
    if found is None:
        raise ConfigError(f"no {relative} in {Path.cwd()} or among the files shipped with fes-gym "
                          f"({shipped_root()}); pass {flag}")
    return found


def repository_root(path: Path) -> Path:
    """The folder holding ``configs/`` above a config file (else the file's grandparent)."""
    resolved = Path(path).resolve()
    for parent in resolved.parents:
        if parent.name == "configs":
            return parent.parent
    return resolved.parents[2] if len(resolved.parents) > 2 else resolved.parent


def _moved(value: str, root: Path) -> Any:
    """``value`` relative to the working directory if only ``root / value`` exists, else ``None``."""
    path = Path(value)
    if path.is_absolute() or path.exists() or not (root / value).exists():
        return None
    return os.path.relpath(root / value)


def resolve_config_paths(data: Any, root: Path) -> Any:
    """``data`` (a parsed experiment config, changed in place) with its relative paths resolved."""
    from ..subjects import list_subjects

    if not isinstance(data, Mapping):
        return data
    registered = set(list_subjects())

    def subject(value: Any) -> Any:
        if isinstance(value, str) and value not in registered and Path(value).suffix in SUBJECT_SUFFIXES:
            return _moved(value, root) or value
        return value

    def fix_keys(items: Any, keys: Sequence[str]) -> None:
        for item in items if isinstance(items, list) else []:
            for key in keys if isinstance(item, dict) else ():
                if isinstance(item.get(key), list):
                    item[key] = [subject(v) for v in item[key]]
                elif key in item:
                    item[key] = subject(item[key])

    def policy(spec: Any) -> Any:
        name = spec.get("name") if isinstance(spec, dict) else spec
        if not isinstance(name, str) or ":" not in name:
            return spec
        prefix, _, arg = name.partition(":")
        moved = _moved(arg, root)
        if moved is None:
            return spec
        out = dict(spec) if isinstance(spec, dict) else {}
        out.setdefault("label", name)
        out["name"] = f"{prefix}:{moved}"
        return out

    sweeps = data.get("sweeps")
    fix_keys(sweeps, ("subjects", "model_subjects"))
    for sweep in sweeps if isinstance(sweeps, list) else []:
        if isinstance(sweep, dict) and isinstance(sweep.get("policies"), list):
            sweep["policies"] = [policy(p) for p in sweep["policies"]]
    paper = data.get("paper")
    fix_keys(paper.get("rows") if isinstance(paper, Mapping) else None, ("model_subject",))
    return data
