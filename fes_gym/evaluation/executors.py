"""Where the independent runs of a sweep execute: local worker processes or Ray tasks.

An :class:`Executor` maps a module-level function over picklable items and yields each
:class:`Outcome` as it finishes. The caller writes the results itself (the runner writes each run's
files in the driver), so the files land where the serial path writes them whatever executed the
work, and a Ray cluster needs no shared filesystem for evaluation results.

* :class:`ProcessExecutor` (``--workers N``): a pool of ``N`` processes on this machine, started by
  ``forkserver`` where the platform has it (``spawn`` elsewhere), never ``fork``: a forked child of a
  process holding threads (torch, numba, tqdm's monitor) can deadlock.
* :class:`RayExecutor` (``--executor ray [--address ADDRESS]``): one Ray task per item, retried up to
  ``max_retries`` times when its worker process or node dies. Retrying is safe because a run is
  deterministic from its spec. Needs the ``distributed`` extra (``pip install fes-gym[distributed]``).
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import multiprocessing
import socket
import traceback
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from types import TracebackType
from typing import Any

from ..errors import ConfigError
from ..validation import check_choice, check_int

EXECUTORS = ("local", "ray")
"""``local``: this machine (``workers`` processes; 1 runs in the calling process); ``ray``: a Ray cluster."""

RAY_EXTRA = "pip install 'fes-gym[distributed]'"


@dataclass
class Outcome:
    """The result of ``fn(items[index])``: its ``value``, or the ``error`` it raised (with ``trace``)."""

    index: int
    value: Any = None
    error: BaseException | None = None
    trace: str = ""


def _failed(index: int, exc: BaseException) -> Outcome:
    return Outcome(index, error=exc, trace="".join(traceback.format_exception(exc, limit=5)))


class Executor(ABC):
    """Runs ``fn`` over items elsewhere; a context manager that releases its workers on exit."""

    @abstractmethod
    def imap_unordered(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> Iterator[Outcome]:
        """``fn(item)`` for every item, yielded as each finishes (closing the iterator early cancels
        the items not started)."""

    @abstractmethod
    def close(self) -> None:
        """Release the workers (a later call starts them again)."""

    @property
    @abstractmethod
    def slots(self) -> int:
        """How many items run at once."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def _pool_context() -> multiprocessing.context.BaseContext:
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


