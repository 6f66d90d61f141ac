"""A resumable batch of independent trials: a trial function and a list of specs → one file each.

Any batch in toolphys (dataset trials, strategy searches, experiments) runs through
:func:`run_batch`:

* a **spec** is a JSON-serialisable mapping of the trial's parameters; its **key** is the first
  16 hex digits of the SHA-256 of its canonical JSON (sorted keys, no whitespace), so the same
  parameters always give the same key, on every machine;
* each trial's :class:`TrialRecord` (status, the trial's JSON result or its error and traceback,
  wall time) is written to ``OUT/trials/KEY.json`` the moment it finishes, atomically (a temporary
  file in the same folder, ``fsync``, ``os.replace``), by the worker that ran it and, if the
  worker's file system is not shared, by the driver;
* running the same batch again skips every trial that has a record; failed ones run again only
  with ``retry_failed=True``;
* a trial that raises is recorded as ``failed`` and the others go on; ``Ctrl-C`` or a killed
  worker loses no finished trial, because finished means "its file is on disk". A process pool
  whose worker died is restarted and the unfinished trials resubmitted, ``worker_restarts`` times;
* the executor comes from :func:`toolphys.parallel.make_executor`, so the batch runs identically on
  the local process pool, a Dask cluster, or serially.

One folder holds one batch run at a time.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import hashlib
import json
import os
import tempfile
import time
import traceback
import warnings
from collections.abc import Callable, Iterable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from toolphys.errors import ConfigError, EvaluationError
from toolphys.parallel import as_completed, make_executor, terminate

__all__ = [
    "TrialRecord",
    "BatchReport",
    "trial_key",
    "run_trial",
    "run_batch",
    "load_records",
    "record_path",
    "write_atomic",
    "batch_folder",
    "TRIALS_DIR",
]

#: sub-folder of a batch's output folder holding one ``KEY.json`` record per trial
TRIALS_DIR = "trials"
#: left in a batch's folder by the first trial that is interrupted: the trials its workers had
#: already taken from the queue then stop before they start, instead of running until the pool is
#: terminated (a fresh `run_batch` into the folder removes it)
INTERRUPTED_MARK = ".interrupted"

STATUSES = ("ok", "failed")


@dataclass(frozen=True)
class TrialRecord:
    """What one trial left behind.

    Attributes
    ----------
    key : `trial_key` of ``spec``.
    spec : the trial's parameters.
    status : ``"ok"`` or ``"failed"``.
    result : the trial function's JSON value when ``ok``, else ``None``.
    error : ``"ExceptionType: message"`` when ``failed``, else ``None``.
    traceback : the formatted traceback when ``failed``, else ``None``.
    wall_time : seconds spent in the trial function (s).
    trial : ``module:qualname`` of the trial function.
    """

    key: str
    spec: dict
    status: str
    result: object = None
    error: str | None = None
    traceback: str | None = None
    wall_time: float = 0.0
    trial: str = ""

    def to_json(self) -> str:
        """The record as JSON text (floats written exactly, keys sorted)."""
        return json.dumps(asdict(self), sort_keys=True, default=_json_default, indent=1)

    @classmethod
    def from_json(cls, text: str, source: str = "<record>") -> TrialRecord:
        """Parse `to_json` output; `EvaluationError` naming ``source`` when it is not a record."""
        try:
            data = json.loads(text)
            record = cls(**data)
        except (json.JSONDecodeError, TypeError) as exc:
            raise EvaluationError(f"{source} is not a trial record: {exc}") from exc
        if record.status not in STATUSES:
            raise EvaluationError(
                f"{source}: status {record.status!r} is not one of {', '.join(STATUSES)}"
            )
        return record


@dataclass(frozen=True)
class BatchReport:
    """The outcome of `run_batch`.

    Attributes
    ----------
    out : the batch's output folder.
    records : one `TrialRecord` per spec, in the order of the specs.
    skipped : trials already finished before this run (not recomputed).
    ran : trials computed in this run.
    wall_time : seconds this run took (s).
    worker_restarts : times the executor was restarted after a worker died.
    """

    out: Path
    records: tuple[TrialRecord, ...]
    skipped: int
    ran: int
    wall_time: float
    worker_restarts: int = 0
    failures: tuple[TrialRecord, ...] = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "failures", tuple(r for r in self.records if r.status == "failed"))

    @property
    def ok(self) -> int:
        """Number of trials that finished without error."""
        return len(self.records) - len(self.failures)


def _json_default(value):
    """JSON form of numpy scalars and arrays (everything else is an error)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _canonical(spec: Mapping) -> str:
    return json.dumps(spec, sort_keys=True, separators=(",", ":"), default=_json_default, allow_nan=False)


