"""Reading a written dataset file: the one reader that learning and evaluation share.

A dataset is one row per trial, written as ``dataset.parquet`` in a dataset folder (the dataset
job's ``--out``), or given as any ``.parquet`` or ``.csv`` file. This module reads only files;
gathering unwritten trial records and the shipped datasets' names are
`toolphys.evaluate.load_dataset`'s.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["DATASET_FILE", "scan_dataset_file"]

#: the file a dataset folder holds its rows in
DATASET_FILE = "dataset.parquet"


def scan_dataset_file(path, error: type[Exception]):
    """The rows of the dataset file ``path`` (``.parquet``, or ``.csv`` by its suffix) as a
    ``polars.LazyFrame`` whose schema has been read; ``error`` naming the path when the file is
    missing or is not a readable table."""
    import polars as pl

    path = Path(path)
    if not path.is_file():
        raise error(f"no dataset file at {path}: give a {DATASET_FILE}, a .parquet or a .csv file")
    try:
        frame = pl.scan_csv(path) if path.suffix == ".csv" else pl.scan_parquet(path)
        frame.collect_schema()
    except Exception as exc:  # polars raises several error types for a bad file
        kind = "csv" if path.suffix == ".csv" else "parquet"
        raise error(f"{path} is not a readable {kind} dataset: {exc}") from exc
    return frame