class ProcessExecutor(Executor):
    """``workers`` local processes, started on first use and reused until :meth:`close`."""

    def __init__(self, workers: int) -> None:
        self.workers = check_int(workers, "workers", 1)
        self._pool: ProcessPoolExecutor | None = None

    def imap_unordered(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> Iterator[Outcome]:
        if not items:
            return
        if self._pool is None:
            self._pool = ProcessPoolExecutor(self.workers, mp_context=_pool_context())
        pending: dict[Future, int] = {self._pool.submit(fn, item): i for i, item in enumerate(items)}
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    index = pending.pop(fut)
                    exc = fut.exception()
                    yield Outcome(index, value=fut.result()) if exc is None else _failed(index, exc)
        finally:
            for fut in pending:
                fut.cancel()

    @property
    def slots(self) -> int:
        return self.workers

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None


def _check_reachable(address: str | None) -> None:
    """Refuse a ``HOST:PORT`` address nothing listens at now: ``ray.init`` would retry for minutes."""
    if address is None or address == "auto" or "://" in address:
        return
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise ConfigError(f"--address must be auto or HOST:PORT (e.g. 10.0.0.5:6379), got {address!r}")
    try:
        socket.create_connection((host, int(port)), timeout=5.0).close()
    except OSError as exc:
        raise _no_cluster(address, exc) from exc


def _no_cluster(address: str | None, exc: BaseException) -> ConfigError:
    return ConfigError(f"--address: no Ray cluster at {address!r} ({exc}); start one with `ray start --head` "
                       "or leave --address out for a local one")


class RayExecutor(Executor):
    """One Ray task (1 CPU) per item on the cluster at ``address``.

    ``address``: as ``ray.init`` takes it (``"auto"``: the cluster ``ray start`` runs on this
    machine, ``"HOST:6379"``: a remote head). ``None``: the Ray already initialized in this process,
    else ``RAY_ADDRESS``, else a new local cluster of this machine's CPUs, shut down on :meth:`close`.
    At most ``2 x`` the cluster's CPUs tasks are in flight, so the driver holds few results at once.
    """

    def __init__(self, address: str | None = None, max_retries: int = 3) -> None:
        self.address = address
        self.max_retries = check_int(max_retries, "max_retries", 0)
        self._started = False
        self._remote: dict[Callable[[Any], Any], Any] = {}

    def _ray(self) -> Any:
        _check_reachable(self.address)
        try:
            import ray
        except ImportError as exc:
            raise ConfigError(f"--executor ray needs Ray: {RAY_EXTRA}") from exc
        if not ray.is_initialized():
            try:
                ray.init(address=self.address, logging_level=logging.WARNING, include_dashboard=False)
            except ConnectionError as exc:
                raise _no_cluster(self.address, exc) from exc
            self._started = True
        return ray

    def imap_unordered(self, fn: Callable[[Any], Any], items: Sequence[Any]) -> Iterator[Outcome]:
        if not items:
            return
        ray = self._ray()
        if fn not in self._remote:
            self._remote[fn] = ray.remote(num_cpus=1, max_retries=self.max_retries)(fn)
        task = self._remote[fn]
        window = 2 * self.slots
        queue = iter(enumerate(items))
        pending: dict[Any, int] = {}
        try:
            while True:
                while len(pending) < window and (nxt := next(queue, None)) is not None:
                    pending[task.remote(nxt[1])] = nxt[0]
                if not pending:
                    return
                (ref,), _ = ray.wait(list(pending), num_returns=1)
                index = pending.pop(ref)
                try:
                    value = ray.get(ref)
                except ray.exceptions.RayTaskError as exc:  # fn raised: report its own exception
                    yield _failed(index, exc.cause if isinstance(exc.cause, BaseException) else exc)
                except ray.exceptions.RayError as exc:  # worker died more than max_retries times, ...
                    yield _failed(index, exc)
                else:
                    yield Outcome(index, value=value)
        finally:
            for ref in pending:
                ray.cancel(ref)

    @property
    def slots(self) -> int:
        return max(int(self._ray().cluster_resources().get("CPU", 1)), 1)

    def close(self) -> None:
        if self._started:
            import ray

            ray.shutdown()
            self._started = False
        self._remote.clear()


def make_executor(kind: str = "local", workers: int = 1, address: str | None = None) -> Executor | None:
    """The executor the command-line options describe; ``None`` for the serial path in this process
    (``local`` with one worker)."""
    check_choice(kind, "executor", EXECUTORS)
    workers = check_int(workers, "workers", 1)
    if address is not None and kind != "ray":
        raise ConfigError("--address names a Ray cluster: use it with --executor ray")
    if kind == "ray":
        if workers != 1:
            raise ConfigError("--workers is for --executor local; a Ray cluster runs as many tasks as it has CPUs")
        return RayExecutor(address)
    return ProcessExecutor(workers) if workers > 1 else None


def add_executor_options(p: argparse.ArgumentParser) -> None:
    """``--workers``, ``--executor``, ``--address`` on a command-line parser (see :func:`executor_from_args`)."""
    p.add_argument("--workers", type=int, default=1,
                   help="local processes running independent runs at once (default 1: in this process)")
    p.add_argument("--executor", default="local", help="local (this machine, --workers) or ray (a Ray cluster; "
                                                       "needs fes-gym[distributed])")
    p.add_argument("--address", help="Ray cluster address for --executor ray (auto: the `ray start` cluster of "
                                     "this machine, or HOST:6379; default: RAY_ADDRESS, else a new local one)")


def executor_from_args(args: argparse.Namespace) -> contextlib.AbstractContextManager[Executor | None]:
    """The executor of :func:`add_executor_options`' options as a context manager that closes it
    (yielding ``None`` for the serial path)."""
    executor = make_executor(args.executor, args.workers, args.address)
    return executor if executor is not None else contextlib.nullcontext()
