"""``python -m toolphys.run dataset``: every demonstration of a task simulated, one row per trial.

Resumable: run the same command again to finish an interrupted dataset (finished trials are
skipped; failed ones run again with ``--retry-failed``). The folder's ``dataset.json`` holds the
command that regenerates the dataset bit for bit.
"""

from __future__ import annotations

import json
import shlex
from pathlib import Path

from toolphys.run.options import add_executor_options, add_out_option

SUMMARY = "simulate a task's demonstrations (x repeats, material randomised) into a resumable dataset"


def configure(parser):
    parser.add_argument("--task", default="walnut", help="task name or TOML path (default walnut)")
    parser.add_argument("--demos", type=Path, default=None, metavar="DIR",
                        help="folder of demonstration files (*.parquet); default: the task's shipped ones")
    parser.add_argument("--randomize", type=float, default=0.0, metavar="R",
                        help="spread of E and fracture strain, factors ~ U[1-R, 1+R] (default 0: nominal)")
    parser.add_argument("--repeats", type=int, default=1, metavar="K", help="trials per demonstration (default 1)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="dataset seed (default 0)")
    parser.add_argument("--steps", type=int, default=None, help="override the task's number of steps")
    parser.add_argument("--dt", type=float, default=None, help="override the task's time step (s)")
    parser.add_argument("--limit", type=int, default=None, metavar="N", help="run only the first N trials")
    add_executor_options(parser, "trials")
    parser.add_argument("--retry-failed", action="store_true", help="run again the trials that failed before")
    parser.add_argument("--no-traces", action="store_true", help="do not keep each trial's trace")
    parser.add_argument("--record", action="store_true",
                        help="write a rerun recording of each trial this run simulates")
    parser.add_argument("--recordings", type=Path, default=Path("recordings"), metavar="DIR",
                        help="where --record writes, into DIR/<out folder name>/ (default recordings/)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_out_option(parser, "runs/dataset-TASK; rerun into it to resume", what="dataset folder")


def regeneration_command(args) -> str:
    """The command line that regenerates this dataset (the options that change its rows)."""
    words = ["python", "-m", "toolphys.run", "dataset", "--task", str(args.task)]
    if args.demos is not None:
        words += ["--demos", str(args.demos)]
    words += ["--randomize", repr(args.randomize), "--repeats", str(args.repeats), "--seed", str(args.seed)]
    for option, value in (("--steps", args.steps), ("--dt", args.dt), ("--limit", args.limit)):
        if value is not None:
            words += [option, str(value)]
    return shlex.join(words)


def run(args) -> int:
    from toolphys.batch import run_batch, write_atomic
    from toolphys.errors import ConfigError
    from toolphys.evaluate.dataset import dataset_specs, dataset_trial, write_dataset

    if args.limit is not None and args.limit < 1:
        raise ConfigError(f"--limit must be at least 1, got {args.limit}")
    specs = dataset_specs(args.task, demos=args.demos, repeats=args.repeats, randomize=args.randomize,
                          seed=args.seed, steps=args.steps, dt=args.dt)
    specs = specs[: args.limit]
    out = args.out or Path("runs") / f"dataset-{Path(str(args.task)).stem}"
    out.mkdir(parents=True, exist_ok=True)
    manifest = {"command": regeneration_command(args), "trials": len(specs),
                "task": specs[0]["task_name"], "demos": sorted({s["demo_name"] for s in specs})}
    write_atomic(out / "dataset.json", json.dumps(manifest, indent=2).encode())

    recordings = args.recordings / out.name if args.record else None
    trial = dataset_trial(out, demos=args.demos, keep_trace=not args.no_traces, recordings=recordings)
    report = run_batch(trial, specs, out,
                       executor=args.executor, workers=args.workers, address=args.address,
                       retry_failed=args.retry_failed, progress=not args.quiet,
                       description=f"dataset {manifest['task']}")
    path = write_dataset(out)
    print(f"{report.ok} ok, {len(report.failures)} failed; {report.ran} ran, {report.skipped} skipped "
          f"(already done) in {report.wall_time:.1f} s")
    for failure in report.failures[:10]:
        print(f"  failed {failure.key} ({failure.spec['demo_name']} repeat {failure.spec['repeat']}): "
              f"{failure.error}")
    if report.failures:
        print(f"run again with --retry-failed to retry the {len(report.failures)} failed trial(s)")
    print(f"wrote {path} ({len(specs)} trials; records in {out / 'trials'})")
    if recordings is not None:
        print(f"recordings of the trials run now in {recordings}/ (open one with: rerun FILE.rrd)")
    print("load it with: toolphys.load_dataset(" + repr(str(out)) + ")")
    return 1 if report.failures else 0