def trial_key(spec: Mapping) -> str:
    """The key of a trial: ``sha256(canonical JSON of spec)[:16]`` (hex).

    The canonical JSON sorts keys and drops whitespace, so key order in ``spec`` does not matter.
    Raises `ConfigError` when ``spec`` is not a JSON-serialisable mapping of finite values.
    """
    if not isinstance(spec, Mapping):
        raise ConfigError(f"a trial spec must be a mapping, got {type(spec).__name__}")
    try:
        text = _canonical(spec)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"trial spec {dict(spec)!r} is not JSON serialisable: {exc}") from exc
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see either the old file or all of the new one.

    A temporary file in the same folder is written, flushed and ``fsync``-ed, then renamed over
    ``path`` with ``os.replace`` (atomic on POSIX), and the folder is ``fsync``-ed so that the
    rename survives a crash.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    folder = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(folder)
    finally:
        os.close(folder)


@contextlib.contextmanager
def batch_folder(out):
    """A batch's folder: ``out`` as a `Path`, or, when ``out`` is None, a new temporary folder,
    removed with what it holds when the ``with`` block ends (a batch nobody resumes)."""
    if out is not None:
        yield Path(out)
        return
    with tempfile.TemporaryDirectory(prefix="toolphys-batch-") as scratch:
        yield Path(scratch)


def record_path(out: Path, key: str) -> Path:
    """Where the record of trial ``key`` lives: ``out/trials/KEY.json``."""
    return Path(out) / TRIALS_DIR / f"{key}.json"


def _function_name(fn: Callable) -> str:
    inner = getattr(fn, "func", fn)  # functools.partial
    return f"{getattr(inner, '__module__', '?')}:{getattr(inner, '__qualname__', repr(inner))}"


def _interruption(exc: BaseException) -> BaseException | None:
    """The ``KeyboardInterrupt`` or ``SystemExit`` that caused ``exc`` (searched along its
    ``__cause__`` / ``__context__`` chain), None when it was not an interruption."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt | SystemExit):
            return exc
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return None


def run_trial(trial: Callable[[dict], object], spec: dict, out: Path) -> TrialRecord:
    """Run ``trial(spec)`` and write its record to ``out/trials/KEY.json`` (in the worker).

    Any ``Exception`` from the trial is caught and recorded as ``failed`` with its traceback;
    ``KeyboardInterrupt`` and ``SystemExit`` pass through and leave no record (not finished),
    also when a library wraps them in another exception (numba's compiled functions turn a Ctrl-C
    into ``SystemError: … returned a result with an exception set``); the first one leaves
    `INTERRUPTED_MARK` in ``out``, and a trial called while it is there raises
    ``KeyboardInterrupt`` before it starts.
    A result that is not JSON serialisable is a failure of the trial too.
    """
    key = trial_key(spec)
    name = _function_name(trial)
    mark = Path(out) / INTERRUPTED_MARK
    if mark.exists():
        raise KeyboardInterrupt(f"not started: the batch in {out} was interrupted")
    start = time.perf_counter()
    try:
        result = trial(spec)
        record = TrialRecord(key, dict(spec), "ok", result=result, trial=name,
                             wall_time=time.perf_counter() - start)
        text = record.to_json()
    except (KeyboardInterrupt, SystemExit):
        mark.touch()
        raise
    except Exception as exc:  # noqa: BLE001 - a failing trial is data, not a crash of the batch
        stop = _interruption(exc)
        if stop is not None:
            mark.touch()
            raise stop from exc
        record = TrialRecord(
            key, dict(spec), "failed", error=f"{type(exc).__name__}: {exc}",
            traceback=traceback.format_exc(), trial=name, wall_time=time.perf_counter() - start,
        )
        text = record.to_json()
    write_atomic(record_path(out, key), text.encode())
    return record


def _read_record(path: Path) -> TrialRecord | None:
    """The record at ``path``; None (with a warning) when missing or unreadable, so it is rerun."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        return None
    try:
        return TrialRecord.from_json(text, str(path))
    except EvaluationError as exc:
        warnings.warn(f"{exc}; the trial will run again", stacklevel=3)
        return None


