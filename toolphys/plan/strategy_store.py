"""A folder of strategies that a search can resume from (``toolphys.run plan``'s ``strategies/``).

Each strategy is a `Strategy.save` pair ``<affordance>__<functional>__<roll>.json`` / ``.parquet``,
the roll printed in full (``repr``), so that the name is unique per (affordance, functional,
grasp roll). `save_strategy` writes atomically: under a temporary dot-name in the same folder,
then renamed, the parquet first and the JSON — the marker of a complete strategy — last.
`load_strategies` reads only complete strategies.
"""

from __future__ import annotations

import os
from pathlib import Path

from toolphys.plan.strategy import Strategy, strategy_files

__all__ = ["load_strategies", "save_strategy", "strategy_key"]


def strategy_key(strategy: Strategy) -> tuple[str, str, float]:
    """``(affordance, functional, grasp_roll)``: what `toolphys.plan.strategy_search` calls a strategy by."""
    return strategy.affordance, strategy.functional, float(strategy.grasp_roll)


def save_strategy(strategy: Strategy, folder) -> Path:
    """Write ``strategy`` into ``folder`` atomically, replacing one of the same key.

    Parameters
    ----------
    strategy : the strategy to save.
    folder : the store (created if missing).

    Returns
    -------
    Path
        The strategy's JSON file.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    affordance, functional, roll = strategy_key(strategy)
    stem = f"{affordance}__{functional}__{roll!r}"
    tmp_js, tmp_pq = strategy_files(folder / f".tmp-{os.getpid()}-{stem}")
    js, pq = strategy_files(folder / stem)
    try:
        strategy.save(tmp_js)
        os.replace(tmp_pq, pq)
        os.replace(tmp_js, js)  # the marker, last
    finally:  # nothing left behind by a failed save
        tmp_js.unlink(missing_ok=True)
        tmp_pq.unlink(missing_ok=True)
    return js


def load_strategies(folder) -> dict[tuple[str, str, float], Strategy]:
    """The complete strategies in ``folder``, by `strategy_key`.

    Temporary files (dot-names) and a JSON whose parquet is missing are ignored; a missing
    folder holds no strategies.

    Parameters
    ----------
    folder : the store written by `save_strategy`.

    Returns
    -------
    dict
        ``{(affordance, functional, grasp_roll): Strategy}`` (without VKCs).
    """
    folder = Path(folder)
    if not folder.is_dir():
        return {}
    strategies = {}
    for js in sorted(folder.glob("*.json")):
        if js.name.startswith(".") or not js.with_suffix(".parquet").is_file():
            continue
        strategy = Strategy.load(js)
        strategies[strategy_key(strategy)] = strategy
    return strategies
