"""Tests of the off-screen knee-rig renderer (fes_gym.envs.rendering): what it draws where.

That every env's frames are fresh C-contiguous ``uint8`` RGB arrays (copies, not the cached
surface) that follow the state is checked for every registered id in ``tests/test_envs_generic.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("pygame")

from fes_gym.envs import rendering  # noqa: E402
from fes_gym.envs.rendering import render_knee  # noqa: E402

SIZE = 500
THETA_EQ = 0.3


def frame(theta=0.2, reference=None, stimulation=0.5, fatigue=0.8, motor_current=1.0,
          i_max=4.0, t=1.0, size=SIZE, theta_eq=THETA_EQ):
    if reference is None:                       # ghost far away, pointing up-right
        reference = 2.2 - theta_eq
    return render_knee(theta, reference, theta_eq, stimulation, fatigue, motor_current, i_max,
                       t, size=size)


def shank_point(alpha, frac=0.7, size=SIZE, mirror=False):
    """Pixel (row, col) at ``frac`` of the shank length for shank angle ``alpha``."""
    L = rendering._SHANK_LEN * size
    sx = -math.sin(alpha) if mirror else math.sin(alpha)
    x = size / 2 + frac * L * sx
    y = size / 2 + frac * L * math.cos(alpha)
    return int(round(y)), int(round(x))


def is_white(px):
    return bool(np.all(px >= 250))


def test_size_and_background():
    img = frame()
    assert img.shape == (SIZE, SIZE, 3)
    small = frame(size=120)
    assert small.shape == (120, 120, 3)
    # mostly white background
    assert (img.min(axis=2) >= 250).mean() > 0.5


def test_image_changes_with_theta_and_reference():
    a = frame(theta=0.1)
    b = frame(theta=0.9)
    assert not np.array_equal(a, b)
    c = frame(theta=0.1, reference=0.5)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("theta", [0.2, 0.7])
def test_shank_drawn_along_expected_direction(theta):
    img = frame(theta=theta)
    alpha = theta + THETA_EQ
    r, c = shank_point(alpha)
    px = img[r, c].astype(int)
    assert not is_white(px)
    assert px.mean() < 160, f"shank pixel should be dark, got {px}"
    rm, cm = shank_point(alpha, mirror=True)
    assert is_white(img[rm, cm]), f"mirror position should be white, got {img[rm, cm]}"


def test_reference_ghost_drawn():
    alpha_ref = 1.2
    img = frame(theta=-THETA_EQ, reference=alpha_ref - THETA_EQ)   # shank hangs straight down
    r, c = shank_point(alpha_ref, frac=0.6)
    assert not is_white(img[r, c])
    rm, cm = shank_point(alpha_ref, frac=0.6, mirror=True)
    assert is_white(img[rm, cm])


def _quad_redness(img):
    s = SIZE
    cx = int(round(s / 2 - 0.52 * rendering._THIGH_LEN * s))
    cy = int(round(s / 2 - 0.42 * rendering._THIGH_W * s))
    patch = img[cy - 3:cy + 4, cx - 10:cx + 11].astype(float)
    return float(np.mean(patch[..., 0] - 0.5 * (patch[..., 1] + patch[..., 2])))


def test_stimulation_colours_quadriceps():
    off = frame(stimulation=0.0)
    half = frame(stimulation=0.5)
    on = frame(stimulation=1.0)
    r_off, r_half, r_on = _quad_redness(off), _quad_redness(half), _quad_redness(on)
    assert r_off < 10.0                          # light grey
    assert r_on > 100.0                          # red
    assert r_off < r_half < r_on


def test_stimulation_is_clipped():
    assert np.array_equal(frame(stimulation=1.0), frame(stimulation=3.0))
    assert np.array_equal(frame(stimulation=0.0), frame(stimulation=-1.0))


def test_optional_gauges_do_not_crash():
    for kwargs in (dict(fatigue=None), dict(motor_current=None), dict(i_max=None),
                   dict(fatigue=None, motor_current=None, i_max=None),
                   dict(motor_current=-3.0, i_max=float("inf")), dict(stimulation=float("nan"))):
        img = frame(**kwargs)
        assert img.shape == (SIZE, SIZE, 3)
    assert not np.array_equal(frame(fatigue=None), frame(fatigue=0.5))
    assert not np.array_equal(frame(motor_current=2.0), frame(motor_current=-2.0))


def test_without_font(monkeypatch):
    monkeypatch.setattr(rendering, "_font_ok", False)
    img = frame(t=3.5)
    assert img.shape == (SIZE, SIZE, 3)
