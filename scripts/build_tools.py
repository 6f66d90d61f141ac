"""Build the shipped tool meshes, their part segmentation and their ``tool.toml``.

Run ``python scripts/build_tools.py`` (all tools) or ``python scripts/build_tools.py hammer knife``
from the repository root; ``--out DIR`` writes somewhere other than ``data/tools``. For each tool
``<name>`` it writes ``<out>/<name>/mesh.obj`` (tool frame, metres), ``parts.json`` (the cached
segmentation, see :mod:`toolphys.assets.tool_parts`) and ``tool.toml`` (material, density, the
parts a person grasps and strikes with, blade), deterministically: the shapes are
:mod:`toolphys.assets.tool_shapes`, the build :func:`toolphys.assets.tool_build.build_tool`.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from toolphys.assets.mesh_io import load_mesh
from toolphys.assets.paths import data_dir
from toolphys.assets.tool_build import build_tool
from toolphys.assets.tool_shapes import TOOL_SHAPES


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help=f"tools to build (default: all of {sorted(TOOL_SHAPES)})")
    parser.add_argument("--out", type=Path, default=data_dir() / "tools", help="output folder")
    args = parser.parse_args(argv)
    unknown = [name for name in args.names if name not in TOOL_SHAPES]
    if unknown:
        parser.error(f"unknown tools {unknown}; valid: {sorted(TOOL_SHAPES)}")
    for name in args.names or sorted(TOOL_SHAPES):
        folder = build_tool(name, args.out)
        mesh = load_mesh(folder / "mesh.obj")
        parts = json.loads((folder / "parts.json").read_text())["parts"]
        print(f"{name:12s} {len(mesh.faces):5d} faces  {len(parts):2d} parts  -> {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
