"""Strategy search: every (affordance part, functional part, grasp roll) of a tool, ranked.

The grasps are every part, and every band around the tool (a handle segment) also from its other
side, ``"<band>_back"`` (`grasp_candidates`): a band's own centre is on whichever side of the handle
the mesh gives, so without its back a right hand could not hold a hammer's handle near its end in a
power grip with the face ahead (`toolphys.assets.tool_parts.back_side`).

Every combination is one trial of a `toolphys.batch.run_batch` batch: solved on the executor asked
for (serial by default), its strategy written to ``OUT/trials/KEY.json`` the moment it is solved, so
an interrupted search loses no solved strategy and a search run again into the same folder solves
only the rest. A trial's spec is the combination and the problem's description
(`SearchProblem.description`: robot, tool, goal and planner settings), so a folder's records are
never taken for those of another search. Each worker process builds one `Planner` per problem and
reuses it for the problem's strategies (`_planner`: the NLP is built once per process).

A combination that fails — a goal out of reach, a violated limit, an IPOPT failure — is kept with
its status; a trial that raised is kept as a strategy whose status is ``"error: …"``. The ranking
puts valid strategies first by total cost, then the invalid ones. Ties are broken by the
combination's order, so the table is deterministic.
"""

from __future__ import annotations

import functools
import hashlib
import math
import pickle
from dataclasses import dataclass, field

import numpy as np

from toolphys.errors import PlanningError
from toolphys.plan.vkc import same_part

__all__ = ["search", "SearchResult", "SearchProblem", "solve_strategy", "strategy_combinations", "grasp_candidates",
           "DEFAULT_ROLLS"]

#: grasp rolls tried by default (rad): a quarter turn apart
DEFAULT_ROLLS = (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)


@dataclass
class SearchResult:
    """``table``: polars DataFrame, one row per combination, ranked (``rank`` 0 = best);
    ``strategies``: the `Strategy` objects in the same order; ``report``: the search batch's
    `toolphys.batch.BatchReport` (how many strategies were solved now, how many found on disk)."""

    table: object
    strategies: list
    report: object = None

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


@dataclass(frozen=True, eq=False)
class SearchProblem:
    """What every strategy of one search shares.

    Attributes
    ----------
    robot, tool, goal : `Robot`, `Tool`, `GoalSpec`.
    goal_mode, knots, transcription, seed : as for `toolphys.plan.planner.solve`.
    ocp_options : passed to `toolphys.plan.ocp.OCP` (JSON values, e.g. ``compile=True``).
    planner_key : SHA-256 of the pickled (robot, knots, transcription, ocp_options): equal keys
        build equal planners, so a worker process reuses one (`_planner`); problems compare and
        hash by it.
    """

    robot: object
    tool: object
    goal: object
    goal_mode: str = "in_ocp"
    knots: int = 40
    transcription: str = "inverse"
    seed: int = 0
    ocp_options: dict = field(default_factory=dict)
    planner_key: str = field(init=False)

    def __post_init__(self):
        blob = pickle.dumps((self.robot, self.knots, self.transcription, sorted(self.ocp_options.items())))
        object.__setattr__(self, "planner_key", hashlib.sha256(blob).hexdigest())

    def __eq__(self, other):
        return isinstance(other, SearchProblem) and other.planner_key == self.planner_key

    def __hash__(self):
        return hash(self.planner_key)

    def description(self) -> dict:
        """The problem as JSON values: robot and tool names, goal, planner settings (but
        ``compile`` and ``inline``, which change how the NLP is evaluated, not its solution)."""
        options = {k: v for k, v in self.ocp_options.items() if k not in ("compile", "inline")}
        return {"robot": self.robot.name, "tool": self.tool.name, "goal": self.goal.to_dict(),
                "goal_mode": self.goal_mode, "knots": int(self.knots), "transcription": self.transcription,
                "seed": int(self.seed), "ocp_options": options}


@functools.lru_cache(maxsize=2)
def _planner(problem: SearchProblem):
    """The `Planner` of ``problem``'s robot and settings, built once per process and key."""
    from toolphys.plan.planner import Planner

    return Planner(problem.robot, knots=problem.knots, transcription=problem.transcription, **problem.ocp_options)