def load_records(out: Path, keys: Iterable[str] | None = None) -> list[TrialRecord]:
    """The records in ``out/trials``: those of ``keys`` in that order (missing ones left out), or
    every record sorted by key."""
    folder = Path(out) / TRIALS_DIR
    if keys is None:
        if not folder.is_dir():
            raise EvaluationError(f"{out} holds no batch: no '{TRIALS_DIR}' folder")
        keys = sorted(p.stem for p in folder.glob("*.json"))
    records = (_read_record(folder / f"{k}.json") for k in keys)
    return [r for r in records if r is not None]


def _worker_lost_errors() -> tuple[type[BaseException], ...]:
    """Exceptions meaning the worker died under the trial (not that the trial failed)."""
    errors: list[type[BaseException]] = [cf.BrokenExecutor]
    try:
        from distributed import KilledWorker
    except ImportError:
        pass
    else:
        errors.append(KilledWorker)
    return tuple(errors)


class _CallbackProgress:
    """A progress bar that reports to ``callback(done, total)`` (a notebook's own bar, say)."""

    def __init__(self, callback, total: int, initial: int):
        self.callback, self.total, self.n = callback, total, initial
        callback(initial, total)

    def update(self, n: int) -> None:
        self.n += n
        self.callback(self.n, self.total)

    def set_postfix(self, **_) -> None:
        """Failures and restarts show only on the terminal bar."""

    def close(self) -> None:
        """Nothing to release."""


def _progress(total: int, initial: int, description: str, progress):
    if callable(progress):
        return _CallbackProgress(progress, total, initial)
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=description, unit="trial", disable=not progress,
                dynamic_ncols=True, smoothing=0.1)


def _check_specs(specs: list[dict]) -> list[str]:
    keys = [trial_key(s) for s in specs]
    first: dict[str, int] = {}
    for i, key in enumerate(keys):
        if key in first:
            raise ConfigError(
                f"trial specs {first[key]} and {i} are identical ({specs[i]!r}); every trial "
                "needs distinct parameters (add a seed or repeat index)"
            )
        first[key] = i
    return keys


