"""``python -m toolphys.run bench plan``: planning speed.

Figures (seconds unless named otherwise), all with compiled problems (``compile=True``,
`toolphys.plan.compiled`) unless the key says ``interpreted`` — or the run is ``--quick``, a smoke
run of this code (its test) on interpreted problems, ``compiled`` false: compiling the problems
of four robots takes minutes to tens of minutes on a cold cache:

* ``ur5_hammer_<transcription>_<goal_mode>_median_solve`` — median wall time of the (last) OCP solve
  per strategy, UR5 + hammer at 40 knots (12 with ``--quick``), 2 m/s straight down, over 16
  strategies (4 with ``--quick``: one roll); ``…_median_solve_share`` — the median share of that
  solve in its strategy's wall time; ``…_median_strategy`` — the whole `Planner.solve` (IK, the OCP, and for ``in_ocp``
  the two-step warm start), wall time; ``…_median_strategy_cpu`` — the same in CPU seconds of
  this process (what the figure would be on an idle machine: the wall time also counts the other
  processes sharing the cores); ``…_median_strategy_valid`` (and ``…_valid_cpu``) — the same over
  the valid strategies only (an invalid one mostly measures the IK's restarts before it gives up);
  ``…_build`` — building the problems (compiling them when they are not in the disk cache yet);
  ``…_valid`` — how many strategies were valid.
* ``ur5_hammer_inverse_<goal_mode>_fatrop_…`` — the same figures with Fatrop as the NLP solver
  instead of IPOPT (`toolphys.plan.ocp.SOLVERS`), on the same problems.
* ``ur5_hammer_inverse_<goal_mode>_energy_…`` — the same figures for a goal on kinetic energy
  (:data:`ENERGY_GOAL`, J, straight down; `toolphys.goal`), whose speed follows from the chain's
  effective mass: the learned goal's cost against the velocity goal's above.
* ``ur5_hammer_inverse_two_step_interpreted_median_strategy`` (and ``_cpu``) — the same strategies
  on the interpreted problem, for comparison.
* ``search_<robot>_seconds`` / ``…_strategies`` / ``…_valid`` — the whole hammer search for
  each robot, 2 m/s straight down (every part pair, 4 rolls; ``--quick``: 2 grasp parts (and
  their other sides) × the face, 1 roll, 12 knots), serial, compiled;
  ``search_ur5_fatrop_two_workers_seconds`` (and ``…_valid``) the UR5's with Fatrop on a local
  pool of two workers, as the target asks.
* ``single_solve_<goal_mode>_seconds`` (and ``…_status``) — one `toolphys.plan.solve` call as a
  new user makes it (interpreted, its problems built in the call), UR5 + hammer, grasped by part
  0 and striking with the person's part.
* ``load_average`` — the machine's 1-minute load when the benchmark ended (cores: ``cores``).

Targets (issue #22): at most 0.020 s median per strategy (UR5 + hammer, 40 knots, a built
`Planner`); the whole UR5 hammer search under 20 s on two workers; a single `solve` call at
most 1 s.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np

__all__ = ["run", "ENERGY_GOAL"]

#: kinetic energy (J) of the energy-goal figures: 2 m/s with 1 kg behind the face
ENERGY_GOAL = 2.0


def _goal(robot, energy: float | None = None):
    from toolphys.goal import GoalSpec

    contact = robot.workspace.target_position + [0.0, 0.0, 0.03]
    if energy is not None:
        return GoalSpec(contact, [0.0, 0.0, -1.0], 0.0, quantity="action.kinetic_energy", value=energy)
    return GoalSpec(contact, [0.0, 0.0, -2.0], 0.0)


def _strategies(planner, tool, goal, combos, rolls, mode) -> dict:
    """Median solve / strategy times of every (combination, roll)."""
    solve_times, shares, walls, cpus, ok = [], [], [], [], []
    for aff, fun in combos:
        for roll in rolls:
            start, cpu = time.perf_counter(), time.process_time()
            s = planner.solve(tool, aff, fun, goal, grasp_roll=roll, goal_mode=mode)
            walls.append(time.perf_counter() - start)
            cpus.append(time.process_time() - cpu)
            if "solve_time" in s.meta:
                solve_times.append(s.meta["solve_time"])
                shares.append(s.meta["solve_time"] / walls[-1])
            ok.append(s.ok)

    def median(values, mask=None):
        kept = [v for v, m in zip(values, mask or [True] * len(values), strict=True) if m]
        return round(float(np.median(kept)), 4) if kept else None

    return {
        "median_solve": median(solve_times),
        "median_solve_share": median(shares),
        "median_strategy": median(walls),
        "median_strategy_cpu": median(cpus),
        "median_strategy_valid": median(walls, ok),
        "median_strategy_valid_cpu": median(cpus, ok),
        "valid": f"{sum(ok)}/{len(walls)}",
    }


def run(quick: bool, out: Path) -> dict:
    import polars as pl

    from toolphys.assets import load_robot, load_tool
    from toolphys.plan.planner import Planner, solve
    from toolphys.plan.strategy_search import search

    knots = 12 if quick else 40
    tool = load_tool("hammer")
    parts = [p.name for p in tool.parts]
    combos = [(tool.human_grasp, tool.human_strike), (parts[0], tool.human_strike), (tool.human_strike, parts[1]),
              (tool.human_grasp, parts[1])]
    rolls = (0.0,) if quick else (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)
    compiled = not quick
    figures: dict = {"knots": knots, "cores": os.cpu_count(), "compiled": compiled}
    ur5 = load_robot("ur5")
    goal = _goal(ur5)
    for transcription, solver in (("inverse", "ipopt"), ("forward", "ipopt"), ("inverse", "fatrop")):
        start = time.perf_counter()
        planner = Planner(ur5, knots=knots, transcription=transcription, compile=compiled, solver=solver)
        for mode in ("two_step", "in_ocp"):
            planner.ocp("two_step")
            planner.ocp(mode)
            key = f"ur5_hammer_{transcription}_{mode}" + ("_fatrop" if solver == "fatrop" else "")
            figures[f"{key}_build"] = round(time.perf_counter() - start, 3)
            for name, value in _strategies(planner, tool, goal, combos, rolls, mode).items():
                figures[f"{key}_{name}"] = value
            if transcription == "inverse" and solver == "ipopt":
                for name, value in _strategies(planner, tool, _goal(ur5, ENERGY_GOAL), combos, rolls, mode).items():
                    figures[f"{key}_energy_{name}"] = value
            start = time.perf_counter()
    for mode in ("two_step", "in_ocp"):  # a new user's one call, its problems built from nothing
        start = time.perf_counter()
        single = solve(ur5, tool, parts[0], tool.human_strike, goal, goal_mode=mode, knots=knots)
        figures[f"single_solve_{mode}_seconds"] = round(time.perf_counter() - start, 3)
        figures[f"single_solve_{mode}_status"] = single.status
    if compiled:  # the interpreted problem beside the compiled one (a quick run has only it)
        interpreted = Planner(ur5, knots=knots, transcription="inverse")
        for name, value in _strategies(interpreted, tool, goal, combos, rolls, "two_step").items():
            if name.startswith("median_strategy"):
                figures[f"ur5_hammer_inverse_two_step_interpreted_{name}"] = value
    kwargs = {"affordances": parts[:2], "functionals": [tool.human_strike], "rolls": rolls} if quick else {}
    for name in ("ur5", "baxter_right", "human_arm", "panda"):
        robot = load_robot(name)
        start = time.perf_counter()
        result = search(robot, tool, _goal(robot), knots=knots, compile=compiled, **kwargs)
        figures[f"search_{name}_seconds"] = round(time.perf_counter() - start, 2)
        figures[f"search_{name}_strategies"] = result.table.height
        figures[f"search_{name}_valid"] = result.table.filter(pl.col("status") == "ok").height
        result.table.write_parquet(out / f"search-{name}.parquet")
    start = time.perf_counter()
    result = search(ur5, tool, goal, knots=knots, compile=compiled, solver="fatrop", executor="local", workers=2,
                    **kwargs)
    figures["search_ur5_fatrop_two_workers_seconds"] = round(time.perf_counter() - start, 2)
    figures["search_ur5_fatrop_valid"] = result.table.filter(pl.col("status") == "ok").height
    result.table.write_parquet(out / "search-ur5-fatrop.parquet")
    figures["load_average"] = round(os.getloadavg()[0], 2)
    return figures
