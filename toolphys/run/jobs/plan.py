"""``python -m toolphys.run plan``: search every strategy of a tool for a robot and a goal.

Outputs in ``--out``: ``settings.json`` and ``goal.json`` (what was asked), ``search/trials/``
(each strategy's record as it is solved: the search is a `toolphys.batch.run_batch` batch),
``strategies.parquet`` / ``.csv`` (the ranked table), ``best.json`` + ``best.parquet`` (the best
trajectory) and ``plan.rrd`` (its recording). With ``--robust N`` the cheapest ``--robust-top``
valid strategies are also executed N times each, the robot in the loop, under the task's
variation, ranked by success then cost into ``robust.parquet`` / ``.csv``, and the best is the
most successful (`toolphys.evaluate.robust_ranking`).
Re-running with the same ``--out`` and settings solves only the strategies not yet in ``search/``.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from toolphys.errors import ConfigError
from toolphys.run.options import add_executor_options, add_out_option

SUMMARY = "plan tool use: rank every (grasp, striking part, roll) for a robot and a goal; record the best"


def configure(parser):
    parser.add_argument("--robot", default="ur5", help="robot name (ur5, baxter_right, human_arm, panda) or a URDF path")
    parser.add_argument("--ee-frame", default=None, help="end-effector frame (required for a URDF)")
    parser.add_argument("--tool", default="hammer", help="tool name or mesh path")
    parser.add_argument("--goal", type=Path, default=None,
                        help="GoalSpec JSON (default: strike the workspace target's top at 3 m/s straight down)")
    add_out_option(parser, "runs/plan-<robot>-<tool>-<time>; rerun into it to resume")
    parser.add_argument("--knots", type=int, default=40, help="optimal-control intervals (default 40)")
    parser.add_argument("--transcription", choices=("inverse", "forward"), default="inverse")
    parser.add_argument("--compile", action=argparse.BooleanOptionalAction, default=True,
                        help="solve compiled C (default; the first run of a problem compiles it, tens of seconds, "
                             "cached in ~/.cache/toolphys or $TOOLPHYS_CACHE) or interpreted CasADi (--no-compile)")
    parser.add_argument("--solver", choices=("ipopt", "fatrop"), default="ipopt",
                        help="NLP solver of the optimal control: IPOPT (default) or Fatrop, which exploits the "
                             "problem's stage structure")
    parser.add_argument("--goal-mode", choices=("in_ocp", "two_step"), default="in_ocp")
    parser.add_argument("--rolls", type=int, default=4, help="grasp rolls tried, evenly spaced over a turn (default 4)")
    parser.add_argument("--affordances", nargs="*", default=None,
                        help="grasp parts to try (default: all); a handle band is also held from its other side, "
                             "named <band>_back")
    parser.add_argument("--one-side", action="store_true",
                        help="hold each handle band only from the side its part normal gives (no <band>_back)")
    parser.add_argument("--functionals", nargs="*", default=None, help="striking parts to try (default: all)")
    add_executor_options(parser, "strategy solves")
    parser.add_argument("--seed", type=int, default=0, help="seed of the IK restarts")
    parser.add_argument("--baselines", action="store_true",
                        help="also plan the kinematic baseline (and mimic --demo) with the person's parts")
    parser.add_argument("--demo", default=None, help="demonstration name or file for the mimic baseline")
    parser.add_argument("--robust", type=int, default=0, metavar="N",
                        help="rank the cheapest valid strategies by their success over N executions, the robot in "
                             "the loop, under the task's variation (toolphys.evaluate.robust_ranking); 0: by cost only")
    parser.add_argument("--robust-top", type=int, default=5, metavar="K", help="how many of the cheapest --robust executes")
    parser.add_argument("--task", default="walnut", help="the task --robust executes the strategies on")
    parser.add_argument("--target", default=None, help="the target mesh --robust simulates (default the task's)")
    parser.add_argument("--steps", type=int, default=None, help="steps --robust simulates (default the task's)")
    parser.add_argument("--variation", default="default",
                        help="the variation file --robust draws from ('default': data/configs/variation.toml)")


def default_goal(robot, speed: float = 3.0, height: float = 0.03):
    """Strike the point ``height`` (m) above the workspace target straight down at ``speed`` (m/s)."""
    from toolphys.goal import GoalSpec

    return GoalSpec(robot.workspace.target_position + [0.0, 0.0, height], [0.0, 0.0, -speed], 0.0,
                    meta={"source": "toolphys.run plan default"})


def run(args) -> int:
    import polars as pl

    from toolphys.assets import load_robot, load_tool
    from toolphys.goal import GoalSpec
    from toolphys.plan import build_vkc, search
    from toolphys.record.plan import record_strategy

    robot = load_robot(args.robot, ee_frame=args.ee_frame)
    tool = load_tool(args.tool)
    goal = GoalSpec.load(args.goal) if args.goal else default_goal(robot)
    out = args.out or Path("runs") / f"plan-{robot.name}-{tool.name}-{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    settings = {"robot": robot.name, "tool": tool.name, "goal": goal.to_dict(), "knots": args.knots,
                "transcription": args.transcription, "goal_mode": args.goal_mode, "seed": args.seed,
                "solver": args.solver}
    _check_resume(out, settings)
    goal.save(out / "goal.json")
    rolls = tuple(2 * math.pi * k / args.rolls for k in range(args.rolls))
    result = search(robot, tool, goal, out=out / "search", executor=args.executor, workers=args.workers,
                    address=args.address, affordances=args.affordances, functionals=args.functionals, rolls=rolls,
                    goal_mode=args.goal_mode, knots=args.knots, band_backs=not args.one_side,
                    transcription=args.transcription, seed=args.seed, progress=True, compile=args.compile,
                    solver=args.solver)
    if result.report.skipped:
        print(f"resumed: {result.report.skipped} of {len(result.strategies)} strategies were already solved in "
              f"{out / 'search'}")
    table = result.table
    table.write_parquet(out / "strategies.parquet")
    table.write_csv(out / "strategies.csv")
    with pl.Config(tbl_rows=10, tbl_width_chars=160, fmt_str_lengths=50):
        print(table.select("rank", "affordance", "functional", "grasp_roll", "status", "C_u", "C_qdot", "T", "total").head(10))
    if args.baselines:
        _baselines(robot, tool, goal, args, out)
    valid = table.filter(pl.col("status") == "ok").height
    print(f"{valid} of {table.height} strategies valid")
    print(f"wrote {out / 'strategies.parquet'} (ranked table)")
    if valid and args.robust:
        from toolphys.evaluate.robust_ranking import robust_ranking

        ranking = robust_ranking(result, args.task, args.robust, out=out / "robust", top=args.robust_top,
                                 variation=args.variation, target=args.target, steps=args.steps,
                                 executor=args.executor, workers=args.workers, address=args.address)
        ranking.table.write_parquet(out / "robust.parquet")
        ranking.table.write_csv(out / "robust.csv")
        with pl.Config(tbl_rows=args.robust_top, tbl_width_chars=160):
            print(ranking.table.select("robust_rank", "rank", "affordance", "functional", "grasp_roll", "successes",
                                       "trials", "robust_rate", "total").head(args.robust_top))
        print(f"wrote {out / 'robust.parquet'} (ranked by success over {args.robust} varied executions, then cost)")
    if valid:
        best = ranking.best if args.robust else result.best
        best.vkc = build_vkc(robot, tool, best.affordance, best.functional, best.grasp_roll)
        best.save(out / "best")
        rrd = record_strategy(best, out / "plan.rrd")
        print(f"wrote {out / 'best.json'} + {out / 'best.parquet'} (best trajectory)")
        print(f"wrote {rrd}; open it with: rerun {rrd}")
    return 0


def _check_resume(out: Path, settings: dict) -> None:
    """Write ``settings.json``, or refuse to resume into a folder planned with other settings."""
    path = out / "settings.json"
    if path.is_file():
        previous = json.loads(path.read_text())
        if previous != json.loads(json.dumps(settings)):
            changed = sorted(k for k in settings if previous.get(k) != json.loads(json.dumps(settings[k])))
            raise ConfigError(f"{out} holds a search with other settings ({', '.join(changed)}); use another --out")
    path.write_text(json.dumps(settings, indent=2))


def _baselines(robot, tool, goal, args, out: Path) -> None:
    """The kinematic planner and, with ``--demo``, mimicking the person: ``baselines.parquet``."""
    import polars as pl

    from toolphys.plan import Planner
    from toolphys.plan.baselines import kinematic_planner, mimic_human

    planner = Planner(robot, knots=args.knots, transcription=args.transcription, compile=args.compile,
                      solver=args.solver)
    rows = [kinematic_planner(robot, tool, goal.contact_point, knots=args.knots, planner=planner, seed=args.seed)]
    if args.demo:
        from toolphys.assets import load_demo

        rows.append(mimic_human(robot, tool, load_demo(args.demo), goal=goal, knots=args.knots, planner=planner))
    table = pl.DataFrame([s.row() for s in rows])
    table.write_parquet(out / "baselines.parquet")
    print(table.select("goal_mode", "affordance", "functional", "status", "C_u", "C_qdot", "T", "total"))
    print(f"wrote {out / 'baselines.parquet'}")