def run_batch(
    trial: Callable[[dict], object],
    specs: Iterable[Mapping],
    out: Path,
    *,
    executor: str = "local",
    workers: int | None = None,
    address: str | None = None,
    retry_failed: bool = False,
    progress=True,
    description: str = "trials",
    worker_restarts: int = 2,
) -> BatchReport:
    """Run ``trial(spec)`` for every spec not yet finished in ``out``, in parallel, resumably.

    Parameters
    ----------
    trial : top-level (picklable) function of one spec, returning a JSON-serialisable value;
        deterministic in its spec so that every backend gives the same records.
    specs : the trials' parameters (JSON-serialisable mappings), all distinct.
    out : the batch's folder; records go to ``out/trials/KEY.json``.
    executor, workers, address : passed to `toolphys.parallel.make_executor`.
    retry_failed : run again the trials whose record says ``failed``.
    progress : show a progress bar (trials done, failures, time left) on stderr; or a callable
        ``progress(done, total)`` called as trials finish (no bar).
    description : the progress bar's label.
    worker_restarts : how many times a broken executor (a worker process died) is replaced and
        the unfinished trials resubmitted; past that they are recorded as failed.

    Returns
    -------
    BatchReport, whose records follow the order of ``specs``.
    """
    specs = [dict(s) for s in specs]
    keys = _check_specs(specs)
    if worker_restarts < 0:
        raise ConfigError(f"worker_restarts must be >= 0, got {worker_restarts}")
    out = Path(out)
    (out / TRIALS_DIR).mkdir(parents=True, exist_ok=True)
    for stale in (out / TRIALS_DIR).glob(".*.tmp"):
        stale.unlink(missing_ok=True)
    (out / INTERRUPTED_MARK).unlink(missing_ok=True)
    start = time.perf_counter()

    records: dict[str, TrialRecord] = {}
    for key in keys:
        record = _read_record(record_path(out, key))
        if record is not None and (record.status == "ok" or not retry_failed):
            records[key] = record
    skipped = len(records)
    pending = [(k, s) for k, s in zip(keys, specs, strict=True) if k not in records]
    lost_errors = _worker_lost_errors()
    restarts = 0
    bar = _progress(len(specs), skipped, description, progress)
    failed = sum(r.status == "failed" for r in records.values())
    bar.set_postfix(failed=failed)
    try:
        while pending:
            lost = _submit_all(trial, pending, out, executor, workers, address, lost_errors, records, bar)
            lost = _keep_unfinished(lost, out, records, bar)
            if not lost:
                break
            if restarts == worker_restarts:
                for key, spec in lost:
                    records[key] = _lost_record(trial, key, spec, out, restarts)
                    bar.update(1)
                break
            restarts += 1
            pending = lost
            failed = sum(r.status == "failed" for r in records.values())
            bar.set_postfix(failed=failed, restarts=restarts)
    finally:
        bar.close()
    return BatchReport(out, tuple(records[k] for k in keys), skipped, len(records) - skipped,
                       time.perf_counter() - start, restarts)


def _submit_all(trial, pending, out, executor, workers, address, lost_errors, records, bar):
    """Submit every pending trial to a fresh executor; collect records; return the lost trials."""
    lost = []
    pool = make_executor(executor, workers=workers, address=address)
    try:
        futures = {pool.submit(run_trial, trial, spec, out): (key, spec) for key, spec in pending}
        for future in as_completed(futures):
            key, spec = futures[future]
            try:
                record = future.result()
            except lost_errors:
                lost.append((key, spec))
                continue
            except Exception as exc:  # noqa: BLE001 - the executor could not run it (pickling, …)
                record = TrialRecord(
                    key, spec, "failed",
                    error=f"the executor could not run this trial: {type(exc).__name__}: {exc}",
                    traceback="".join(traceback.format_exception(exc)), trial=_function_name(trial),
                )
            if not record_path(out, key).exists():
                write_atomic(record_path(out, key), record.to_json().encode())
            records[key] = record
            bar.update(1)
            if record.status == "failed":
                bar.set_postfix(failed=sum(r.status == "failed" for r in records.values()))
    except BaseException:
        terminate(pool)
        raise
    pool.shutdown(wait=True)
    return lost


def _keep_unfinished(lost, out, records, bar):
    """The lost trials whose worker did not write their record before the executor broke."""
    unfinished = []
    for key, spec in lost:
        record = _read_record(record_path(out, key))
        if record is None:
            unfinished.append((key, spec))
        else:
            records[key] = record
            bar.update(1)
    return unfinished


def _lost_record(trial, key, spec, out, restarts) -> TrialRecord:
    record = TrialRecord(
        key, spec, "failed",
        error=(f"the worker running this trial died {restarts + 1} times (the executor was "
               f"restarted {restarts} times); run again with retry_failed to retry it"),
        trial=_function_name(trial),
    )
    write_atomic(record_path(out, key), record.to_json().encode())
    return record
