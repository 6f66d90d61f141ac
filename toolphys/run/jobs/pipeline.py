"""``python -m toolphys.run pipeline``: the whole loop on built-in defaults (README's main job).

Simulates a handful of walnut demonstrations, learns the PRG and a goal, plans every strategy of
the hammer for the UR5, executes the best in the simulator, and writes recordings and a summary
(`toolphys.evaluate.pipeline.run_pipeline`). Rerun into the same ``--out`` to resume: finished
simulations are kept.
"""

from __future__ import annotations

import time
from pathlib import Path

from toolphys.run.options import add_executor_options, add_out_option

SUMMARY = "the whole loop: simulate demos, learn the PRG and a goal, plan for a robot, execute the best"


def configure(parser):
    from toolphys.evaluate.pipeline import PipelineSettings

    d = PipelineSettings()
    parser.add_argument("--demos", type=int, default=d.demos, help=f"walnut demonstrations simulated (default {d.demos})")
    parser.add_argument("--target", default=d.target, help=f"walnut mesh (default {d.target})")
    parser.add_argument("--steps", type=int, default=d.steps, help=f"simulated steps per trial (default {d.steps})")
    parser.add_argument("--robot", default=d.robot, help=f"robot (default {d.robot})")
    parser.add_argument("--tool", default=d.tool, help=f"tool (default {d.tool})")
    parser.add_argument("--max-parts", type=int, default=d.max_parts,
                        help=f"parts tried as grasp and striking part, largest first (default {d.max_parts}; 0 = all)")
    parser.add_argument("--rolls", type=int, default=len(d.rolls), help=f"grasp rolls over a turn (default {len(d.rolls)})")
    parser.add_argument("--knots", type=int, default=d.knots, help=f"optimal-control intervals (default {d.knots})")
    parser.add_argument("--learn-time", type=float, default=d.learn_time, help="seconds cap of one regression search")
    parser.add_argument("--seed", type=int, default=d.seed)
    add_executor_options(parser, "trials and plans")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    add_out_option(parser, "runs/pipeline-<time>")


def run(args) -> int:
    import math

    from toolphys.errors import ConfigError
    from toolphys.evaluate.pipeline import PipelineSettings, run_pipeline

    if args.rolls < 1:
        raise ConfigError(f"--rolls must be at least 1, got {args.rolls}")
    settings = PipelineSettings(
        demos=args.demos, target=args.target, steps=args.steps, robot=args.robot, tool=args.tool,
        max_parts=args.max_parts or None, rolls=tuple(2 * math.pi * k / args.rolls for k in range(args.rolls)),
        knots=args.knots, learn_time=args.learn_time, seed=args.seed,
    )
    out = args.out or Path("runs") / f"pipeline-{time.strftime('%Y%m%d-%H%M%S')}"
    result = run_pipeline(out, settings, executor=args.executor, workers=args.workers, address=args.address,
                          progress=not args.quiet)
    s = result.summary
    print(f"goal ({s['goal_source'] if s['goal_source'] == 'learned' else 'default'}): "
          f"v_tool {[round(v, 3) for v in s['goal']['v_tool']]} m/s, d_tool {s['goal']['d_tool']:.3f} rad")
    print(f"pipeline finished in {s['wall_time']:.1f} s; outputs in {out}:")
    for name, path in result.files.items():
        print(f"  {name:<16} {path}")
    for name in ("plan_recording", "trial_recording"):
        if name in result.files:
            print(f"open the {name.split('_')[0]} with: rerun {result.files[name]}")
    return 0
