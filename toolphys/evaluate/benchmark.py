"""``python -m toolphys.run bench batch``: dataset throughput and the executors' overhead per trial.

* **throughput**: the first `THROUGHPUT_TRIALS` default walnut demonstrations (all 200 steps)
  simulated as a dataset on the local pool with 2 workers, in trials per hour
  (``3600 · trials / wall time``), with the mean time per trial inside the worker (its first
  trial includes loading the compiled kernels) and the parallel efficiency
  ``Σ trial times / (workers · wall time)``; ``--quick``: 2 demonstrations, 20 steps;
* **overhead**: a batch of no-op trials on each executor; the overhead per trial is
  ``(T(N) − T(1)) / (N − 1)`` (spec hashing, pickling, the record's atomic write, scheduling), and
  the start-up cost is ``T(1)`` (starting the pool or the Dask ``LocalCluster``).
"""

from __future__ import annotations

import importlib.util
import time
from pathlib import Path

from toolphys.batch import run_batch
from toolphys.evaluate.dataset import dataset_specs, dataset_trial

__all__ = ["noop_trial", "executor_overhead", "dataset_throughput", "run"]

WORKERS = 2
#: demonstrations simulated by the full throughput benchmark (4 rounds of 2 workers)
THROUGHPUT_TRIALS = 8


def noop_trial(spec: dict) -> dict:
    """A trial that does nothing: returns an empty result."""
    return {}


def executor_overhead(executor: str, n: int, out: Path, workers: int = WORKERS) -> dict:
    """Start-up time T(1) and per-trial overhead (T(n) − T(1)) / (n − 1) of no-op trials (s).

    A first one-trial batch (not timed) imports everything the driver needs, so T(1) is the
    executor's own start-up.
    """
    run_batch(noop_trial, [{"warm-up": executor}], out / f"noop-{executor}-warm-up", executor="serial",
              progress=False)
    timings = {}
    for count in (1, n):
        start = time.perf_counter()
        run_batch(noop_trial, [{"i": i} for i in range(count)], out / f"noop-{executor}-{count}",
                  executor=executor, workers=workers, progress=False)
        timings[count] = time.perf_counter() - start
    return {"startup_s": timings[1], "overhead_per_trial_ms": 1e3 * (timings[n] - timings[1]) / (n - 1)}


def dataset_throughput(task: str, out: Path, *, steps: int | None, limit: int | None,
                       workers: int = WORKERS) -> dict:
    """Trials per hour of a dataset of ``task``'s default demonstrations on the local pool."""
    specs = dataset_specs(task, steps=steps)[:limit]
    start = time.perf_counter()
    report = run_batch(dataset_trial(out, keep_trace=False), specs, out, executor="local",
                       workers=workers, progress=False)
    wall = time.perf_counter() - start
    inside = sum(r.wall_time for r in report.records)
    return {
        "trials": len(specs),
        "failed": len(report.failures),
        "steps_per_trial": steps if steps is not None else "task default",
        "wall_s": wall,
        "trials_per_hour": 3600.0 * len(specs) / wall,
        "mean_trial_s": inside / len(specs),
        "parallel_efficiency": inside / (workers * wall),
    }


def run(quick: bool, out: Path) -> dict:
    """The batch benchmark (see the module docstring)."""
    figures = {}
    n = 50 if quick else 400
    for executor in ("serial", "local", "dask"):
        if executor == "dask" and importlib.util.find_spec("distributed") is None:
            figures["noop.dask"] = "unavailable: the cluster extra is not installed (pip install -e '.[cluster]')"
            continue
        for name, value in executor_overhead(executor, n, out).items():
            figures[f"noop.{executor}.{name}"] = value
    throughput = dataset_throughput("walnut", out / "walnut", steps=20 if quick else None,
                                    limit=2 if quick else THROUGHPUT_TRIALS)
    figures.update({f"walnut.{k}": v for k, v in throughput.items()})
    return figures
