"""`toolphys.dataset_file`: the dataset reader that learning and evaluation share."""

import polars as pl
import pytest

from toolphys.dataset_file import scan_dataset_file
from toolphys.errors import EvaluationError, LearnError


def test_parquet_and_csv_read_back_the_same_rows(tmp_path):
    frame = pl.DataFrame({"action.velocity": [0.5, 1.25, 2.0], "effect.pieces": [1, 2, 5]})
    frame.write_parquet(tmp_path / "d.parquet")
    frame.write_csv(tmp_path / "d.csv")
    assert scan_dataset_file(tmp_path / "d.parquet", LearnError).collect().equals(frame)
    assert scan_dataset_file(tmp_path / "d.csv", LearnError).collect().equals(frame)


@pytest.mark.parametrize("error", [LearnError, EvaluationError])
def test_a_missing_or_broken_file_is_the_callers_error_naming_the_path(tmp_path, error):
    with pytest.raises(error, match=r"no dataset file at .*nothing\.parquet"):
        scan_dataset_file(tmp_path / "nothing.parquet", error)
    broken = tmp_path / "broken.parquet"
    broken.write_bytes(b"not a parquet file")
    with pytest.raises(error, match=r"broken\.parquet is not a readable parquet dataset"):
        scan_dataset_file(broken, error)
