"""Experiment 3 (paper Fig. 7): unconventional tools — the best cost of each object per robot.

For each robot and each object of ``size.tools`` (the twelve shipped tools: hammer, mallet,
axe, frying pan, mug, rock, toy duck, wrench, pliers, …), every strategy is searched for the
same strike goal and the cheapest valid one kept; objects are ranked from low to high cost with
the hammer marked. The paper finds some objects (pliers and wrench for Baxter, axe and pan for
the UR5) handier than the hammer.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from toolphys.evaluate.experiments.settings import (
    ExperimentSize,
    batch_subfolder,
    candidate_parts,
    strike_goal,
)

__all__ = ["UnconventionalTools", "unconventional_tools", "draw_unconventional_tools", "NO_FEASIBLE"]


@dataclass
class UnconventionalTools:
    """Result of `unconventional_tools`.

    table : polars DataFrame, one row per (robot, tool): ``rank`` (per robot, 0 = cheapest,
        invalid last), best parts and roll, ``status``, costs, ``valid`` (strategies valid of
        those searched), ``searched``.
    searches : ``{(robot, tool): SearchResult}``.  goals : ``{robot: GoalSpec}``.
    """

    table: object
    searches: dict
    goals: dict

    def ranking(self, robot: str) -> list[str]:
        """Tools of ``robot`` from cheapest to dearest (invalid ones last)."""
        import polars as pl

        return self.table.filter(pl.col("robot") == robot).sort("rank")["tool"].to_list()

    def cheaper_than(self, robot: str, reference: str = "hammer") -> list[str]:
        """Tools whose best strategy costs less than ``reference``'s for ``robot``."""
        ranking = self.ranking(robot)
        return ranking[: ranking.index(reference)] if reference in ranking else []


def unconventional_tools(*, goals: dict | None = None, size: ExperimentSize | None = None, out=None,
                         executor: str = "serial", workers: int | None = None, address: str | None = None,
                         seed: int = 0, searches: dict | None = None, progress: bool = False) -> UnconventionalTools:
    """Search every object of ``size.tools`` for each robot of ``size.robots`` (module docstring).

    ``searches`` may hold ``{(robot, tool): SearchResult}`` already computed for these goals.
    ``progress`` shows a bar over the (robot, object) searches. ``out``: folder of the searches,
    ``out/search-<robot>-<object>/`` (resumable; None: temporary folders); ``executor``,
    ``workers``, ``address``: where they run (`toolphys.plan.strategy_search.search`).
    """
    import polars as pl
    from tqdm import tqdm

    from toolphys.assets import load_robot, load_target, load_tool
    from toolphys.plan import search

    size = size or ExperimentSize.full()
    walnut = load_target("walnut")
    goals = dict(goals or {})
    done = dict(searches or {})
    rows = []
    bar = tqdm(total=len(size.robots) * len(size.tools), desc="Fig. 7 objects", unit="object", disable=not progress)
    for robot_name in size.robots:
        robot = load_robot(robot_name)
        goal = goals.setdefault(robot_name, strike_goal(robot, walnut))
        for tool_name in size.tools:
            key = (robot_name, tool_name)
            bar.set_postfix_str(f"{robot_name} {tool_name}")
            if key not in done:
                tool = load_tool(tool_name)
                parts = candidate_parts(tool, size.max_parts)
                done[key] = search(robot, tool, goal, out=batch_subfolder(out, f"search-{robot_name}-{tool_name}"),
                                   executor=executor, workers=workers, address=address, affordances=parts,
                                   functionals=parts, rolls=size.rolls, knots=size.knots, seed=seed,
                                   compile=size.compile)
            bar.update()
            found = done[key]
            best = found.strategies[0].row()
            valid = sum(s.ok for s in found.strategies)
            rows.append({"robot": robot_name, "tool": tool_name,
                         **{k: best[k] for k in ("affordance", "functional", "grasp_roll", "status", "C_u", "C_qdot",
                                                 "T", "total", "effective_mass", "strike_speed", "delivered")},
                         "valid": valid, "searched": len(found.strategies)})
    bar.close()
    table = pl.DataFrame(rows)
    table = table.with_columns(
        pl.when(pl.col("status") == "ok").then(pl.col("total")).otherwise(float("inf")).alias("_key")
    ).with_columns(pl.col("_key").rank("ordinal").over("robot").cast(pl.Int64).sub(1).alias("rank")).drop("_key")
    return UnconventionalTools(table=table.sort("robot", "rank"), searches=done, goals=goals)


