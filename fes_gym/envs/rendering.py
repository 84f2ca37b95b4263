"""Off-screen pygame renderer of the seated knee-extension rig (``render_mode="rgb_array"``).

The picture follows the style of Gymnasium's classic-control renderers (white background,
flat shapes, ``pygame.gfxdraw`` anti-aliasing) and is drawn on an off-screen
:class:`pygame.Surface`, so no display, window or video driver is needed. Everything that does
not change between frames (floor, seat, trunk, thigh, gauge frames, labels) is drawn once per
image size and cached at module level; a frame then costs one blit plus a few primitives.

Scene, seen from the subject's right side (subject faces right)::

        head
         |        trunk against the backrest          [u] [mu] [i]   <- gauges
         |
        hip ======= thigh (quadriceps on top) ===== knee (motor)
      [ seat ]                                        \\
         |                                             \\  shank, angle theta + theta_eq
         |                                              o  ankle pad of the machine's lever
    ___ floor ___________________________________________________

Only :func:`render_knee` is public.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # imported lazily at run time (rendering is optional)
    import pygame

__all__ = ["render_knee", "STIM_COLOR_OFF", "STIM_COLOR_ON"]

# --------------------------------------------------------------------------------------------
# Colours (RGB). Documented in :func:`render_knee`.
# --------------------------------------------------------------------------------------------
BACKGROUND = (255, 255, 255)
LIMB = (70, 80, 125)            # thigh, trunk, head and the actual shank (solid)
JOINT = (129, 132, 203)         # hip / knee axle (Gymnasium cart-pole axle colour)
SEAT = (120, 120, 120)
SEAT_FRAME = (160, 160, 160)
FLOOR = (0, 0, 0)
REFERENCE = (40, 170, 70)       # ghost shank of the reference angle (thin green line)
PAD = (202, 152, 101)           # ankle roller pad (Gymnasium cart-pole pole colour)
LEVER = (150, 150, 150)
GAUGE_FRAME = (0, 0, 0)
GAUGE_NA = (200, 200, 200)      # cross drawn in a gauge whose quantity was not given
STIM_COLOR_OFF = (200, 200, 200)   # quadriceps / stimulation colour at u = 0 (light grey)
STIM_COLOR_ON = (220, 30, 30)      # ... at u = 1 (red); linear in between
FATIGUE_RESTED = (60, 170, 60)     # mu = 1 (rested): green
FATIGUE_TIRED = (230, 140, 20)     # mu = 0: orange; linear in between
MOTOR_POS = (40, 90, 220)          # positive motor current (extending torque): blue
MOTOR_NEG = (150, 60, 200)         # negative motor current (flexing torque): purple
TEXT = (0, 0, 0)

# Geometry as fractions of the image size ``s``; the knee sits at the centre (s/2, s/2).
_THIGH_LEN = 0.26
_SHANK_LEN = 0.34
_THIGH_W = 0.060
_SHANK_W = 0.044
_FOOT_LEN = 0.060
_PAD_R = 0.024
_MOTOR_R = 0.030
_GAUGE_X = (0.72, 0.81, 0.90)   # left edges of the u, mu and i gauges
_GAUGE_W = 0.040
_GAUGE_TOP = 0.06
_GAUGE_H = 0.30

# Module-level lazy caches.
_pygame = None
_gfxdraw = None
_font_cache: dict[int, pygame.font.Font] = {}
_font_ok: bool | None = None
_static_cache: dict[int, pygame.Surface] = {}
_frame_cache: dict[int, pygame.Surface] = {}


def _import_pygame():
    global _pygame, _gfxdraw
    if _pygame is None:
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        try:
            import pygame
            from pygame import gfxdraw
        except ImportError as exc:  # pragma: no cover - pygame is a declared dependency
            raise ImportError(
                "pygame is needed for rendering; install it with `pip install pygame`") from exc
        _pygame, _gfxdraw = pygame, gfxdraw
    return _pygame, _gfxdraw


def _font(size: int):
    """A cached default font scaled to ``size``, or ``None`` where pygame has no font module."""
    global _font_ok
    if _font_ok is False:
        return None
    if size in _font_cache:
        return _font_cache[size]
    pygame, _ = _import_pygame()
    try:
        pygame.font.init()
        if not pygame.font.get_init():
            raise RuntimeError("pygame.font did not initialise")
        font = pygame.font.Font(None, max(10, int(round(0.045 * size))))
    except Exception:  # NotImplementedError (module missing), pygame.error, RuntimeError ...
        _font_ok = False
        return None
    _font_ok = True
    _font_cache[size] = font
    return font


def _unit(x: float | None) -> float:
    """``x`` clipped to [0, 1]; ``None`` and NaN count as 0."""
    if x is None or math.isnan(float(x)):
        return 0.0
    return min(max(float(x), 0.0), 1.0)


RGB = tuple[int, int, int]


def _lerp(c0: RGB, c1: RGB, t: float) -> RGB:
    (r0, g0, b0), (r1, g1, b1) = c0, c1
    return int(round(r0 + (r1 - r0) * t)), int(round(g0 + (g1 - g0) * t)), int(round(b0 + (b1 - b0) * t))


def _ipt(p) -> tuple[int, int]:
    return int(round(p[0])), int(round(p[1]))


def _segment(gfx, surf, p0, p1, width: float, color, caps: bool = True) -> None:
    """Anti-aliased thick segment from ``p0`` to ``p1`` (rounded caps when ``caps``)."""
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    n = math.hypot(dx, dy)
    if n == 0.0:
        return
    ox, oy = -dy / n * width / 2.0, dx / n * width / 2.0
    poly = [_ipt((p0[0] + ox, p0[1] + oy)), _ipt((p1[0] + ox, p1[1] + oy)),
            _ipt((p1[0] - ox, p1[1] - oy)), _ipt((p0[0] - ox, p0[1] - oy))]
    gfx.aapolygon(surf, poly, color)
    gfx.filled_polygon(surf, poly, color)
    if caps:
        r = max(1, int(round(width / 2.0)))
        for p in (p0, p1):
            x, y = _ipt(p)
            gfx.aacircle(surf, x, y, r, color)
            gfx.filled_circle(surf, x, y, r, color)


def _disc(gfx, surf, c, r: float, color) -> None:
    x, y = _ipt(c)
    r = max(1, int(round(r)))
    gfx.aacircle(surf, x, y, r, color)
    gfx.filled_circle(surf, x, y, r, color)


def _rect(gfx, surf, x0: float, y0: float, x1: float, y1: float, color) -> None:
    """Filled axis-aligned rectangle between the two corners (any order)."""
    xa, xb = sorted((int(round(x0)), int(round(x1))))
    ya, yb = sorted((int(round(y0)), int(round(y1))))
    if xb > xa and yb > ya:
        gfx.box(surf, (xa, ya, xb - xa, yb - ya), color)


def _gauge_rect(size: int, k: int) -> tuple[float, float, float, float]:
    x0 = _GAUGE_X[k] * size
    y0 = _GAUGE_TOP * size
    return x0, y0, x0 + _GAUGE_W * size, y0 + _GAUGE_H * size


def _static(size: int):
    """Cached background of one image size: everything that does not move."""
    surf = _static_cache.get(size)
    if surf is not None:
        return surf
    pygame, gfx = _import_pygame()
    s = float(size)
    surf = pygame.Surface((size, size), 0, 32)
    surf.fill(BACKGROUND)
    kx, ky = s / 2.0, s / 2.0
    hip = (kx - _THIGH_LEN * s, ky)
    tw = _THIGH_W * s

    # Floor, seat post and base, seat cushion and backrest.
    floor_y = 0.94 * s
    gfx.hline(surf, 0, size - 1, int(floor_y), FLOOR)
    post_x = hip[0] + 0.02 * s
    seat_top = ky + tw / 2.0
    seat_bot = seat_top + 0.035 * s
    _segment(gfx, surf, (post_x, seat_bot), (post_x, floor_y - 0.012 * s), 0.022 * s,
             SEAT_FRAME, caps=False)
    _rect(gfx, surf, post_x - 0.10 * s, floor_y - 0.012 * s, post_x + 0.10 * s, floor_y,
          SEAT_FRAME)
    _rect(gfx, surf, hip[0] - 0.07 * s, seat_top, kx - 0.045 * s, seat_bot, SEAT)
    _segment(gfx, surf, (hip[0] - 0.065 * s, seat_bot), (hip[0] - 0.085 * s, ky - 0.30 * s),
             0.022 * s, SEAT)

    # Trunk, head, thigh and hip joint of the subject.
    shoulder = (hip[0] - 0.025 * s, ky - 0.29 * s)
    _segment(gfx, surf, hip, shoulder, 0.075 * s, LIMB)
    _disc(gfx, surf, (shoulder[0] + 0.015 * s, shoulder[1] - 0.07 * s), 0.045 * s, LIMB)
    _segment(gfx, surf, hip, (kx, ky), tw, LIMB)
    _disc(gfx, surf, hip, 0.012 * s, JOINT)

    # Gauge frames: u (stimulation), mu (fatigue), i (motor current, zero in the middle).
    font = _font(size)
    for k, label in enumerate(("u", "mu", "i")):
        x0, y0, x1, y1 = _gauge_rect(size, k)
        gfx.rectangle(surf, (int(x0), int(y0), int(x1 - x0) + 1, int(y1 - y0) + 1), GAUGE_FRAME)
        if k == 2:
            ym = int(round((y0 + y1) / 2.0))
            gfx.hline(surf, int(x0) - 3, int(x1) + 3, ym, GAUGE_FRAME)
        if font is not None:
            img = font.render(label, True, TEXT)
            surf.blit(img, (int((x0 + x1) / 2.0 - img.get_width() / 2.0), int(y1 + 0.01 * s)))
    _static_cache[size] = surf
    return surf


def render_knee(theta: float, reference: float, theta_eq: float, stimulation: float,
                fatigue: float | None, motor_current: float | None, i_max: float | None,
                time: float, size: int = 500) -> np.ndarray:
    """Draw one frame of the seated knee-extension rig as an RGB image.

    The subject sits on a leg-extension machine, seen from the right side: the trunk rests
    against the backrest, the thigh is horizontal (fixed) from the hip to the knee at the image
    centre, and the shank hangs from the knee. The shank makes the angle ``theta + theta_eq``
    with the downward vertical (0 = hanging straight down, positive = swung forward/up towards
    extension), i.e. the anatomical knee angle is ``phi = pi/2 - theta - theta_eq`` (0 = full
    extension, shank in line with the thigh).

    Parameters
    ----------
    theta : float
        Shank angle of the plant (rad); drawn at ``theta + theta_eq`` from the vertical.
    reference : float
        Reference value of ``theta`` (rad), drawn as a thin ghost shank.
    theta_eq : float
        Offset of ``theta`` from the vertical (rad), ``plant.p["theta_eq"]``.
    stimulation : float
        FES stimulation level ``u`` in [0, 1] (clipped).
    fatigue : float or None
        Fatigue state ``mu`` in [0, 1] (1 = rested); ``None`` greys its gauge out.
    motor_current : float or None
        Motor current ``i`` (A, signed); ``None`` greys its gauge out.
    i_max : float or None
        Current limit (A) that fills the motor gauge. If ``None``, non-finite or not positive,
        the gauge shows ``tanh(i)`` instead.
    time : float
        Simulation time (s), printed in the top-left corner when pygame has a font module.
    size : int, default 500
        Width and height of the image in pixels.

    Returns
    -------
    numpy.ndarray
        ``(size, size, 3)`` array of ``uint8`` RGB values (row = image y, downwards).

    Notes
    -----
    Colour meaning:

    * white background, black floor line, grey seat and frame;
    * dark slate blue (``LIMB``): the subject (trunk, head, thigh) and the **actual** shank
      with its foot, solid;
    * thin green line with a hollow ankle circle (``REFERENCE``): the **reference** shank;
    * quadriceps (ellipse on top of the thigh) and the left gauge ``u``: stimulation, linear
      from light grey (``STIM_COLOR_OFF``, u = 0) to red (``STIM_COLOR_ON``, u = 1); the gauge
      height is ``u``;
    * middle gauge ``mu``: fatigue state, height ``mu``, green when rested (mu = 1) to orange
      (mu = 0);
    * right gauge ``i``: motor current ``i / i_max`` drawn from the middle line, upwards and
      blue for positive (extending) current, downwards and purple for negative current; the
      knee axle (motor) takes the same colour, shaded by ``|i| / i_max``;
    * tan disc on a grey lever: the machine's ankle pad;
    * a light grey cross in a gauge: the quantity was not given (``None``).

    pygame is imported lazily; only an off-screen :class:`pygame.Surface` is used (no display).
    Static parts, the frame surface and the font are cached per ``size`` at module level, so a
    500 px frame takes well under 2 ms.
    """
    size = int(size)
    if size < 16:
        raise ValueError(f"size must be at least 16 pixels, got {size}")
    pygame, gfx = _import_pygame()
    s = float(size)
    surf = _frame_cache.get(size)
    if surf is None:
        surf = _frame_cache[size] = pygame.Surface((size, size), 0, 32)
    surf.blit(_static(size), (0, 0))

    kx, ky = s / 2.0, s / 2.0
    knee = (kx, ky)
    tw, sw = _THIGH_W * s, _SHANK_W * s
    L = _SHANK_LEN * s
    u = _unit(stimulation)
    stim_color = _lerp(STIM_COLOR_OFF, STIM_COLOR_ON, u)

    # Quadriceps: ellipse on the anterior (upper) side of the thigh.
    thigh_len = _THIGH_LEN * s
    qx = int(round(kx - 0.52 * thigh_len))
    qy = int(round(ky - tw * 0.42))
    qa, qb = int(round(0.36 * thigh_len)), max(2, int(round(0.32 * tw)))
    gfx.aaellipse(surf, qx, qy, qa, qb, stim_color)
    gfx.filled_ellipse(surf, qx, qy, qa, qb, stim_color)

    # Actual shank, foot and the machine's ankle pad on its lever.
    alpha = float(theta) + float(theta_eq)
    if math.isfinite(alpha):
        d = (math.sin(alpha), math.cos(alpha))         # along the shank, knee -> ankle
        f = (math.cos(alpha), -math.sin(alpha))        # anterior (toes) direction
        ankle = (kx + L * d[0], ky + L * d[1])
        pad_off = 0.86 * L
        pad = (kx + pad_off * d[0] + (sw / 2.0 + _PAD_R * s) * f[0],
               ky + pad_off * d[1] + (sw / 2.0 + _PAD_R * s) * f[1])
        _segment(gfx, surf, knee, pad, 0.008 * s, LEVER)
        _segment(gfx, surf, knee, ankle, sw, LIMB)
        toe = (ankle[0] + _FOOT_LEN * s * f[0], ankle[1] + _FOOT_LEN * s * f[1])
        _segment(gfx, surf, ankle, toe, 0.6 * sw, LIMB)
        _disc(gfx, surf, pad, _PAD_R * s, PAD)

    # Reference (ghost) shank: thin line on top, hollow circle at the ankle.
    beta = float(reference) + float(theta_eq)
    if math.isfinite(beta):
        ra = _ipt((kx + L * math.sin(beta), ky + L * math.cos(beta)))
        _segment(gfx, surf, knee, ra, max(2.0, 0.006 * s), REFERENCE)
        r = max(2, int(round(0.3 * sw)))
        gfx.aacircle(surf, ra[0], ra[1], r, REFERENCE)
        gfx.aacircle(surf, ra[0], ra[1], r + 1, REFERENCE)

    # Motor current as a fraction of i_max.
    frac = None
    if motor_current is not None and math.isfinite(float(motor_current)):
        i = float(motor_current)
        if i_max is not None and math.isfinite(float(i_max)) and float(i_max) > 0.0:
            frac = min(max(i / float(i_max), -1.0), 1.0)
        else:
            frac = math.tanh(i)

    # Knee axle (motor), tinted by the current.
    mcol = JOINT
    if frac is not None:
        mcol = _lerp(SEAT_FRAME, MOTOR_POS if frac >= 0.0 else MOTOR_NEG, abs(frac))
    _disc(gfx, surf, knee, _MOTOR_R * s, mcol)
    _disc(gfx, surf, knee, 0.35 * _MOTOR_R * s, BACKGROUND)

    # Gauges.
    def cross(k: int) -> None:
        x0, y0, x1, y1 = (int(round(v)) for v in _gauge_rect(size, k))
        gfx.line(surf, x0 + 2, y0 + 2, x1 - 2, y1 - 2, GAUGE_NA)
        gfx.line(surf, x0 + 2, y1 - 2, x1 - 2, y0 + 2, GAUGE_NA)

    x0, y0, x1, y1 = _gauge_rect(size, 0)
    _rect(gfx, surf, x0 + 1, y1 - u * (y1 - y0 - 1), x1, y1, stim_color)
    x0, y0, x1, y1 = _gauge_rect(size, 1)
    if fatigue is None:
        cross(1)
    else:
        mu = _unit(fatigue)
        _rect(gfx, surf, x0 + 1, y1 - mu * (y1 - y0 - 1), x1, y1,
              _lerp(FATIGUE_TIRED, FATIGUE_RESTED, mu))
    x0, y0, x1, y1 = _gauge_rect(size, 2)
    if frac is None:
        cross(2)
    else:
        ym = (y0 + y1) / 2.0
        _rect(gfx, surf, x0 + 1, ym, x1, ym - frac * (ym - y0 - 1),
              MOTOR_POS if frac >= 0.0 else MOTOR_NEG)
        gfx.hline(surf, int(x0) - 3, int(x1) + 3, int(round(ym)), GAUGE_FRAME)

    # Text line: time and anatomical knee angle.
    font = _font(size)
    if font is not None:
        phi = math.pi / 2.0 - alpha
        txt = f"t = {float(time):7.2f} s" if math.isfinite(float(time)) else "t = -"
        if math.isfinite(phi):
            txt += f"    knee phi = {math.degrees(phi):5.1f} deg"
        surf.blit(font.render(txt, True, TEXT), (int(0.02 * s), int(0.015 * s)))

    pix = pygame.surfarray.pixels3d(surf)          # (W, H, 3) view, locks the surface
    try:
        out = np.array(np.transpose(pix, (1, 0, 2)), dtype=np.uint8, order="C", copy=True)
    finally:
        del pix
    return out


# --------------------------------------------------------------------------------------------
# FES cycle (seed 001): crank, both legs from the plant's closed-chain kinematics.
# --------------------------------------------------------------------------------------------
__all__ += ["render_cycle"]

_CYCLE_VIEW = (-0.45, 1.05, -0.55, 0.85)  # x_min, x_max, y_min, y_max (m, hip at the origin)
CRANK = (90, 90, 90)
LEFT_LIMB = (150, 158, 200)  # the far (left) leg, drawn behind in a lighter shade
_cycle_frame_cache: dict[int, pygame.Surface] = {}


def render_cycle(hip_to_knee: np.ndarray, hip_to_pedal: np.ndarray, crank_centre: tuple[float, float],
                 trunk_angle: float, stimulation: np.ndarray, fatigue: np.ndarray,
                 motor_currents: np.ndarray, i_max: float, time: float, size: int = 400) -> np.ndarray:
    """Draw one frame of the rider on the recumbent FES cycle as an RGB image.

    Seen from the rider's right (x forward, y up, hip at the origin, as in ``shared/spec/cycle.md``
    sec. 2). Each leg is the closed chain hip - knee - pedal spindle; the crank arms join the pedals
    to the crank centre.

    Parameters
    ----------
    hip_to_knee, hip_to_pedal : array (2, 2)
        Knee and pedal positions (m) of the right (row 0) and left (row 1) leg.
    crank_centre : (float, float)
        Crank axle position (m).
    trunk_angle : float
        Trunk recline above the horizontal (rad); the trunk leans back from the hip.
    stimulation : array (6,)
        Emitted pulse width / pw_max per muscle (order RQ, RH, RG, LQ, LH, LG), clipped to [0, 1]:
        each muscle is drawn from grey (0) to red (1): quadriceps on the front of the thigh,
        hamstrings behind it, gluteals as a disc at the hip.
    fatigue : array (6,)
        mu per muscle (1 = rested); printed as the mean of each leg.
    motor_currents : array (1,) or (2,)
        Motor current(s) (A); the crank axle is tinted blue (forward) or purple (backward).
    i_max : float
        Current limit for the tint (A).
    time : float
        Simulation time (s), printed with pygame's font module where available.
    size : int, default 400
        Width and height of the image in pixels.

    Returns
    -------
    numpy.ndarray
        ``(size, size, 3)`` ``uint8`` RGB array.
    """
    pygame, gfx = _import_pygame()
    s = float(size)
    x0, x1, y0, y1 = _CYCLE_VIEW
    scale = s / max(x1 - x0, y1 - y0)

    def px(p) -> tuple[float, float]:
        return ((p[0] - x0) * scale, (y1 - p[1]) * scale)

    surf = _cycle_frame_cache.get(size)
    if surf is None:
        surf = _cycle_frame_cache[size] = pygame.Surface((size, size), 0, 32)
    surf.fill(BACKGROUND)
    knees, pedals = np.asarray(hip_to_knee, float), np.asarray(hip_to_pedal, float)
    stim = [_unit(v) for v in np.asarray(stimulation, float)]
    hip, centre = px((0.0, 0.0)), px(crank_centre)

    # Seat and trunk.
    back = (-math.cos(trunk_angle), math.sin(trunk_angle))
    shoulder = px((0.45 * back[0], 0.45 * back[1]))
    _segment(gfx, surf, px((-0.05, -0.06)), px((-0.05 + 0.5 * back[0], -0.06 + 0.5 * back[1])), 0.03 * s, SEAT)
    _segment(gfx, surf, px((-0.15, -0.07)), px((0.12, -0.07)), 0.03 * s, SEAT)
    _segment(gfx, surf, hip, shoulder, 0.07 * s, LIMB)
    _disc(gfx, surf, px((0.53 * back[0], 0.53 * back[1] + 0.05)), 0.04 * s, LIMB)
    _segment(gfx, surf, centre, px((crank_centre[0], y0 + 0.05)), 0.012 * s, SEAT_FRAME)
    gfx.hline(surf, 0, size - 1, int(px((0.0, y0 + 0.05))[1]), FLOOR)

    # Legs: left (far) first, then the crank, then the right (near) leg on top.
    def leg(side: int, colour) -> None:
        knee, pedal = px(knees[side]), px(pedals[side])
        thigh = np.subtract(knee, hip)
        normal = np.array([thigh[1], -thigh[0]]) / max(float(np.hypot(*thigh)), 1e-9)  # up/front of the thigh
        off = 0.022 * s
        m = 3 * side
        for k, sign in ((0, 1.0), (1, -1.0)):  # quadriceps above, hamstrings below
            a = np.add(hip, 0.25 * thigh) + sign * off * normal
            b = np.add(hip, 0.85 * thigh) + sign * off * normal
            _segment(gfx, surf, a, b, 0.018 * s, _lerp(STIM_COLOR_OFF, STIM_COLOR_ON, stim[m + k]))
        _segment(gfx, surf, hip, knee, 0.035 * s, colour)
        _segment(gfx, surf, knee, pedal, 0.028 * s, colour)
        _disc(gfx, surf, np.add(hip, (-0.03 * s, 0.02 * s)), 0.025 * s,
              _lerp(STIM_COLOR_OFF, STIM_COLOR_ON, stim[m + 2]))
        _disc(gfx, surf, knee, 0.01 * s, JOINT)

    leg(1, LEFT_LIMB)
    gfx.aacircle(surf, int(round(centre[0])), int(round(centre[1])), int(round(0.2 * scale)), CRANK)
    for side in (1, 0):
        _segment(gfx, surf, centre, px(pedals[side]), 0.012 * s, CRANK)
        _disc(gfx, surf, px(pedals[side]), 0.012 * s, JOINT)
    leg(0, LIMB)
    _disc(gfx, surf, hip, 0.012 * s, JOINT)

    currents = np.atleast_1d(np.asarray(motor_currents, float))
    frac = float(np.clip(np.mean(currents) / i_max, -1.0, 1.0)) if i_max > 0 and np.all(np.isfinite(currents)) else 0.0
    _disc(gfx, surf, centre, 0.03 * s, _lerp(SEAT_FRAME, MOTOR_POS if frac >= 0 else MOTOR_NEG, abs(frac)))

    font = _font(size)
    if font is not None:
        mu = np.asarray(fatigue, float)
        txt = f"t = {float(time):6.2f} s   mu R {np.mean(mu[:3]):.2f} L {np.mean(mu[3:]):.2f}"
        txt += "   i " + " ".join(f"{v:+.1f}" for v in currents) + " A"
        surf.blit(font.render(txt, True, TEXT), (int(0.02 * s), int(0.015 * s)))

    pix = pygame.surfarray.pixels3d(surf)
    try:
        out = np.array(np.transpose(pix, (1, 0, 2)), dtype=np.uint8, order="C", copy=True)
    finally:
        del pix
    return out
