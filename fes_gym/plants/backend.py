"""Which compute backend the plant kernels run on: one resolution for every plant and env."""

from __future__ import annotations

from typing import Any

from ..validation import check_choice

BACKENDS = ("numba", "numpy")
"""Backends a user may ask for: compiled numba kernels, or numpy (scalar paths run on ``math``)."""


def default_backend() -> str:
    """``"numba"`` where numba imports, else ``"numpy"``."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return "numpy"
    return "numba"


def resolve_backend(backend: Any | None = None) -> str:
    """``backend`` checked against :data:`BACKENDS`; ``None`` picks :func:`default_backend`."""
    if backend is None:
        return default_backend()
    return check_choice(backend, "backend", BACKENDS)
