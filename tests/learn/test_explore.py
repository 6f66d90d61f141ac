"""The IDSR explorer's computations (toolphys.learn.explore), as notebooks/physics.py shows them."""

import json

import polars as pl
import pytest

from tests.learn.planted_prg import planted_prg
from toolphys.errors import LearnError
from toolphys.learn import Hierarchy, OperonEngine, planted_dataset
from toolphys.learn.explore import (
    BUDGETS,
    edge_table,
    explore_dataset,
    find_datasets,
    find_prgs,
    hierarchy_outline,
    hierarchy_table,
    iteration_table,
    law_table,
    learning_frame,
    plain_comparison,
    prg_png,
    read_dataset,
    search_engine,
)


def test_synthetic_source_is_the_planted_dataset():
    assert explore_dataset("synthetic", n=50, seed=3).equals(planted_dataset(50, seed=3))


def test_dataset_folders_and_prg_files_are_found_at_any_depth(tmp_path):
    (tmp_path / "a" / "b").mkdir(parents=True)
    planted_dataset(30).write_parquet(tmp_path / "a" / "b" / "dataset.parquet")
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "other.parquet").write_bytes(b"")
    planted_prg().save(tmp_path / "c" / "prg.json")
    assert find_datasets(tmp_path) == {"a/b": tmp_path / "a" / "b"}
    assert find_prgs(tmp_path) == {"c/prg.json": tmp_path / "c" / "prg.json"}
    assert find_datasets(tmp_path / "absent") == {}
    assert explore_dataset(tmp_path / "a" / "b").height == 30


def test_a_loaded_frame_is_passed_through_collected():
    frame = planted_dataset(20, seed=1)
    assert explore_dataset(frame).equals(frame)
    assert explore_dataset(frame.lazy()).equals(frame)


def test_the_loader_is_passed_in_and_its_lazy_frame_collected():
    seen = []

    def load(source):
        seen.append(source)
        return planted_dataset(12).lazy()

    frame = explore_dataset("runs/somewhere", load=load)
    assert seen == ["runs/somewhere"] and isinstance(frame, pl.DataFrame) and frame.height == 12


def test_the_default_reader_reads_parquet_and_csv_and_names_what_is_wrong(tmp_path):
    frame = planted_dataset(15)
    frame.write_parquet(tmp_path / "trials.parquet")
    frame.write_csv(tmp_path / "trials.csv")
    assert read_dataset(tmp_path / "trials.parquet").equals(frame)
    assert read_dataset(tmp_path / "trials.csv").height == 15
    with pytest.raises(LearnError, match="no 'dataset.parquet'"):
        read_dataset(tmp_path)
    with pytest.raises(LearnError, match="no dataset at"):
        explore_dataset(tmp_path / "missing.parquet")
    (tmp_path / "bad.parquet").write_bytes(b"not parquet")
    with pytest.raises(LearnError, match="not a readable parquet"):
        read_dataset(tmp_path / "bad.parquet")


def test_the_evaluate_loader_reads_a_shipped_dataset_by_name():
    """What the notebooks pass in: `toolphys.evaluate.load_dataset` (learn itself may not import it)."""
    from toolphys.evaluate import load_dataset

    assert explore_dataset("walnut", load=load_dataset).equals(load_dataset("walnut", lazy=False))


def test_hierarchy_table_agrees_with_the_hierarchy():
    frame = learning_frame(planted_dataset(40))
    table = hierarchy_table(frame)
    tree = Hierarchy.from_names(frame.columns)
    assert table["variable"].to_list() == list(tree.variables)
    for row in table.iter_rows(named=True):
        assert row["parent"] == (tree.parent(row["variable"]) or "")
        assert row["depth"] == (0 if not row["parent"] else 1 + table.filter(pl.col("variable") == row["parent"])["depth"][0])
        assert row["children"] == ", ".join(tree.children(row["variable"]))
    assert table.filter(pl.col("variable") == "action.velocity.z")["parent"][0] == "action.velocity"


def test_outline_indents_children_under_their_parent():
    lines = hierarchy_outline(learning_frame(planted_dataset(40))).splitlines()
    parent = lines.index("- `action.velocity`")
    assert lines[parent + 1 : parent + 4] == ["  - `action.velocity.x`", "  - `action.velocity.y`", "  - `action.velocity.z`"]
    assert lines.index("**Effect**") < lines.index("**Simulation**") < lines.index("**Action**")


def test_iteration_table_names_the_deepened_variables():
    table = iteration_table(planted_prg())
    assert table.height == 4
    assert table["deepened"].to_list() == ["simulation.energy", "", "action.velocity", ""]
    assert table["used"][3] == "action.velocity.z"


def test_law_and_edge_tables_hold_the_prg():
    prg = planted_prg()
    laws = law_table(prg)
    assert laws["explained"].to_list() == ["effect.pieces", "simulation.contact_force"]
    assert laws["variables"].to_list() == ["simulation.contact_force", "action.velocity.z"]
    assert laws["level"].to_list() == ["effect", "simulation"]
    edges = edge_table(prg)
    assert set(zip(edges["source"], edges["target"], strict=True)) == {(e.source, e.target) for e in prg.edges}


def test_prg_png_is_a_png_image():
    assert prg_png(planted_prg())[:8] == b"\x89PNG\r\n\x1a\n"


def test_budgets_name_engines_and_an_unknown_one_is_refused():
    assert search_engine("fast").max_evaluations == BUDGETS["fast"]["max_evaluations"]
    assert search_engine("thorough") == OperonEngine()
    with pytest.raises(LearnError, match="unknown search budget 'huge'.*fast"):
        search_engine("huge")


def test_plain_comparison_reports_both_methods():
    frame = planted_dataset(80)
    prg = planted_prg()
    engine = OperonEngine(population_size=50, generations=20, max_evaluations=1_000, restarts=1)
    table = plain_comparison(frame, prg, 12.5, n_seeds=3, engine=engine, max_time=5.0)
    idsr_row, plain_row = table.row(0, named=True), table.row(1, named=True)
    assert (idsr_row["method"], plain_row["method"]) == ("IDSR", "plain regression")
    assert idsr_row["seconds"] == 12.5 and idsr_row["searches"] == 12 and idsr_row["domain_size"] == 5
    n_offered = sum(1 for c in learning_frame(frame).columns if c.split(".")[0] in ("simulation", "action"))
    assert plain_row["searches"] == 1 and plain_row["domain_size"] == n_offered == 16
    assert plain_row["seconds"] > 0
    json.dumps(table.to_dicts())
    with pytest.raises(LearnError, match="no law for 'effect.other'"):
        plain_comparison(frame, prg, 1.0, target="effect.other", engine=engine)