#: the text an object's row of Fig. 7 shows when none of its strategies is feasible
NO_FEASIBLE = "no feasible strategy"


def draw_unconventional_tools(result: UnconventionalTools, path, reference: str = "hammer") -> Path:
    """Per robot, a horizontal bar chart: best total cost per object, cheapest on top, the
    reference tool (the hammer) in black; an object none of whose strategies is feasible has
    no bar but the words `NO_FEASIBLE` in its row. Below it, each feasible object's strike
    speed against the effective mass behind its striking part, with the speed the goal asks of
    a mass (`toolphys.goal.GoalSpec.speed_at`): on a goal on energy or momentum, lighter objects
    must strike faster (PNG)."""
    import numpy as np
    import polars as pl
    from matplotlib.figure import Figure
    from matplotlib.ticker import NullFormatter

    from toolphys.figure_file import save_figure

    robots = result.table["robot"].unique(maintain_order=True).to_list()
    fig = Figure(figsize=(5.5 * len(robots), 8.5), layout="constrained")
    axes = fig.subplots(2, len(robots), squeeze=False)
    for ax, robot in zip(axes[1], robots, strict=True):
        rows = result.table.filter((pl.col("robot") == robot) & (pl.col("status") == "ok"))
        mass, speed = rows["effective_mass"].to_numpy(), rows["strike_speed"].to_numpy()
        ax.scatter(mass, speed, color=["black" if t == reference else "#4c72b0" for t in rows["tool"]], zorder=3)
        for m, v, t in zip(mass, speed, rows["tool"], strict=True):
            ax.annotate(t, (m, v), textcoords="offset points", xytext=(4, 3), fontsize=7)
        goal = result.goals.get(robot)
        needed = []
        if goal is not None and len(mass):
            grid = np.geomspace(0.5 * mass.min(), 2.0 * mass.max(), 100)
            needed = [goal.speed_at(m) for m in grid]
            ax.plot(grid, needed, color="#DB4437", lw=1.5, label=f"goal: {goal.quantity} = {goal.value:.3g} {goal.unit}")
            ax.legend(fontsize=7)
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
        # from zero: under a velocity goal every object strikes at the same speed, to the solver's
        # tolerance, which an autoscaled axis would magnify
        ax.set_ylim(0.0, 1.1 * max([*speed, *needed, 1e-3]))
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.set_xlabel("effective mass behind the striking part (kg)")
        ax.set_ylabel("strike speed (m/s)")
        ax.set_title(f"{robot}: the speed each object needs", fontsize=9)
    for ax, robot in zip(axes[0], robots, strict=True):
        rows = result.table.filter(pl.col("robot") == robot).sort("rank", descending=True)
        totals = [t if s == "ok" else 0.0 for t, s in zip(rows["total"], rows["status"], strict=True)]
        colors = ["black" if t == reference else "#4c72b0" for t in rows["tool"]]
        ax.barh(rows["tool"].to_list(), totals, color=colors)
        for i, status in enumerate(rows["status"]):
            if status != "ok":
                ax.text(0.01, i, NO_FEASIBLE, transform=ax.get_yaxis_transform(), va="center", ha="left",
                        fontsize=8, color="#a03030", fontstyle="italic")
        ax.set_xlabel("best total cost C_u + C_q̇ + T (dimensionless)")
        ax.set_ylabel("object")
        ax.set_title(f"{robot}: best strategy per object")
    return save_figure(fig, path)
