"""``python -m toolphys.run bench learn``: exact recovery and speed of the engine, IDSR vs plain.

Figures:

* ``recovery_rate_noise_free`` / ``recovery_rate_noise_1pct`` / ``recovery_rate``: the fraction of
  the law set (:mod:`toolphys.learn.formulas`; ``--quick``: its small subset) recovered exactly
  (:mod:`toolphys.learn.recovery`) by :func:`fit_expression` with the default engine, 200 rows;
* ``median_fit_seconds``: median wall time of one fit;
* ``feynman.units.*`` and ``feynman.plain.*``: the Feynman set with units
  (:mod:`toolphys.learn.feynman`; ``--quick``: its four-law subset), 200 rows, at 0 % and 1 %
  noise, fitted with the units (the Buckingham-π search) and without (the plain engine), the two
  fits of each data set one after the other, same operators (:data:`FEYNMAN_OPERATORS`), seed
  and per-fit wall-clock budget ``feynman.budget_seconds`` (:data:`FEYNMAN_BUDGET`;
  ``--quick``: :data:`QUICK_FEYNMAN_BUDGET`): ``recovery_rate_noise_free``,
  ``recovery_rate_noise_1pct`` and ``median_fit_seconds`` of each;
* ``idsr.*`` and ``plain.*``: :func:`compare_with_idsr` on the planted-chain dataset;
* ``walnut.*``: IDSR wall time and laws on the walnut dataset, when it has been simulated to
  :data:`WALNUT_DATASET` (``python -m toolphys.run dataset --task walnut --seed 0 --out
  runs/dataset-walnut``; constant columns are left out).

The fits run on every core (``workers``), one fit per process. Per-law results are written to
``recovery.json`` and ``feynman.json`` in the output folder; each fit is journalled as it finishes
(``recovery-fits.jsonl``, ``feynman-fits.jsonl``), so ``bench learn --out DIR`` on the folder of
a stopped run resumes it.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from toolphys.dataset_file import dataset_file_units
from toolphys.errors import LearnError
from toolphys.learn.engine import OperonEngine
from toolphys.learn.feynman import FEYNMAN_LAWS, FEYNMAN_OPERATORS, QUICK_FEYNMAN_LAWS
from toolphys.learn.fitting import fit_expression
from toolphys.learn.formulas import LAWS, QUICK_LAWS
from toolphys.learn.plain_symbolic_regression import compare_with_idsr
from toolphys.learn.recovery import is_exact_recovery
from toolphys.learn.synthetic import planted_dataset
from toolphys.parallel import as_completed, default_workers, make_executor

__all__ = ["run", "recovery_table", "recovery_figures", "walnut_figures", "WALNUT_DATASET", "FEYNMAN_BUDGET", "QUICK_FEYNMAN_BUDGET"]

NOISE_LEVELS = (0.0, 0.01)

#: per-fit wall-clock budget (s) of the Feynman recovery, and of its ``--quick`` run
FEYNMAN_BUDGET = 20.0
QUICK_FEYNMAN_BUDGET = 4.0

#: where the dataset job writes the default walnut dataset (toolphys.evaluate.dataset)
WALNUT_DATASET = Path("runs/dataset-walnut/dataset.parquet")


def walnut_figures(path: Path = WALNUT_DATASET, *, n_seeds: int = 3) -> dict:
    """IDSR wall time and laws on a simulated walnut dataset (empty when the file does not exist),
    with the units its file carries (`toolphys.dataset_file.dataset_file_units`; none when it
    carries none)."""
    if not path.is_file():
        return {}
    import polars as pl

    from toolphys.learn.iterative_deepening import idsr

    frame = pl.read_parquet(path)
    start = time.perf_counter()
    units = dataset_file_units(path, LearnError) or None
    prg = idsr(frame, "effect.pieces", n_seeds=n_seeds, drop_constant=True, units=units)
    figures = {"walnut.trials": frame.height, "walnut.idsr_seconds": time.perf_counter() - start, "walnut.dropped": prg.dropped,
               "walnut.units": units is not None}
    figures.update({f"walnut.law.{name}": law.with_units() for name, law in prg.expressions.items()})
    return figures


def _fit_record(law, noise: float, method: str, rows: int, max_time: float, seed: int, engine: OperonEngine | None) -> dict:
    """Fit one law's data set at one noise level by one method (``recovery_table``) and say how it went."""
    X, y = law.sample(rows, noise=noise, seed=seed + 1)
    points = {name: X[:, j] for j, name in enumerate(law.names)}
    units = {"units": law.input_units, "target_unit": law.target_unit} if method == "units" else {}
    start = time.perf_counter()
    found = fit_expression(X, y, law.names, target=law.target, seed=seed, max_time=max_time, engine=engine, **units)
    return {
        "law": law.name,
        "truth": law.formula,
        "method": method,
        "noise": noise,
        "found": str(found),
        "loss": found.loss,
        "complexity": found.complexity,
        "exact": bool(is_exact_recovery(found.sympy(), law.sympy(), points)),
        "seconds": time.perf_counter() - start,
    }


