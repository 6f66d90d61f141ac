"""``bench TARGET --quick`` runs every benchmark module end to end (the library code that only
benchmarks is exercised here), and its figures obey what must hold of them. Speed itself is
measured by the benchmarks, never asserted."""

import json
import math

import pytest

from toolphys.run.cli import main
from toolphys.run.jobs.bench import TARGETS


def _bench(target, tmp_path, monkeypatch, capsys) -> dict:
    monkeypatch.chdir(tmp_path)  # relative inputs (the learn benchmark's walnut dataset) are absent here
    out = tmp_path / "out"
    assert main(["bench", target, "--quick", "--out", str(out)]) == 0
    figures = json.loads((out / "bench.json").read_text())
    printed = capsys.readouterr().out
    assert all(key in printed for key in figures) and str(out / "bench.json") in printed
    return figures


def test_every_benchmark_target_has_a_test():
    assert set(TARGETS) == {"sim", "batch", "learn", "plan", "cosim"}


def test_cosim(tmp_path, monkeypatch, capsys):
    f = _bench("cosim", tmp_path, monkeypatch, capsys)
    assert (f["target"], f["steps"]) == ("walnut_coarse", 60)
    assert math.isclose(f["ratio"], f["cosimulated_wall_s"] / f["replayed_wall_s"], rel_tol=0.01)
    assert isinstance(f["cosimulated_effect"], str) and isinstance(f["replayed_effect"], str)
    n = {label: f[f"{label}_newton_iterations"] for label in ("cosimulated", "replayed")}
    assert min(n.values()) > 0
    assert math.isclose(f["ratio_per_newton_iteration"], f["ratio"] * n["replayed"] / n["cosimulated"], rel_tol=0.01)
    assert 0.0 <= f["swing_strike_point_error_mm"] and 0.0 <= f["swing_strike_velocity_error_pct"]


def test_sim(tmp_path, monkeypatch, capsys):
    from toolphys.assets import load_target

    f = _bench("sim", tmp_path, monkeypatch, capsys)
    target = load_target(f["target"])
    assert (f["vertices"], f["tets"]) == (target.vertices.shape[0], target.tets.shape[0])
    assert f["steps"] == 30 and f["newton_iterations_total"] >= f["steps"] >= 1
    assert 1 <= f["newton_iterations_per_step_mean"] <= f["newton_iterations_per_step_max"]
    assert f["peak_contact_force_N"] > 0.0 and f["with_fracture_pieces"] >= 1
    assert math.isclose(f["wall_time_per_step_ms"], 1e3 * f["wall_time_per_trial_s"] / f["steps"], rel_tol=0.05,
                        abs_tol=0.1)
    assert any(k.startswith("contact_") for k in f), "the comparison with ipctk ran"


def test_batch(tmp_path, monkeypatch, capsys):
    f = _bench("batch", tmp_path, monkeypatch, capsys)
    for executor in ("serial", "local"):
        assert f[f"noop.{executor}.startup_s"] > 0.0
    assert "noop.dask.startup_s" in f or f["noop.dask"].startswith("unavailable")
    assert f["walnut.trials"] == 2 and f["walnut.failed"] == 0 and f["walnut.steps_per_trial"] == 20
    assert 0.0 < f["walnut.parallel_efficiency"] <= 1.0


def test_learn(tmp_path, monkeypatch, capsys):
    from toolphys.learn.formulas import QUICK_LAWS

    f = _bench("learn", tmp_path, monkeypatch, capsys)
    assert f["laws"] == len(QUICK_LAWS)
    for key in ("recovery_rate_noise_free", "recovery_rate_noise_1pct", "recovery_rate"):
        assert 0.0 <= f[key] <= 1.0
    assert math.isclose(f["recovery_rate"], (f["recovery_rate_noise_free"] + f["recovery_rate_noise_1pct"]) / 2)
    assert 0.0 < f["median_fit_seconds"] <= f["max_fit_seconds"]
    records = json.loads((tmp_path / "out" / "recovery.json").read_text())
    assert len(records) == 2 * len(QUICK_LAWS)
    assert any(k.startswith("idsr.") for k in f) and any(k.startswith("plain.") for k in f)
    assert not any(k.startswith("walnut.") for k in f)  # no simulated walnut dataset here


def test_plan(tmp_path, monkeypatch, capsys):
    import polars as pl

    from toolphys.assets import load_tool
    from toolphys.plan import strategy_combinations

    f = _bench("plan", tmp_path, monkeypatch, capsys)
    assert (f["knots"], f["compiled"]) == (12, False)
    hammer = load_tool("hammer")
    parts = [p.name for p in hammer.parts]
    expected = len(strategy_combinations(hammer, affordances=parts[:2], functionals=[hammer.human_strike], rolls=(0.0,)))
    for robot in ("ur5", "baxter_right", "human_arm", "panda"):
        assert f[f"search_{robot}_strategies"] == expected
        assert 0 <= f[f"search_{robot}_valid"] <= expected
        table = pl.read_parquet(tmp_path / "out" / f"search-{robot}.parquet")
        assert table.height == expected and table["rank"].to_list() == list(range(expected))
    for transcription, solver in (("inverse", ""), ("forward", ""), ("inverse", "_fatrop")):
        for mode in ("two_step", "in_ocp"):
            key = f"ur5_hammer_{transcription}_{mode}{solver}"
            valid, total = (int(v) for v in f[f"{key}_valid"].split("/"))
            assert 0 <= valid <= total == 4  # four part pairs, one roll
            # the last OCP solve is a part of its strategy's wall time
            assert f[f"{key}_median_solve"] is None or 0 < f[f"{key}_median_solve_share"] <= 1
    for mode in ("two_step", "in_ocp"):
        valid, total = (int(v) for v in f[f"ur5_hammer_inverse_{mode}_energy_valid"].split("/"))
        assert 0 <= valid <= total == 4
    assert 0 <= f["search_ur5_fatrop_valid"] <= expected and f["search_ur5_fatrop_two_workers_seconds"] > 0
    assert all(f[f"single_solve_{mode}_seconds"] > 0 for mode in ("two_step", "in_ocp"))
    assert pl.read_parquet(tmp_path / "out" / "search-ur5-fatrop.parquet").height == expected


def test_an_unknown_target_is_refused(capsys):
    with pytest.raises(SystemExit):
        main(["bench", "nothing"])
    assert "invalid choice" in capsys.readouterr().err
