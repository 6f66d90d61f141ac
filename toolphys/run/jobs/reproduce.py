"""``python -m toolphys.run reproduce [--quick]``: the paper's five experiments and report.md.

Writes ``runs/reproduce-ID/report.md`` with tables and PNG figures, each result beside the
paper's (`toolphys.evaluate.experiments.reproduce`). Resumable: run the same command with the
same ``--out`` to continue; finished experiments and Table I trials are not recomputed.
"""

from __future__ import annotations

import time
from pathlib import Path

from toolphys.evaluate.experiments.settings import GOAL_SOURCES
from toolphys.run.options import add_executor_options, add_out_option

SUMMARY = "run the paper's five experiments (Fig. 4, 6a, 7, 8, Table I) into report.md; --quick for minutes"


def configure(parser):
    parser.add_argument("--quick", action="store_true",
                        help="fewer parts and trials, short trials on the coarse walnut (minutes, not hours)")
    parser.add_argument("--trials", type=int, default=None, help="Table I trials per robot and planner (override)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--goal", choices=GOAL_SOURCES, default="learned",
                        help="plan the walnut experiments for the walnut PRG's learned goal (default) or the fixed "
                             "2.5 m/s strike goal (the ablation)")
    parser.add_argument("--ablation", action="store_true",
                        help="with the learned goal, also run every experiment for the fixed goal into OUT/ablation and "
                             "report the two side by side")
    add_executor_options(parser, "plans and trials")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    add_out_option(parser, "runs/reproduce-<quick|full>-<time>; rerun into it to resume")


def run(args) -> int:
    import dataclasses

    from toolphys.errors import ConfigError
    from toolphys.evaluate.experiments import ExperimentSize, reproduce

    size = ExperimentSize.quick() if args.quick else ExperimentSize.full()
    if args.trials is not None:
        size = dataclasses.replace(size, trials=args.trials)
    size = dataclasses.replace(size, goal=args.goal)
    if args.ablation and args.goal != "learned":
        raise ConfigError("--ablation sets the fixed goal beside the learned one; it needs --goal learned, not "
                          f"--goal {args.goal}")
    out = args.out or Path("runs") / f"reproduce-{'quick' if args.quick else 'full'}-{time.strftime('%Y%m%d-%H%M%S')}"
    result = reproduce(out, size, executor=args.executor, workers=args.workers, address=args.address, seed=args.seed,
                       progress=not args.quiet, ablation=args.ablation)
    table = result.results["success_rates"].table
    for row in table.iter_rows(named=True):
        print(f"  {row['robot']:<13} {row['planner']:<10} {row['successes']}/{row['trials']} cracked "
              f"({100 * row['rate']:.0f} %, 95 % CI {100 * row['ci_low']:.0f}–{100 * row['ci_high']:.0f} %)"
              + (f", not executable: {row['status']}" if row["not_executable"] else "")
              + (f", {row['failed']} failed" if row["failed"] else ""))
    resumed = f" ({len(result.resumed)} experiments resumed)" if result.resumed else ""
    print(f"reproduction finished in {result.duration:.1f} s ({result.duration / 60:.1f} min){resumed}")
    if result.timings:
        total = sum(result.timings.values())
        print(f"the experiments took {total:.1f} s ({total / 3600:.2f} h) over every invocation into {out} "
              "(timings.json)")
    print(f"wrote {result.report} and figures {', '.join(p.name for p in result.figures.values())} in {out}")
    return 0
