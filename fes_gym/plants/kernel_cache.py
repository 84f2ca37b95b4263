"""The plants' kernels cached per configuration, and pickling of their holders by reference.

A kernel (a numba dispatcher or a plain closure over a backend's functions) does not pickle: a
closure has no importable name, and a dispatcher would carry its source and compile again. Every
kernel comes from a factory decorated with :func:`kernel_factory`, which builds it once per
configuration and remembers which call made it. A class that holds kernels derives from
:class:`HoldsKernels`: its pickled (and deep-copied) state names each kernel by that call, made
again on unpickling (in a new process it is built anew and loads from numba's disk cache), and
keeps views of its own arrays as views.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable
from typing import Any, NamedTuple, ParamSpec, TypeVar

import numpy as np

P = ParamSpec("P")
T = TypeVar("T")


class KernelRef(NamedTuple):
    """A kernel named by the factory call that made it (``item``: its position in a tuple result)."""

    factory: Callable[..., Any]
    args: tuple
    item: int | None = None

    def resolve(self) -> Any:
        out = self.factory(*self.args)
        return out if self.item is None else out[self.item]


_ORIGINS: dict[int, tuple[Any, KernelRef]] = {}
"""``id(kernel) -> (kernel, ref)``; kernels live as long as the process (the factories cache them),
so an id is never reused for another object."""


def kernel_factory(f: Callable[P, T]) -> Callable[P, T]:
    """Cache ``f`` per configuration (its arguments, defaults filled in) and record each result,
    and each item of a tuple result, so that :class:`HoldsKernels` can pickle it by reference."""
    signature = inspect.signature(f)
    if any(p.kind not in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in signature.parameters.values()):
        raise TypeError(f"kernel_factory: {f.__qualname__} may take only positional-or-keyword parameters")
    call: Callable[..., T] = f  # called with the bound arguments, all positional

    @functools.cache
    def build(*args: Any) -> Any:
        out = call(*args)
        _ORIGINS.setdefault(id(out), (out, KernelRef(factory, args)))
        if isinstance(out, tuple):
            for i, item in enumerate(out):
                _ORIGINS.setdefault(id(item), (item, KernelRef(factory, args, i)))
        return out

    @functools.wraps(f)
    def factory(*args: P.args, **kwargs: P.kwargs) -> T:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        return build(*bound.args)

    return factory


class _ViewOf(NamedTuple):
    """An array attribute that is a view of another array attribute of the same object."""

    base: str
    offset: int
    shape: tuple[int, ...]
    strides: tuple[int, ...]
    dtype: np.dtype


class HoldsKernels:
    """Pickles and deep-copies its kernel attributes as :class:`KernelRef` and its array views as
    views (plain pickling would copy a view, and the copy would no longer see writes to its base)."""

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        owners = {id(v): name for name, v in state.items() if isinstance(v, np.ndarray) and v.base is None}
        for name, value in state.items():
            origin = _ORIGINS.get(id(value))
            if origin is not None and origin[0] is value:
                state[name] = origin[1]
            elif isinstance(value, np.ndarray) and id(value.base) in owners:
                base = value.base
                assert base is not None  # owned arrays are not views
                offset = value.__array_interface__["data"][0] - base.__array_interface__["data"][0]
                state[name] = _ViewOf(owners[id(base)], offset, value.shape, value.strides, value.dtype)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        views = {}
        for name, value in state.items():
            if isinstance(value, KernelRef):
                state[name] = value.resolve()
            elif isinstance(value, _ViewOf):
                views[name] = value
        self.__dict__.update(state)
        for name, v in views.items():
            setattr(self, name, np.ndarray(v.shape, v.dtype, state[v.base], v.offset, v.strides))
