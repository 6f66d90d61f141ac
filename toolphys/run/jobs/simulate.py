"""``python -m toolphys.run simulate``: one trial of a task, its trace written under runs/."""

from __future__ import annotations

import time
from pathlib import Path

SUMMARY = "simulate one trial (a demonstration's tool strikes the task's target); trace under runs/"


def configure(parser):
    parser.add_argument("--task", default="walnut", help="task name (walnut, carrot) or TOML path")
    parser.add_argument("--demo", required=True, help="demonstration name (e.g. walnut-000) or file")
    parser.add_argument("--steps", type=int, default=None, help="number of steps (default: the task's)")
    parser.add_argument("--dt", type=float, default=None, help="time step in s (default: the task's)")
    parser.add_argument("--out", type=Path, default=None, help="trace folder (default runs/simulate-<demo>-<time>)")
    parser.add_argument("--target", default=None, help="another target than the task's (e.g. walnut_coarse)")
    parser.add_argument("--record", action="store_true", help="also write a rerun recording to recordings/")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args) -> int:
    from toolphys.errors import SimulationError
    from toolphys.sim.simulation import simulate

    out = args.out or Path("runs") / f"simulate-{Path(str(args.demo)).stem}-{time.strftime('%Y%m%d-%H%M%S')}"
    start = time.perf_counter()
    try:
        trace = simulate(args.task, args.demo, steps=args.steps, dt=args.dt, progress=not args.no_progress, out=out,
                         target=args.target)
    except SimulationError as exc:
        if exc.trace is not None:
            print(f"the trace up to the failing step is in {out}")
        raise
    table = trace.table
    steps = table.height - 1
    newton = table["newton_iterations"].to_numpy()[1:]
    print(f"task {trace.meta.get('task')}  demo {trace.meta.get('demo')}  tool {trace.meta.get('tool')}  "
          f"target {trace.meta.get('target')}")
    print(f"steps {steps}  simulated {table['time'][-1] - table['time'][0]:.4f} s  "
          f"wall {time.perf_counter() - start:.1f} s")
    print(f"Newton iterations per step: mean {newton.mean():.2f}, max {newton.max()}")
    print(f"peak contact force on the target {table['simulation.contact_force'].max():.3f} N, "
          f"peak elastic energy {table['simulation.energy.elastic'].max():.4g} J, "
          f"min distance {table['min_distance'].min():.3e} m")
    effect = trace.effect
    print(f"effect: {effect.pieces} piece(s), largest {effect.largest_fragment:.1%} of the volume, "
          f"{effect.broken_fraction:.1%} of the faces broken, status {effect.status}")
    print(f"wrote {out}")
    if args.record:
        from toolphys.record.trace import record_trace

        path = record_trace(trace, Path("recordings") / f"{out.name}.rrd")
        print(f"wrote {path}\nopen it with: rerun {path}")
    return 0
