"""Build the shipped targets: ``python scripts/build_targets.py`` → ``data/targets/<name>/``.

For each target it writes ``mesh.npz`` (a TetGen tet mesh resting on the table, metres) and
``material.toml`` (the shape's uncalibrated default), deterministically: the shapes are
:mod:`toolphys.assets.target_shapes`, the build :func:`toolphys.assets.target_build.build_target`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from toolphys.assets.paths import data_dir
from toolphys.assets.target_build import build_target
from toolphys.assets.target_shapes import TARGET_SHAPES
from toolphys.assets.targets import load_target


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", default=sorted(TARGET_SHAPES),
                        help=f"targets to build (default all: {sorted(TARGET_SHAPES)})")
    parser.add_argument("--out", type=Path, default=data_dir() / "targets", help="output folder")
    args = parser.parse_args(argv)
    unknown = [name for name in args.names if name not in TARGET_SHAPES]
    if unknown:
        parser.error(f"unknown targets {unknown}; valid: {sorted(TARGET_SHAPES)}")
    for name in args.names:
        folder = build_target(name, args.out)
        meta = load_target(folder).meta
        q = meta["quality"]
        size = " x ".join(f"{1e3 * e:.1f}" for e in meta["extent_m"])
        print(
            f"{name:14s} {q['n_vertices']:5d} vertices {q['n_tets']:6d} tets  {size} mm  "
            f"min dihedral {np.degrees(q['min_dihedral']):5.1f} deg  "
            f"volume {q['min_volume'] * 1e9:.3g}..{q['max_volume'] * 1e9:.3g} mm^3"
        )
        print(f"  wrote {folder}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
