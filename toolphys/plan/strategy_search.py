"""Strategy search: every (affordance part, functional part, grasp roll) of a tool, ranked.

The grasps are every part, and every band around the tool (a handle segment) also from its other
side, ``"<band>_back"`` (`grasp_candidates`): a band's own centre is on whichever side of the handle
the mesh gives, so without its back a right hand could not hold a hammer's handle near its end in a
power grip with the face ahead (`toolphys.assets.tool_parts.back_side`).

The combinations are split into batches, one per worker, and each batch is solved by a job that
builds one `Planner` (the NLP is built once per batch and reused for all its strategies). Batches
run through `toolphys.parallel.make_executor` (serial by default). A combination that fails — a
goal out of reach, a violated limit, an IPOPT failure — is kept with its status; the ranking puts
valid strategies first by total cost, then the invalid ones. Ties are broken by the combination's
order, so the table is deterministic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from toolphys.errors import PlanningError
from toolphys.plan.vkc import same_part

__all__ = ["search", "SearchResult", "strategy_combinations", "grasp_candidates", "DEFAULT_ROLLS"]

#: grasp rolls tried by default (rad): a quarter turn apart
DEFAULT_ROLLS = (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)


@dataclass
class SearchResult:
    """``table``: polars DataFrame, one row per combination, ranked (``rank`` 0 = best);
    ``strategies``: the `Strategy` objects in the same order."""

    table: object
    strategies: list

    @property
    def best(self):
        """The cheapest valid strategy; `PlanningError` when none is valid."""
        if not self.strategies or not self.strategies[0].ok:
            reasons = sorted({s.status for s in self.strategies})
            raise PlanningError(f"no valid strategy among {len(self.strategies)} combinations; statuses: {reasons}")
        return self.strategies[0]


def grasp_candidates(tool, parts=None, *, band_backs: bool = True) -> list[str]:
    """Names of the parts to grasp: ``parts`` (default all), each band among them followed by its
    other side ``"<band>_back"`` when ``band_backs`` and a hand has room there
    (`toolphys.assets.tool_parts.back_side`)."""
    from toolphys.assets.tool_parts import BACK_SUFFIX, back_side

    names = [p.name for p in tool.parts] if parts is None else [getattr(p, "name", p) for p in parts]
    if not band_backs:
        return names
    with_back = {p.name for p in tool.parts if back_side(tool.mesh, p) is not None}
    grasps = []
    for name in names:
        grasps += [name, name + BACK_SUFFIX] if name in with_back else [name]
    return list(dict.fromkeys(grasps))


def strategy_combinations(tool, *, affordances=None, functionals=None, rolls=DEFAULT_ROLLS,
                          band_backs: bool = True) -> list[tuple]:
    """Every ``(affordance, functional, roll)`` with distinct parts, in a fixed order; the grasps
    are `grasp_candidates` of ``affordances`` (default all parts, bands from both sides)."""
    aff = grasp_candidates(tool, affordances, band_backs=band_backs)
    fun = [p.name for p in tool.parts] if functionals is None else [getattr(f, "name", f) for f in functionals]
    return [(a, f, float(r)) for a in aff for f in fun if not same_part(a, f) for r in rolls]


def _solve_batch(robot, tool, goal, combos, goal_mode, knots, transcription, seed, ocp_options, finished=None):
    """Job: solve a list of combinations with one planner (top level, picklable).

    The strategies come back without their VKC (a pinocchio model per strategy is heavy to ship
    between processes); `toolphys.plan.build_vkc` rebuilds it from the names.
    """
    from toolphys.plan.planner import Planner

    planner = Planner(robot, knots=knots, transcription=transcription, **ocp_options)
    out = []
    for index, (aff, fun, roll) in combos:
        strategy = planner.solve(tool, aff, fun, goal, grasp_roll=roll, goal_mode=goal_mode, seed=seed)
        strategy.vkc = None
        out.append((index, strategy))
        if finished:
            finished(index, strategy)
    return out


def search(robot, tool, goal, *, executor=None, affordances=None, functionals=None, rolls=DEFAULT_ROLLS,
           goal_mode: str = "in_ocp", knots: int = 40, transcription: str = "inverse", seed: int = 0,
           batches: int | None = None, progress=None, known: dict | None = None, on_result=None,
           band_backs: bool = True, **ocp_options) -> SearchResult:
    """Solve every combination and rank them.

    Parameters
    ----------
    robot, tool, goal : `Robot`, `Tool`, `GoalSpec`.
    executor : a concurrent.futures-style executor (`toolphys.parallel.make_executor`); None runs
        serially in this process.
    affordances, functionals : parts to try (default: all); rolls : grasp rolls (rad).
    band_backs : also grasp every band among ``affordances`` from its other side
        (`grasp_candidates`; a handle held from either side).
    goal_mode, knots, transcription, seed : as for `toolphys.plan.planner`.
    batches : number of jobs (default: one per worker of the executor, 1 when serial).
    progress : optional callable ``progress(n_done, n_total)``.
    known : strategies already solved, by ``(affordance, functional, roll)``: not solved again
        (resuming an interrupted search).
    on_result : optional callable ``on_result(strategy)``, called in this process for each newly
        solved strategy as soon as it (serially) or its batch (executor) finishes.
    ocp_options : passed to `toolphys.plan.ocp.OCP`, e.g. ``compile=True``.

    Returns
    -------
    SearchResult : the ranked table (columns rank, affordance, functional, grasp_roll, status,
        C_u, C_qdot, T, total, solve_time, …) and the strategies.
    """
    import polars as pl

    from toolphys.parallel import as_completed

    combos = list(enumerate(strategy_combinations(tool, affordances=affordances, functionals=functionals, rolls=rolls,
                                                         band_backs=band_backs)))
    if not combos:
        raise PlanningError(f"tool '{tool.name}': no (affordance, functional) pair of distinct parts to search")
    args = (goal_mode, knots, transcription, seed, ocp_options)
    known = known or {}
    results: dict[int, object] = {i: known[c] for i, c in combos if c in known}
    todo = [(i, c) for i, c in combos if i not in results]

    def finished(index, strategy):
        results[index] = strategy
        if on_result:
            on_result(strategy)
        if progress:
            progress(len(results), len(combos))

    if progress:
        progress(len(results), len(combos))
    if executor is None:
        _solve_batch(robot, tool, goal, todo, *args, finished=finished)
    elif todo:
        n = batches or max(1, int(getattr(executor, "_max_workers", 0) or 1))
        chunks = [todo[i::n] for i in range(n) if todo[i::n]]
        futures = [executor.submit(_solve_batch, robot, tool, goal, chunk, *args) for chunk in chunks]
        for future in as_completed(futures):
            for index, strategy in future.result():
                finished(index, strategy)
    order = sorted(results, key=lambda i: (not results[i].ok, results[i].total, i))
    strategies = [results[i] for i in order]
    rows = [{"rank": r, **s.row()} for r, s in enumerate(strategies)]
    table = pl.DataFrame(rows)
    return SearchResult(table=table, strategies=strategies)
