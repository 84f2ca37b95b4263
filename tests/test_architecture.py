"""The scaffold's rules, checked on the source: the layer order, and no plant dispatch outside the
registry records."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import fes_gym
from fes_gym.registry import PLANTS, env_ids

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("fes_gym", "baselines", "agents")
RECORDS = ROOT / "fes_gym" / "records"


def test_import_layers_follow_the_contract():
    """physiology -> subjects -> plants/tasks -> envs -> evaluation -> baselines -> agents
    (pyproject.toml [tool.importlinter]); fes_gym reaches baselines/agents only through entry-point
    strings of the registry."""
    lint_imports = pytest.importorskip("importlinter.cli").lint_imports
    assert lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True) == 0


def _plant_tokens() -> dict[str, str]:
    """Plant names and env ids -> the plant they name."""
    tokens = {name: name for name in PLANTS}
    tokens.update({env_id: fes_gym.plant_of_env(env_id).name for env_id in env_ids()})
    return tokens


def _names_in(node: ast.AST, tokens: dict[str, str]) -> list[str]:
    """String constants from ``tokens`` in ``node`` or in a tuple/list/set literal it is."""
    items = node.elts if isinstance(node, (ast.Tuple, ast.List, ast.Set)) else [node]
    return [i.value for i in items if isinstance(i, ast.Constant) and i.value in tokens]


def plant_dispatch_sites(path: Path, tokens: dict[str, str]) -> list[str]:
    """Places where ``path`` compares with a plant name or env id, or keys a dict by one.

    A plant's own modules (the plant's name in the file or folder name: ``plants/knee.py``,
    ``agents/cycle_allocation.py``) may name their own plant: they are that plant, not a dispatch.
    """
    own = {name for name in set(tokens.values()) if name in path.stem or name in path.parent.name}
    tokens = {t: p for t, p in tokens.items() if p not in own}
    tree = ast.parse(path.read_text(), filename=str(path))
    sites = []
    for node in ast.walk(tree):
        found: list[str] = []
        if isinstance(node, ast.Compare):
            for operand in (node.left, *node.comparators):
                found += _names_in(operand, tokens)
        elif isinstance(node, ast.Dict):
            for key in node.keys:
                if key is not None:
                    found += _names_in(key, tokens)
        elif isinstance(node, ast.match_case):
            found += [c.value.value for c in ast.walk(node.pattern)
                      if isinstance(c, ast.MatchValue) and isinstance(c.value, ast.Constant)
                      and c.value.value in tokens]
        if found:
            sites.append(f"{path.relative_to(ROOT)}:{node.lineno}: {sorted(set(found))}")
    return sites


def test_no_module_tests_a_plant_name_outside_the_records():
    tokens = _plant_tokens()
    assert {"knee", "cycle", "fes_gym/KneeFES-v0"} <= set(tokens)
    sites = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            if RECORDS not in path.parents:
                sites += plant_dispatch_sites(path, tokens)
    assert not sites, "plant dispatch outside fes_gym/records/:\n" + "\n".join(sites)


def test_the_dispatch_scan_finds_what_it_looks_for(tmp_path):
    probe = ROOT / "tests" / "_dispatch_probe.py"
    probe.write_text('if kind == "cycle":\n    pass\nF = {"fes_gym/Cycle-v0": 1}\nok = x in ("knee", "other")\n')
    try:
        sites = plant_dispatch_sites(probe, _plant_tokens())
    finally:
        probe.unlink()
    assert len(sites) == 3


def test_package_is_typed():
    assert (Path(fes_gym.__file__).parent / "py.typed").is_file()
