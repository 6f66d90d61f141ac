"""The desired effect is a choice (issue 21 §3): the robot's best hammer strategy for each effect
the walnut PRG can aim for, a cracked walnut and a smashed one, side by side.

`effect_choice(learned, size)` searches the hammer's strategies (`toolphys.plan.search`, the
parts and rolls of ``size``) for the first robot of ``size.robots`` once per goal of ``learned``
(`toolphys.evaluate.experiments.learned_goal.LearnedGoal`: its goal and its alternatives) and
keeps the cheapest valid one of each: its parts, roll, cost, the effective mass behind the
striking part and the speed it strikes at. A search already made for one of the goals (Fig. 6a's
for the desired status) is passed in ``searches`` and not run again. With no learned goal there
is no choice to show.
"""

from __future__ import annotations

from dataclasses import dataclass

from toolphys.evaluate.experiments.settings import (
    ExperimentSize,
    batch_subfolder,
    candidate_parts,
    strike_goal,
)

__all__ = ["EffectChoice", "effect_choice", "effect_choice_lines"]


@dataclass
class EffectChoice:
    """``table``: one row per desired effect (``effect``: the status aimed for; the goal's quantity,
    value and unit; the best strategy's parts, roll, status, cost, effective mass and strike
    speed); ``robot``."""

    table: object
    robot: str


def effect_choice(learned, size: ExperimentSize | None = None, *, out=None, executor: str = "serial",
                  workers: int | None = None, address: str | None = None, seed: int = 0,
                  progress: bool = False, searches: dict | None = None) -> EffectChoice | None:
    """The best hammer strategy per desired effect (module docstring); None without a learned goal.

    ``searches``: ``{status: SearchResult}`` of this robot's hammer for those goals, already made.
    """
    import polars as pl

    from toolphys.assets import load_robot, load_target, load_tool
    from toolphys.evaluate.experiments.learned_goal import LEARNED_TASKS
    from toolphys.plan import search

    if learned.goal is None:
        return None
    size = size or ExperimentSize.full()
    robot = load_robot(size.robots[0])
    hammer, walnut = load_tool("hammer"), load_target("walnut")
    parts = candidate_parts(hammer, size.max_parts)
    status = LEARNED_TASKS[learned.task][1]
    goals = {status: learned.goal, **{s: goal for s, (goal, _) in learned.alternatives.items()}}
    rows = []
    for name, task_goal in goals.items():
        goal = strike_goal(robot, walnut, learned=task_goal, meta={"source": learned.source})
        found = (searches or {}).get(name) or search(
            robot, hammer, goal, out=batch_subfolder(out, f"search-{name}"), executor=executor, workers=workers,
            address=address, affordances=parts, functionals=parts, rolls=size.rolls, knots=size.knots, seed=seed,
            compile=size.compile, progress=progress)
        best = found.strategies[0].row()
        rows.append({"effect": name, "quantity": goal.quantity, "value": goal.value, "unit": goal.unit,
                     **{k: best[k] for k in ("affordance", "functional", "grasp_roll", "status", "total",
                                             "effective_mass", "strike_speed")}})
    return EffectChoice(table=pl.DataFrame(rows), robot=robot.name)


def effect_choice_lines(result: EffectChoice | None) -> list[str]:
    """The report's section (empty without a result)."""
    if result is None:
        return []
    from toolphys.evaluate.report import markdown_table

    return ["## The desired effect is a choice", "",
            f"{result.robot} + hammer: the cheapest strategy for each effect the walnut PRG can aim for.", "",
            markdown_table(result.table), ""]
