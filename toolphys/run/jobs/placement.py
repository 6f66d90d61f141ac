"""``python -m toolphys.run placement``: Fig. 4's ranking over where the walnut lies for the person.

Repeats Fig. 4 (`toolphys.evaluate.experiments.human_strategies`) at every table height and
walnut distance given (`toolphys.evaluate.experiments.human_placement`) and writes
``placement.csv`` (one row per placement) and ``placement.png`` (the person's rank as a heat map)
into ``--out``; each placement's search goes to ``--out/placements/<height>-<distance>/`` as it is
solved, so a run again into the same ``--out`` solves only what is missing.
"""

from __future__ import annotations

import time
from pathlib import Path

from toolphys.run.options import add_executor_options, add_out_option

SUMMARY = "Fig. 4 at several table heights and walnut distances: where does the person's strategy rank?"


def configure(parser):
    from toolphys.evaluate.experiments.human_placement import DEFAULT_DISTANCES, DEFAULT_HEIGHTS

    parser.add_argument("--heights", type=float, nargs="+", default=list(DEFAULT_HEIGHTS),
                        help="table-top heights, world z (m); the human arm's own is 0.80")
    parser.add_argument("--distances", type=float, nargs="+", default=list(DEFAULT_DISTANCES),
                        help="walnut distances in front of the pelvis (m); the human arm's own is 0.40")
    parser.add_argument("--quick", action="store_true", help="Fig. 4 at the quick size (three parts of the hammer)")
    parser.add_argument("--verified", type=int, default=0,
                        help="execute this many of the cheapest strategies at each placement on the size's walnut, "
                             "so the table gives the person's rank and cost excess among those that crack it "
                             "(default 0: the ranking by planned cost only)")
    parser.add_argument("--seed", type=int, default=0)
    add_executor_options(parser, "strategy solves")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    add_out_option(parser, "runs/placement-<time>")


def run(args) -> int:
    import polars as pl
    from tqdm import tqdm

    from toolphys.evaluate.experiments import ExperimentSize, draw_human_placement, human_placement

    size = ExperimentSize.quick() if args.quick else ExperimentSize.full()
    out = args.out or Path("runs") / f"placement-{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    bar = tqdm(total=len(args.heights) * len(args.distances), unit="placement", disable=args.quiet)

    def progress(done, total):
        bar.update(done - bar.n)

    started = time.perf_counter()
    result = human_placement(heights=args.heights, distances=args.distances, size=size, out=out / "placements",
                             executor=args.executor, workers=args.workers, address=args.address, seed=args.seed,
                             verified=args.verified, progress=progress)
    bar.close()
    result.table.write_csv(out / "placement.csv")
    figure = draw_human_placement(result, out / "placement.png")
    with pl.Config(tbl_rows=-1, tbl_cols=-1, tbl_width_chars=160, tbl_hide_dataframe_shape=True):
        print(result.table)
    print(f"{result.table.height} placements in {time.perf_counter() - started:.1f} s; "
          f"wrote {out / 'placement.csv'} and {figure}")
    return 0
