"""Every golden case of :mod:`tests.golden` still behaves bit for bit as recorded."""

from __future__ import annotations

import json

import pytest
from golden import GOLDEN_FILE, cases

import fes_gym  # noqa: F401  (registers the envs)

GOLDEN = json.loads(GOLDEN_FILE.read_text())
CASES = dict(cases())


def test_every_case_is_recorded():
    assert sorted(CASES) == sorted(GOLDEN)


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_case(name):
    got, want = CASES[name](), GOLDEN[name]
    changed = sorted(k for k in want if k in got and got[k] != want[k])
    assert not changed, f"{name}: changed keys {changed}"
    assert not set(want) - set(got), f"{name}: keys {sorted(set(want) - set(got))} removed"