def solve_strategy(problem: SearchProblem, spec: dict) -> dict:
    """Trial of a search batch: solve the combination ``spec`` (``affordance``, ``functional``,
    ``grasp_roll``) of ``problem``; the strategy as `Strategy.to_dict` (without its VKC, which
    `toolphys.plan.build_vkc` rebuilds from the names)."""
    strategy = _planner(problem).solve(problem.tool, spec["affordance"], spec["functional"], problem.goal,
                                       grasp_roll=spec["grasp_roll"], goal_mode=problem.goal_mode, seed=problem.seed)
    return strategy.to_dict()


def _strategy_of(record, problem: SearchProblem):
    """The strategy a search trial's record holds; a failed trial as a strategy ``"error: …"``."""
    from toolphys.plan.strategy import Strategy

    if record.status == "ok":
        return Strategy.from_dict(record.result, source=f"search record {record.key}")
    spec = record.spec
    return Strategy(robot=problem.robot.name, tool=problem.tool.name, affordance=spec["affordance"],
                    functional=spec["functional"], grasp_roll=float(spec["grasp_roll"]), goal_mode=problem.goal_mode,
                    trajectory={"t": np.zeros(0), **{key: np.zeros((0, problem.robot.dof)) for key in ("q", "qdot", "u")}},
                    cost={}, status=f"error: {record.error}", goal=problem.goal,
                    meta={"traceback": record.traceback})


def search(robot, tool, goal, *, out=None, executor: str = "serial", workers: int | None = None,
           address: str | None = None, affordances=None, functionals=None, rolls=DEFAULT_ROLLS,
           goal_mode: str = "in_ocp", knots: int = 40, transcription: str = "inverse", seed: int = 0,
           band_backs: bool = True, progress=False, retry_failed: bool = False, **ocp_options) -> SearchResult:
    """Solve every combination and rank them.

    Parameters
    ----------
    robot, tool, goal : `Robot`, `Tool`, `GoalSpec`.
    out : the search's batch folder (``out/trials/KEY.json``, one strategy each): a search run
        again into it solves only what is missing. None: a temporary folder, removed at the end.
    executor, workers, address : as for `toolphys.parallel.make_executor` (``"serial"``: in this
        process).
    affordances, functionals : parts to try (default: all); rolls : grasp rolls (rad).
    band_backs : also grasp every band among ``affordances`` from its other side
        (`grasp_candidates`; a handle held from either side).
    goal_mode, knots, transcription, seed : as for `toolphys.plan.planner`.
    progress : True for a progress bar on stderr, or a callable ``progress(done, total)``.
    retry_failed : solve again the combinations whose trial raised.
    ocp_options : passed to `toolphys.plan.ocp.OCP`, e.g. ``compile=True``.

    Returns
    -------
    SearchResult : the ranked table (columns rank, affordance, functional, grasp_roll, status,
        C_u, C_qdot, T, total, solve_time, …) and the strategies.
    """
    import polars as pl

    from toolphys.batch import batch_folder, run_batch

    combos = strategy_combinations(tool, affordances=affordances, functionals=functionals, rolls=rolls,
                                   band_backs=band_backs)
    if not combos:
        raise PlanningError(f"tool '{tool.name}': no (affordance, functional) pair of distinct parts to search")
    problem = SearchProblem(robot, tool, goal, goal_mode, knots, transcription, seed, dict(ocp_options))
    described = problem.description()
    specs = [{"affordance": a, "functional": f, "grasp_roll": r, "problem": described} for a, f, r in combos]
    with batch_folder(out) as folder:
        report = run_batch(functools.partial(solve_strategy, problem), specs, folder,
                           executor=executor, workers=workers, address=address, retry_failed=retry_failed,
                           progress=progress, description=f"{robot.name} + {tool.name}")
    found = [_strategy_of(record, problem) for record in report.records]
    order = sorted(range(len(found)), key=lambda i: (not found[i].ok, found[i].total, i))
    strategies = [found[i] for i in order]
    table = pl.DataFrame([{"rank": r, **s.row()} for r, s in enumerate(strategies)])
    return SearchResult(table=table, strategies=strategies, report=report)
