"""Experiment 4 (paper Fig. 8): cutting the carrot — the knife with and without the orientation
goal, and the hammer used as a knife.

Per robot, three plans for a downward cut at the carrot's top centre (speed ``speed``, or the
carrot PRG's learned goal, ``goal``: its quantity, direction and ``d_tool``):

* ``knife, velocity only`` — the planner is told the velocity but not the orientation: every
  (grasp, striking part, roll) of the knife and every ``d_tool`` of ``free_angles`` is planned
  and the cheapest valid strategy kept, whatever part leads;
* ``knife, with orientation`` — the learned orientation of cutting: the blade edge
  (``tool.human_strike``) leads with its normal along the velocity (``d_tool = 0``), and of those
  strategies the cheapest whose blade angle is at most ``max_blade_angle`` is kept (the goal's
  ``d_tool`` fixes the normal, not the blade's turn about the velocity, so the grasp rolls
  searched choose it);
* ``hammer as a knife`` — every hammer part with ``d_tool = 0``: which part does it cut with?

For each the table gives the cost, the parts, the angle between the striking part's normal and
the velocity at contact, and, for a blade, the *blade angle*: the angle between the blade plane
(normal ``R blade_normal``) and the cut plane (the plane across the carrot, normal ``x̂`` of the
task frame): ``arccos |R n_b · x̂|`` (rad). For the hammer, the striking part's area (m²) beside
the tool's median part area says whether it chose a narrow edge.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from toolphys.evaluate.experiments.settings import (
    ExperimentSize,
    batch_subfolder,
    candidate_parts,
    strike_goal,
)

__all__ = ["CarrotCutting", "carrot_cutting", "draw_carrot_cutting", "contact_angles", "VARIANTS"]

VARIANTS = ("knife, velocity only", "knife, with orientation", "hammer as a knife")
#: d_tool values (rad) the velocity-only plan may choose from
FREE_ANGLES = (0.0, 0.25 * math.pi, 0.5 * math.pi)


@dataclass
class CarrotCutting:
    """Result of `carrot_cutting`: ``table`` (one row per robot and variant) and the strategies
    ``{(robot, variant): Strategy}``."""

    table: object
    strategies: dict
    speed: float
    goals: dict = field(default_factory=dict)

    def asked(self, number=lambda value: f"{value:.3g}") -> str:
        """What the cut was planned for, in words, its number written by ``number``."""
        goal = next(iter(self.goals.values()), None)
        if goal is None or goal.quantity == "action.velocity":
            return f"{number(self.speed if goal is None else goal.speed)} m/s"
        return f"{goal.quantity} = {number(goal.value)} {goal.unit}"


def contact_angles(strategy) -> tuple[float, float]:
    """``(d_tool, blade angle)`` at the strategy's goal instant (rad; blade angle NaN without a blade)."""
    import pinocchio as pin

    from toolphys.evaluate.tool_motion import strategy_vkc

    vkc = strategy_vkc(strategy)
    model, data = vkc.model, vkc.model.createData()
    q, v = np.asarray(strategy.trajectory["q"][-1], float), np.asarray(strategy.trajectory["qdot"][-1], float)
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    fid = model.getFrameId(vkc.functional_frame)
    vel = pin.getFrameVelocity(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
    normal = data.oMf[fid].rotation[:, 2]
    d_tool = float(np.arccos(np.clip(normal @ vel / max(np.linalg.norm(vel), 1e-12), -1.0, 1.0)))
    if not vkc.tool.blade or vkc.tool.blade_normal is None:
        return d_tool, math.nan
    R = data.oMf[model.getFrameId(vkc.tool_frame)].rotation
    n_blade = R @ np.asarray(vkc.tool.blade_normal, float)
    return d_tool, float(np.arccos(np.clip(abs(n_blade[0]), 0.0, 1.0)))


def _cheapest(strategies, max_blade_angle=None):
    valid = [s for s in strategies if s.ok]
    if max_blade_angle is not None:
        valid = [s for s in valid if contact_angles(s)[1] <= max_blade_angle] or valid
    return min(valid, key=lambda s: s.total) if valid else strategies[0]


def carrot_cutting(*, speed: float = 1.0, goal=None, size: ExperimentSize | None = None, out=None, executor: str = "serial",
                   workers: int | None = None, address: str | None = None, seed: int = 0,
                   free_angles=FREE_ANGLES, max_blade_angle: float = math.radians(15.0)) -> CarrotCutting:
    """Plan the three cutting variants for each robot of ``size.robots`` (module docstring).

    speed : cutting speed at contact (m/s; the shipped carrot demonstrations cut at ≥ 0.6 m/s).
    goal : a `toolphys.evaluate.experiments.learned_goal.LearnedGoal` of the carrot: plan for it
        instead (the velocity-only plan with its ``d_tool`` replaced by each free angle), or None.
    free_angles : the ``d_tool`` (rad) the velocity-only plan chooses from.
    max_blade_angle : blade angle (rad) the oriented plan must meet when one of its strategies
        can (the shipped demonstrations cut below 15°).
    out : folder of the searches, ``out/<robot>-knife-free-<d_tool>/``, ``-knife-oriented/``, ``-hammer/`` (resumable); None:
        temporary folders.  executor, workers, address : where they run
        (`toolphys.plan.strategy_search.search`).
    """
    import polars as pl

    from toolphys.assets import load_robot, load_target, load_tool
    from toolphys.plan import search

    size = size or ExperimentSize.full()
    carrot = load_target("carrot")
    knife, hammer = load_tool("knife"), load_tool("hammer")
    rows, strategies, goals = [], {}, {}
    for name in size.robots:
        robot = load_robot(name)
        common = dict(executor=executor, workers=workers, address=address, rolls=size.rolls, knots=size.knots,
                      seed=seed, compile=size.compile)
        parts = candidate_parts(knife, size.max_parts)
        cut = goal.goal_for(robot, carrot, speed=speed) if goal is not None else strike_goal(robot, carrot, speed=speed)
        goals[name] = cut
        free = [s for d in free_angles
                for s in search(robot, knife, dataclasses.replace(cut, d_tool=d), affordances=parts,
                                functionals=parts, out=batch_subfolder(out, f"{name}-knife-free-{d!r}"),
                                **common).strategies]
        oriented = search(robot, knife, cut, affordances=parts,
                          functionals=[knife.human_strike], out=batch_subfolder(out, f"{name}-knife-oriented"),
                          **common).strategies
        hparts = candidate_parts(hammer, size.max_parts)
        as_knife = search(robot, hammer, cut, affordances=hparts,
                          functionals=hparts, out=batch_subfolder(out, f"{name}-hammer"), **common).strategies
        median_area = {t.name: float(np.median([p.area for p in t.parts])) for t in (knife, hammer)}
        for variant, found, tool in zip(VARIANTS, (free, oriented, as_knife), (knife, knife, hammer), strict=True):
            best = _cheapest(found, max_blade_angle if variant == VARIANTS[1] else None)
            strategies[(name, variant)] = best
            d_tool, blade = contact_angles(best) if best.ok else (math.nan, math.nan)
            rows.append({
                "robot": name, "variant": variant, "tool": best.tool, "affordance": best.affordance,
                "functional": best.functional, "grasp_roll": float(best.grasp_roll), "status": best.status,
                "aligned": bool(blade <= max_blade_angle), "total": float(best.cost.get("total", math.nan)), "C_u": float(best.cost.get("C_u", math.nan)),
                "C_qdot": float(best.cost.get("C_qdot", math.nan)), "d_tool": d_tool, "blade_angle": blade,
                "part_area": float(tool.part(best.functional).area) if best.ok else math.nan,
                "median_part_area": median_area[tool.name], "valid": sum(s.ok for s in found), "searched": len(found),
            })
    return CarrotCutting(table=pl.DataFrame(rows), strategies=strategies, speed=float(speed), goals=goals)


def draw_carrot_cutting(result: CarrotCutting, path) -> Path:
    """Per robot and variant: the best total cost (bars) and the blade / normal angle at contact
    (markers, degrees, right axis) (PNG)."""
    from matplotlib.figure import Figure

    from toolphys.figure_file import save_figure

    table = result.table
    fig = Figure(figsize=(7.5, 4.5), layout="constrained")
    ax = fig.subplots()
    x = np.arange(table.height)
    colors = {VARIANTS[0]: "#c44e52", VARIANTS[1]: "#55a868", VARIANTS[2]: "#8172b2"}
    totals = np.nan_to_num(table["total"].to_numpy(), nan=0.0)
    ax.bar(x, totals, color=[colors[v] for v in table["variant"]])
    ax.set_xticks(x, [f"{r}\n{v}\n{f}" for r, v, f in zip(table["robot"], table["variant"], table["functional"], strict=True)],
                  fontsize=6)
    ax.set_ylabel("best total cost (dimensionless)")
    ax.set_xlabel("robot, variant, striking part")
    twin = ax.twinx()
    twin.plot(x, np.degrees(table["blade_angle"].to_numpy()), "kD", label="blade angle to the cut plane (°)")
    twin.plot(x, np.degrees(table["d_tool"].to_numpy()), "k^", mfc="none", label="normal–velocity angle (°)")
    twin.set_ylabel("angle at contact (°)")
    twin.legend(fontsize=7, loc="upper left")
    ax.set_title(f"cutting the carrot for {result.asked()}")
    return save_figure(fig, path)
