"""numba compilation of the scalar (``math``) backend for the single-environment hot path.

Every kernel is cached on disk, so only the first process on a machine compiles it. numba's own
cache cannot serve these kernels: they are closures built by factories (one source location,
several configurations) and numba keys a closure by the pickled cell contents, which hold other
dispatchers with a fresh random uuid per process, so no second process ever hits. :func:`njit`
keys each kernel instead by a fingerprint of everything the compiled code depends on: the
bytecode and constants of the function, the values of the globals it reads and, recursively, of
its closure cells (the kernels it calls, the backend's elementary functions, layout constants).
A kernel whose source, or any callee's, changes gets a new fingerprint and compiles afresh; a
stale entry is never loaded.

numba writes the cache to ``__pycache__`` beside the source, or where that is not writable, to the
user's cache folder (``~/.cache/numba``); the environment variable ``NUMBA_CACHE_DIR`` moves it.
"""

from __future__ import annotations

import hashlib
import math
import types
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from numba import njit as _njit
from numba.core.caching import FunctionCache, IndexDataCacheFile
from numba.core.dispatcher import Dispatcher

from ..physiology.backend import Ops, _scalar_where

_FINGERPRINT = "_fes_gym_fingerprint"


def njit(f: Callable) -> Any:
    """``numba.njit`` with the settings every plant kernel uses, cached on disk by fingerprint."""
    dispatcher = _njit(cache=False, fastmath=False, error_model="numpy")(f)
    fingerprint = kernel_fingerprint(f)
    setattr(dispatcher, _FINGERPRINT, fingerprint)
    try:
        dispatcher._cache = _FingerprintCache(f, fingerprint)  # type: ignore[attr-defined]  # numba's, set by enable_caching
    except RuntimeError as exc:  # numba found no writable cache folder
        warnings.warn(f"fes_gym compiles its numba kernels in every process: {exc}; set NUMBA_CACHE_DIR "
                      "to a writable folder", RuntimeWarning, stacklevel=2)
    return dispatcher


def kernel_fingerprint(f: Callable) -> str:
    """Hex digest of what numba compiles for ``f`` (see the module docstring)."""
    h = hashlib.sha256()
    _feed(h, f, set())
    return h.hexdigest()


def _feed(h: Any, obj: Any, seen: set[int]) -> None:
    """Add ``obj`` to the hash ``h``; raise ``TypeError`` for a value numba could freeze but this
    cannot describe stably (the kernel would otherwise be cached under a wrong key)."""
    if isinstance(obj, Dispatcher):
        known = getattr(obj, _FINGERPRINT, None)
        if known is not None:
            h.update(b"K" + known.encode())
        else:
            _feed(h, obj.py_func, seen)
    elif isinstance(obj, types.FunctionType):
        if id(obj) in seen:  # recursion
            h.update(b"R" + obj.__qualname__.encode())
            return
        seen.add(id(obj))
        h.update(f"F{obj.__module__}.{obj.__qualname__}".encode())
        _feed_code(h, obj.__code__, obj.__globals__, seen)
        for cell in obj.__closure__ or ():
            _feed(h, cell.cell_contents, seen)
    elif isinstance(obj, (types.BuiltinFunctionType, type)):
        h.update(f"B{obj.__module__}.{obj.__qualname__}".encode())
    elif isinstance(obj, types.ModuleType):
        h.update(f"M{obj.__name__}".encode())
    elif obj is None or isinstance(obj, (bool, int, float, complex, str, bytes, np.generic)):
        h.update(f"V{type(obj).__name__}:{obj!r}".encode())
    elif isinstance(obj, (tuple, list)):
        h.update(f"T{type(obj).__name__}{len(obj)}".encode())
        for item in obj:
            _feed(h, item, seen)
    elif isinstance(obj, np.ndarray):
        h.update(f"A{obj.dtype.str}{obj.shape}".encode() + np.ascontiguousarray(obj).tobytes())
    else:
        raise TypeError(f"cannot fingerprint {type(obj).__qualname__} {obj!r} for the numba kernel cache")


def _feed_code(h: Any, code: types.CodeType, globals_: dict[str, Any], seen: set[int]) -> None:
    h.update(code.co_code)
    h.update(repr((code.co_names, code.co_varnames, code.co_freevars)).encode())
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            _feed_code(h, const, globals_, seen)
        else:
            h.update(repr(const).encode())
    for name in code.co_names:  # attribute names too; only those that are globals matter
        if name in globals_:
            h.update(f"G{name}".encode())
            _feed(h, globals_[name], seen)


class _FingerprintCache(FunctionCache):
    """numba's per-function disk cache, keyed by the kernel's fingerprint instead of its closure's
    pickle; one index file per fingerprint and one data file per signature."""

    def __init__(self, py_func: Callable, fingerprint: str) -> None:
        self._fingerprint = fingerprint
        super().__init__(py_func)
        self._cache_file = _KeyedCacheFile(cache_path=self._cache_path,
                                           filename_base=f"{self._impl.filename_base}.{fingerprint[:16]}",
                                           source_stamp=self._cache_file._source_stamp)

    def _index_key(self, sig: Any, codegen: Any) -> tuple:
        return (sig, codegen.magic_tuple(), self._fingerprint)


class _KeyedCacheFile(IndexDataCacheFile):
    """Data files named by a digest of their key rather than numbered: two processes that save
    different signatures at once cannot make an index entry point at the other's code."""

    def save(self, key: Any, data: Any) -> None:
        name = self._data_name_pattern.replace("{number:d}", hashlib.sha256(repr(key).encode()).hexdigest()[:16])
        self._save_data(name, data)  # before the index, which must never name a missing file
        overloads = self._load_index()
        if overloads.get(key) != name:
            overloads[key] = name
            self._save_index(overloads)


NUMBA_OPS = Ops("numba", math.sin, math.cos, math.exp, math.tanh, max, min, njit(_scalar_where))