def _key(record: dict) -> tuple[str, float, str]:
    return record["law"], float(record["noise"]), record["method"]


def _finished_fits(path: Path | None) -> dict[tuple[str, float, str], dict]:
    """The records a previous run appended to ``path`` (JSON lines), by (law, noise, method); a
    last line cut off by a stopped run is ignored."""
    if path is None or not path.is_file():
        return {}
    finished = {}
    for line in path.read_text().splitlines():
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            continue
        finished[_key(record)] = record
    return finished


def recovery_table(
    laws,
    *,
    rows: int = 200,
    max_time: float = 30.0,
    seed: int = 0,
    engine: OperonEngine | None = None,
    methods: tuple[str, ...] = ("plain",),
    workers: int = 1,
    journal: Path | None = None,
    progress: bool = False,
) -> list[dict]:
    """One record per (law, noise level, method): found law, exact or not, seconds.

    ``methods``: ``"plain"`` fits without units, ``"units"`` with each law's units (the
    Buckingham-π search); the methods fit the same data set (drawn from ``seed + 1``).
    ``workers`` fits run at once, each in its own process on one thread
    (:func:`toolphys.parallel.make_executor`; ``1``: in this process). Every finished fit is
    appended to ``journal`` (JSON lines) at once, and the fits it already holds are not run
    again, so a stopped run resumes where it was. The records come back in (law, noise, method)
    order whatever order the fits finished in.
    """
    from tqdm import tqdm

    jobs = [(law, noise, method) for law in laws for noise in NOISE_LEVELS for method in methods]
    finished = _finished_fits(journal)
    pending = [job for job in jobs if (job[0].name, job[1], job[2]) not in finished]
    if journal is not None:
        journal.parent.mkdir(parents=True, exist_ok=True)
    bar = tqdm(total=len(jobs), initial=len(jobs) - len(pending), desc="fits", unit="fit", disable=not progress)
    with make_executor("serial" if workers == 1 else "local", workers=workers) as pool:
        futures = [pool.submit(_fit_record, law, noise, method, rows, max_time, seed, engine) for law, noise, method in pending]
        for future in as_completed(futures):
            record = future.result()
            finished[_key(record)] = record
            if journal is not None:
                with journal.open("a") as stream:
                    stream.write(json.dumps(record) + "\n")
            bar.update()
    bar.close()
    return [finished[(law.name, noise, method)] for law, noise, method in jobs]


def recovery_figures(records: list[dict]) -> dict:
    """Exact-recovery rate at each noise level, overall, and the median and largest seconds per fit."""
    rate = {noise: float(np.mean([r["exact"] for r in records if r["noise"] == noise])) for noise in NOISE_LEVELS}
    return {
        "recovery_rate_noise_free": rate[0.0],
        "recovery_rate_noise_1pct": rate[0.01],
        "recovery_rate": float(np.mean([r["exact"] for r in records])),
        "median_fit_seconds": float(np.median([r["seconds"] for r in records])),
        "max_fit_seconds": float(np.max([r["seconds"] for r in records])),
    }


def run(quick: bool, out: Path) -> dict:
    """Measure and return the figures (module doc); write per-law records to ``out``."""
    laws = QUICK_LAWS if quick else LAWS
    out = Path(out)
    workers = default_workers()
    records = recovery_table(laws, workers=workers, journal=out / "recovery-fits.jsonl", progress=True)
    (out / "recovery.json").write_text(json.dumps(records, indent=2))
    figures = {"laws": len(laws), **recovery_figures(records)}
    feynman = QUICK_FEYNMAN_LAWS if quick else FEYNMAN_LAWS
    budget = QUICK_FEYNMAN_BUDGET if quick else FEYNMAN_BUDGET
    records = recovery_table(feynman, max_time=budget, engine=OperonEngine(operators=FEYNMAN_OPERATORS), methods=("units", "plain"),
                             workers=workers, journal=out / "feynman-fits.jsonl", progress=True)
    (out / "feynman.json").write_text(json.dumps(records, indent=2))
    figures.update({"feynman.laws": len(feynman), "feynman.budget_seconds": budget, "workers": workers})
    for method in ("units", "plain"):
        own = recovery_figures([r for r in records if r["method"] == method])
        figures.update({f"feynman.{method}.{key}": own[key] for key in ("recovery_rate_noise_free", "recovery_rate_noise_1pct", "median_fit_seconds")})
    comparison = compare_with_idsr(planted_dataset(200, noise=0.01, seed=0), n_seeds=1 if quick else 3)
    (out / "idsr_vs_plain.json").write_text(json.dumps(comparison, indent=2))
    for method, values in comparison.items():
        for key, value in values.items():
            figures[f"{method}.{key}"] = value
    figures.update(walnut_figures(n_seeds=1 if quick else 3))
    return figures
