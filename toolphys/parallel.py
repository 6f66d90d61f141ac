"""One executor interface for every batch in toolphys (DESIGN §2, §7).

``make_executor`` returns a ``concurrent.futures``-style executor (``submit``, ``map``, used as a
context manager), and :func:`as_completed` iterates finished futures of any backend:

* ``"local"`` (default): a process pool on this machine, ``workers`` processes (default: the
  number of cores). On Ctrl-C the caller stops the pool's calls with :func:`terminate`; its
  workers get the signal too, and a call interrupted in one comes back as ``KeyboardInterrupt``.
* ``"dask"``: a Dask distributed cluster at ``address`` (``tcp://host:port``) or, when no address
  is given, a ``LocalCluster`` started for the executor's lifetime. Needs the ``cluster`` extra.
* ``"serial"``: runs each call in this process when it is submitted (debugging, tests).

Job functions must be top-level (picklable) and should be deterministic in their arguments, so
the same batch gives the same rows on every backend. Nothing outside this module knows which
backend runs a job.
"""

from __future__ import annotations

import concurrent.futures as cf
import ctypes
import multiprocessing
import os
import signal
import sys

from toolphys.errors import ConfigError

#: prctl option: the signal a process receives when its parent dies (linux/prctl.h)
_PR_SET_PDEATHSIG = 1

__all__ = ["make_executor", "as_completed", "terminate", "die_with_parent", "EXECUTORS", "default_workers"]

EXECUTORS = ("local", "dask", "serial")


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - non-Linux
        return os.cpu_count() or 1


class SerialExecutor(cf.Executor):
    """Runs each submitted call immediately in the calling process."""

    def submit(self, fn, /, *args, **kwargs):
        future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - the future carries any failure
            if isinstance(exc, KeyboardInterrupt):
                raise
            future.set_exception(exc)
        return future


class DaskExecutor(cf.Executor):
    """A Dask distributed client seen through the ``concurrent.futures`` interface."""

    def __init__(self, address: str | None, workers: int | None):
        try:
            from distributed import Client, LocalCluster
        except ImportError as exc:
            raise ConfigError(
                "the dask executor needs the 'cluster' extra: pip install -e '.[cluster]'"
            ) from exc
        self._cluster = None
        if address is None:
            self._cluster = LocalCluster(
                n_workers=workers or default_workers(), threads_per_worker=1, processes=True,
                dashboard_address=None,
            )
            address = self._cluster.scheduler_address
        try:
            self._client = Client(address, timeout="30s")
        except OSError as exc:
            if self._cluster is not None:
                self._cluster.close()
            raise ConfigError(f"cannot reach the Dask scheduler at {address}: {exc}") from exc
        self._executor = self._client.get_executor(pure=False)

    def submit(self, fn, /, *args, **kwargs):
        return self._executor.submit(fn, *args, **kwargs)

    def shutdown(self, wait=True, *, cancel_futures=False):
        self._executor.shutdown(wait=wait)
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_executor(kind: str = "local", *, workers: int | None = None, address: str | None = None):
    """An executor of the given kind (see the module docstring).

    Parameters
    ----------
    kind : ``"local"``, ``"dask"`` or ``"serial"``.
    workers : processes for ``local`` (default: cores) or for an implicit Dask ``LocalCluster``.
    address : ``tcp://host:port`` of a Dask scheduler (``dask`` only).
    """
    if kind not in EXECUTORS:
        raise ConfigError(f"unknown executor '{kind}'; valid: {', '.join(EXECUTORS)}")
    if workers is not None and workers < 1:
        raise ConfigError(f"workers must be at least 1, got {workers}")
    if address is not None and kind != "dask":
        raise ConfigError(f"--address is only valid with the dask executor, not '{kind}'")
    if kind == "serial":
        return SerialExecutor()
    if kind == "dask":
        return DaskExecutor(address, workers)
    return LocalExecutor(
        max_workers=workers or default_workers(), mp_context=multiprocessing.get_context("spawn"),
        initializer=die_with_parent,
    )


def die_with_parent() -> None:
    """Worker initializer of the local pool: a worker ends with the process that started it.

    A job killed from outside (SIGTERM, SIGKILL) runs none of its clean-up, and its pool's
    workers would go on running their trials and writing into its run folder. On Linux the
    kernel sends the worker SIGTERM when its parent dies (``prctl(PR_SET_PDEATHSIG)``); a parent
    already gone before the call leaves the worker adopted by another process, so it exits.
    Elsewhere nothing changes.
    """
    if not sys.platform.startswith("linux"):
        return
    parent = os.getppid()
    ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    if os.getppid() != parent:
        os._exit(1)


class LocalExecutor(cf.ProcessPoolExecutor):
    """The local process pool; leaving its ``with`` block on an exception (Ctrl-C, a failing
    caller) stops it with `terminate` instead of waiting for the calls still running."""

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            return super().__exit__(exc_type, exc, tb)
        terminate(self)
        return False


def terminate(executor) -> None:
    """Stop an executor now: cancel what is queued and, for the local pool, terminate its worker
    processes (SIGTERM), so that their running calls end unfinished; other executors are shut
    down without waiting."""
    workers = list((getattr(executor, "_processes", None) or {}).values())  # ProcessPoolExecutor's
    executor.shutdown(wait=False, cancel_futures=True)
    for worker in workers:
        worker.terminate()


def as_completed(futures):
    """Yield futures of any backend as they finish (Dask futures wrap into ``concurrent`` ones)."""
    yield from cf.as_completed(list(futures))
