"""``python -m toolphys.run assets``: every shipped tool, target, robot and demonstration set."""

from __future__ import annotations

from pathlib import Path

from toolphys.errors import AssetError, ConfigError

SUMMARY = "table of every tool, target, robot and demonstration set; --show NAME records one"


def configure(parser):
    parser.add_argument("--show", metavar="NAME", help="write a rerun recording of this tool, target or robot")
    parser.add_argument("--out", type=Path, default=Path("recordings"), help="folder for --show (default recordings/)")
    parser.add_argument("--png", type=Path, metavar="OUT.png",
                        help="with --show TOOL: draw the tool's parts, coloured and labelled, to this PNG "
                             "instead of a recording")


def run(args) -> int:
    import polars as pl

    from toolphys.assets import summary

    if args.png is not None:
        if not args.show:
            raise ConfigError("--png draws the parts of the tool given with --show NAME")
        return _png(args.show, args.png)
    if args.show:
        return _show(args.show, args.out)
    with pl.Config(tbl_rows=-1, tbl_cols=-1, tbl_width_chars=200, fmt_str_lengths=60,
                   tbl_hide_dataframe_shape=True, tbl_hide_column_data_types=True):
        for title, table in (("tools", summary.tools_table), ("targets", summary.targets_table),
                             ("robots", summary.robots_table), ("demonstrations", summary.demos_table)):
            print(f"\n{title}")
            print(table())
    print("\nshow one in rerun: python -m toolphys.run assets --show NAME; "
          "draw a tool's parts: python -m toolphys.run assets --show TOOL --png OUT.png")
    return 0


def _png(name: str, path: Path) -> int:
    from toolphys.record.part_figure import draw_parts

    print(f"wrote {draw_parts(name, path)}")
    return 0


def _show(name: str, out: Path) -> int:
    from toolphys.assets import load_robot, load_target, load_tool
    from toolphys.assets.summary import asset_names
    from toolphys.record.assets import record_robot, record_target, record_tool

    names = asset_names()
    path = out / f"asset-{name}.rrd"
    if name in names["tool"]:
        record_tool(load_tool(name), path)
    elif name in names["target"]:
        record_target(load_target(name), path)
    elif name in names["robot"]:
        record_robot(load_robot(name), path)
    else:
        valid = ", ".join(n for kind in names.values() for n in kind)
        raise AssetError(f"no tool, target or robot named '{name}'; valid: {valid}")
    print(f"wrote {path}\nopen it with: rerun {path}")
    return 0
