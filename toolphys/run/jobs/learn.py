"""``python -m toolphys.run learn``: IDSR on a dataset -> prg.json, prg.png, goal.json."""

from __future__ import annotations

import json
import time
from pathlib import Path

SUMMARY = "learn the PRG of an effect (IDSR) and sample a goal (v_tool, d_tool) for a desired effect"


def configure(parser):
    parser.add_argument("--dataset", default=None,
                        help="dataset folder, parquet or CSV file (one row per trial), a shipped dataset's name "
                             "(walnut, carrot), or 'synthetic'")
    parser.add_argument("--synthetic", action="store_true", help="use the planted-chain synthetic dataset")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default runs/learn-<time>)")
    parser.add_argument("--target", default="effect.pieces", help="effect variable to explain")
    parser.add_argument("--exclude", nargs="*", default=[], metavar="VAR",
                        help="variables left out (e.g. simulation.broken_faces when the target is effect.broken_fraction)")
    parser.add_argument("--effect", type=float, default=None, help="desired effect value (default: the data's median)")
    parser.add_argument("--samples", type=int, default=50, help="goals sampled; goal.json holds their mean")
    parser.add_argument("--contact-point", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("X", "Y", "Z"), help="contact point (m, task frame)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-seeds", type=int, default=3, help="searches per IDSR iteration (used = majority)")
    parser.add_argument("--max-time", type=float, default=10.0, help="seconds cap of one search")
    parser.add_argument("--features", nargs="*", default=[""], metavar="F",
                        help="feature suffixes to learn from besides the canonical columns (e.g. peak at_contact)")
    parser.add_argument("--strict", action="store_true", help="fail on constant variable columns instead of dropping them")
    parser.add_argument("--quick", action="store_true", help="small search budget (smoke runs)")
    parser.add_argument("--units", choices=("registry", "none"), default="registry",
                        help="registry: every search is dimensionally consistent, with the simulator registry's units "
                             "(the default); none: search without units")


def _load(args):
    import polars as pl

    from toolphys.errors import ConfigError
    from toolphys.evaluate.dataset import load_dataset
    from toolphys.learn.synthetic import planted_dataset

    if args.synthetic or args.dataset == "synthetic":
        return planted_dataset(seed=args.seed), "synthetic"
    if args.dataset is None:
        raise ConfigError("learn: give --dataset PATH (folder, parquet or CSV, or a shipped name) or --synthetic")
    path = Path(args.dataset)
    if path.suffix == ".csv":
        if not path.is_file():
            raise ConfigError(f"learn: dataset {path} does not exist")
        return pl.read_csv(path), str(path)
    return load_dataset(args.dataset, lazy=False), args.dataset


def _units(frame, args):
    """The registry's unit of every variable column (``--units registry``), or ``None``."""
    from toolphys.errors import ConfigError
    from toolphys.learn.hierarchy import is_variable_name
    from toolphys.sim import dataset_units

    if args.units == "none":
        return None
    units = dataset_units(frame.columns)
    unknown = [c for c in frame.columns if is_variable_name(c) and c not in units]
    if unknown:
        raise ConfigError(f"learn: the column(s) {unknown} are not variables of the simulator's registry, so their units "
                          "are unknown; rename them to registry names or learn without units (--units none)")
    print(f"  units: the registry's, for {len(units)} variables (dimensionally consistent searches)")
    return units


def run(args) -> int:
    import numpy as np

    from toolphys.learn import GoalSampler, OperonEngine, draw_prg, idsr
    from toolphys.learn.goal_explore import mean_goal

    frame, source = _load(args)
    out = args.out or Path("runs") / f"learn-{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    engine = OperonEngine(population_size=200, generations=100, max_evaluations=20_000, restarts=1) if args.quick else OperonEngine()
    print(f"IDSR on {source}: {frame.height} trials, target {args.target}")
    features = sorted({"", *args.features})
    units = _units(frame, args)
    prg = idsr(frame, args.target, seed=args.seed, n_seeds=args.n_seeds, max_time=args.max_time, engine=engine,
               features=features, drop_constant=not args.strict, exclude=args.exclude, units=units)
    if prg.dropped:
        print(f"  constant columns left out: {prg.dropped}")
    for record in prg.log:
        print(f"  [{record['target']} iter {record['iteration']}] domain {record['domain']} -> used {record['used']}")
    for name, law in prg.expressions.items():
        print(f"  {law.with_units()}    (NMSE {law.loss:.3g}, complexity {law.complexity}, "
              f"held-out R² {prg.held_out_r2.get(name, float('nan')):.3f})")
    prg.save(out / "prg.json")
    draw_prg(prg, out / "prg.png")
    effect = float(np.median(frame[args.target].to_numpy())) if args.effect is None else args.effect
    goals = GoalSampler(frame, prg, seed=args.seed).sample(effect, n=args.samples, seed=args.seed, contact_point=args.contact_point)
    goal = mean_goal(goals, effect, target=args.target, contact_point=args.contact_point)
    goal.save(out / "goal.json")
    (out / "goals.json").write_text(json.dumps([g.to_dict() for g in goals], indent=2))
    print(f"  goal for {args.target} = {effect:g}: {goal.quantity} {goal.value:.4g} {goal.unit} (± {100 * goal.tolerance:.0f} %), "
          f"direction {np.round(goal.direction, 3).tolist()}, d_tool {goal.d_tool:.3f} rad")
    print(f"wrote {out / 'prg.json'}, {out / 'prg.png'}, {out / 'goal.json'}, {out / 'goals.json'}")
    return 0
