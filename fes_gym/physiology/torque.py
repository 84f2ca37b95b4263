"""Torque-length and torque-velocity families of the knee extensors (seed 000).

Angles are the anatomical knee angle ``phi`` (0 = full extension, flexion positive) and its rate.

* ``quadratic`` (ch. 2 eqs. 2.4-2.5, ch. 4 eq. 4.3, ch. 6 eq. 6.3):
  ``psi_l = c2 phi^2 + c1 phi + c0`` and ``psi_v = 1 + c3 phi_dot`` floored at 0 (the lower branch
  of 2.5). The upper branch ``c4`` of (2.5) is not identified in Table 2.1 or 6.1 and, as in
  ch. 4/6, is not used. The parabola turns negative far from the fitted range; a muscle only pulls,
  so the product ``psi_l psi_v`` is floored at 0.
* ``gaussian`` (ch. 5, after eq. 5.6): ``psi_l = c1 exp(-(phi - c2)^2 / (2 c3))`` and
  ``psi_v = c4 (1 + tanh(c5 phi_dot + 1 / c4))``, strictly positive and smooth, which feedback
  linearization needs.
* ``quadratic_capped`` (ch. 7 sec. 7.1, the gait's six groups; ``shared/spec/gait.md`` sec. 8.2):
  ``psi_l`` as ``quadratic`` (floored at 0) and ``psi_v = clip(1 + c3 phi_dot, 0, c4)``: the
  concentric branch of ``quadratic`` with the eccentric cap ``c4 > 1`` that (2.5) and ch. 7 print.
  This is the extensor form; a flexor (pulling toward +phi) takes ``-phi_dot``.

Coefficients arrive as a sequence ``c`` indexed as in the text: for ``quadratic`` ``c[0..3] =
(c0, c1, c2, c3)``; for ``quadratic_capped`` ``c[0..4] = (c0, c1, c2, c3, c4)``; for ``gaussian`` ``c[1..5] = (c1, ..., c5)`` with ``c[0]`` unused.

The functions are built per backend by :func:`make_torque_functions` so that they close over the
backend's elementary functions (which lets numba compile them as well).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

from .backend import MATH, Ops

MUSCLE_FORMS = ("quadratic", "gaussian")
"""The knee extensors' families (the knee subjects' ``muscle_form``)."""
TORQUE_FORMS = (*MUSCLE_FORMS, "quadratic_capped")
"""Every family :func:`make_torque_functions` builds."""


def _identity(f: Callable) -> Callable:
    return f


class TorqueFunctions(NamedTuple):
    length: Callable[[Any, Any], Any]
    """``psi_l(phi, c)``: torque at full activation (N m)."""
    velocity: Callable[[Any, Any], Any]
    """``psi_v(phi_dot, c)``: dimensionless velocity factor."""
    gain: Callable[[Any, Any, Any], Any]
    """``psi_l psi_v`` (floored at 0): torque per unit ``activation * fatigue`` (N m)."""


def make_torque_functions(form: str, ops: Ops = MATH, compile: Callable = _identity) -> TorqueFunctions:
    """Torque-length, torque-velocity and their product for ``form`` on backend ``ops``.

    ``compile`` is applied to each function (identity, or ``numba.njit``).
    """
    exp, tanh, fmax, fmin = ops.exp, ops.tanh, ops.fmax, ops.fmin
    if form == "quadratic":
        def length(phi, c):
            return (c[2] * phi + c[1]) * phi + c[0]

        def velocity(phid, c):
            return fmax(1.0 + c[3] * phid, 0.0)

        length, velocity = compile(length), compile(velocity)

        def gain(phi, phid, c):
            return fmax(length(phi, c) * velocity(phid, c), 0.0)
    elif form == "quadratic_capped":
        def length(phi, c):
            return fmax((c[2] * phi + c[1]) * phi + c[0], 0.0)

        def velocity(phid, c):
            return fmin(fmax(1.0 + c[3] * phid, 0.0), c[4])

        length, velocity = compile(length), compile(velocity)

        def gain(phi, phid, c):
            return length(phi, c) * velocity(phid, c)
    elif form == "gaussian":
        def length(phi, c):
            d = phi - c[2]
            return c[1] * exp(-d * d / (2.0 * c[3]))

        def velocity(phid, c):
            return c[4] * (1.0 + tanh(c[5] * phid + 1.0 / c[4]))

        length, velocity = compile(length), compile(velocity)

        def gain(phi, phid, c):
            return length(phi, c) * velocity(phid, c)
    else:
        raise ValueError(f"muscle form must be one of {TORQUE_FORMS}, got {form!r}")
    return TorqueFunctions(length, velocity, compile(gain))
