"""Command-line options that several jobs share, defined once."""

from __future__ import annotations

from pathlib import Path

from toolphys.parallel import EXECUTORS

__all__ = ["add_executor_options", "add_out_option"]


def add_executor_options(parser, work: str = "trials") -> None:
    """``--executor``, ``--workers`` and ``--address`` (`toolphys.parallel.make_executor`);
    ``work`` says what runs there (for the help)."""
    parser.add_argument("--executor", choices=EXECUTORS, default="local",
                        help=f"where the {work} run: a local process pool (default), a Dask cluster, or serially")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="worker processes (default: the machine's cores)")
    parser.add_argument("--address", default=None,
                        help="Dask scheduler tcp://host:port (with --executor dask)")


def add_out_option(parser, default: str, what: str = "output folder") -> None:
    """``--out DIR``, whose default (``None`` here: the job fills it in) is described by
    ``default``, e.g. ``runs/plan-<robot>-<tool>-<time>``."""
    parser.add_argument("--out", type=Path, default=None, metavar="DIR", help=f"{what} (default {default})")
