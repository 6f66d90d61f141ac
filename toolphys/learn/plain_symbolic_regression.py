"""The comparison for IDSR: plain symbolic regression over every variable at once.

:func:`plain_regression` fits the effect over all Simulation and Action variables (the whole
hierarchy, parents and children) in one search; :func:`compare_with_idsr` runs both on the same
data, each in a fresh process, and reports for each: wall time (s), the process's peak resident
memory (``ru_maxrss``, bytes; it includes the C++ engine) and that peak above the level reached
by the imports, the domain size (variables offered to the largest search), the number of
searches, the variables on the result, and the effect law's NMSE.
"""

from __future__ import annotations

import multiprocessing
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from toolphys.learn.engine import OperonEngine
from toolphys.learn.expression import Expression
from toolphys.learn.fitting import fit_expression
from toolphys.learn.hierarchy import level_of
from toolphys.learn.iterative_deepening import idsr, variable_frame

__all__ = ["plain_regression", "compare_with_idsr"]


def plain_regression(
    dataset,
    target: str = "effect.pieces",
    *,
    levels: Sequence[str] = ("simulation", "action"),
    seed: int = 0,
    max_time: float = 10.0,
    engine: OperonEngine | None = None,
    exclude: Sequence[str] = (),
    features: Sequence[str] | None = ("",),
    drop_constant: bool = False,
) -> Expression:
    """One law of ``target`` over every variable of ``levels`` (no hierarchy; columns as in :func:`idsr`)."""
    frame, _ = variable_frame(dataset, target, exclude, features=features, drop_constant=drop_constant)
    domain = [c for c in frame.columns if level_of(c) in levels and c != target]
    X = np.column_stack([frame[name].to_numpy() for name in domain])
    return fit_expression(X, frame[target].to_numpy(), domain, target=target, seed=seed, max_time=max_time, engine=engine)


def _run(method: str, dataset, target: str, kwargs: dict) -> dict:
    """Run one method in this (fresh) process; its time, peak RSS and result (top level: picklable)."""
    import resource

    baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    start = time.perf_counter()
    if method == "idsr":
        prg = idsr(dataset, target, **kwargs)
        law = prg.expressions.get(target)
        extra = {
            "domain_size": max((len(r["domain"]) for r in prg.log), default=0),
            "searches": len(prg.log) * kwargs.get("n_seeds", 3),
            "variables": sorted(prg.nodes),
        }
    else:
        kwargs = {k: v for k, v in kwargs.items() if k != "n_seeds"}
        law = plain_regression(dataset, target, **kwargs)
        extra = {"domain_size": len(law.inputs), "searches": 1, "variables": sorted({target, *law.variables})}
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return {
        "seconds": seconds,
        "peak_rss_bytes": peak,
        "peak_rss_above_imports_bytes": peak - baseline,
        **extra,
        "law": str(law) if law else "",
        "loss": law.loss if law else float("nan"),
    }


def compare_with_idsr(
    dataset,
    target: str = "effect.pieces",
    *,
    seed: int = 0,
    n_seeds: int = 3,
    max_time: float = 10.0,
    engine: OperonEngine | None = None,
) -> dict:
    """Run IDSR and plain regression on the same data, each in a fresh process (module doc)."""
    kwargs = {"seed": seed, "n_seeds": n_seeds, "max_time": max_time, "engine": engine}
    context = multiprocessing.get_context("spawn")
    out = {}
    for method in ("idsr", "plain"):
        with ProcessPoolExecutor(max_workers=1, mp_context=context, initializer=_warm_up) as pool:
            out[method] = pool.submit(_run, method, dataset, target, kwargs).result()
    return out


def _warm_up():
    import pyoperon.sklearn  # noqa: F401  (imports count in the baseline, not in the fit)
