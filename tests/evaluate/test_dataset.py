"""The dataset: seeds, material randomisation, fragments, rows, round trips, registry columns."""

import shutil
import zlib

import numpy as np
import polars as pl
import pytest

from tests.evaluate import dataset_trials
from tests.evaluate.dataset_trials import NOMINAL, specs, synthetic_trace, two_blocks
from tests.extras import require_extra
from toolphys import ConfigError, EvaluationError, load_dataset
from toolphys.batch import run_batch, trial_key
from toolphys.evaluate.dataset import (
    DATASET_FILE,
    PARAMETER_COLUMNS,
    dataset_frame,
    dataset_specs,
    fragment_fractions,
    randomize_material,
    trial_seed,
    write_dataset,
)
from toolphys.sim.properties import FEATURES, REGISTRY, feature_name, variable
from toolphys.sim.trace import Trace


def _run(folder, trial=dataset_trials.synthetic_trial, **kwargs):
    return run_batch(trial, specs(**kwargs), folder, executor="serial", progress=False)


def test_trial_seed_depends_on_name_and_repeat_not_order():
    a = trial_seed(7, "hammer-03", 2)
    assert a == int(np.random.SeedSequence([7, zlib.crc32(b"hammer-03"), 2]).generate_state(1)[0])
    seeds = {trial_seed(s, d, k) for s in (0, 1) for d in ("a", "b") for k in range(3)}
    assert len(seeds) == 12
    with pytest.raises(ConfigError, match="seed and repeat must be >= 0, got seed=-1"):
        trial_seed(-1, "a", 0)


def test_no_randomisation_gives_the_nominal_material_exactly():
    m = randomize_material(NOMINAL, 0.0, seed=123)
    assert m == {"E": NOMINAL.E, "nu": NOMINAL.nu, "rho": NOMINAL.rho,
                 "fracture_stretch": NOMINAL.fracture_stretch, "name": "test"}


def test_randomised_material_stays_in_its_band_and_is_seeded():
    r = 0.1
    draws = [randomize_material(NOMINAL, r, seed) for seed in range(2000)]
    f_E = np.array([d["E"] for d in draws]) / NOMINAL.E
    f_s = (np.array([d["fracture_stretch"] for d in draws]) - 1.0) / (NOMINAL.fracture_stretch - 1.0)
    for f in (f_E, f_s):
        assert f.min() >= 1 - r and f.max() <= 1 + r
        assert abs(f.mean() - 1.0) < 4 * (2 * r / np.sqrt(12)) / np.sqrt(len(f))  # 4 σ of the mean
        assert f.max() - f.min() > 1.9 * r  # the draws cover the band
    assert abs(np.corrcoef(f_E, f_s)[0, 1]) < 0.1  # independent factors
    assert all(d["nu"] == NOMINAL.nu and d["rho"] == NOMINAL.rho for d in draws)
    assert randomize_material(NOMINAL, r, 5) == randomize_material(NOMINAL, r, 5)
    with pytest.raises(ConfigError, match=r"must lie in \[0, 1\), got 1.5"):
        randomize_material(NOMINAL, 1.5, 0)


def test_fragment_fractions_are_volume_shares_of_connected_blocks():
    x, tets = two_blocks()
    trace = Trace()
    trace.append({"time": 0.0}, x, trace.add_topology(tets, np.zeros((0, 3), np.int32)))
    assert np.allclose(fragment_fractions(trace), [2 / 3, 1 / 3])
    whole = synthetic_trace(specs(randomize=0.0)[0])
    assert np.array_equal(fragment_fractions(whole), [1.0])


def test_the_row_holds_the_simulators_effect():
    from toolphys.evaluate.dataset import trial_row
    from toolphys.sim.effect import Effect, EffectRule

    spec = specs(randomize=0.0)[0]
    trace = synthetic_trace(spec)  # one block: uncracked by its topology
    trace.effect = Effect.judge([0.5, 0.3, 0.2], EffectRule(), 0.04)  # the simulator's fragments
    row = trial_row(spec, trace)
    assert row["effect"] == "cracked"
    assert (row["effect.pieces"], row["effect.largest_fragment"], row["effect.broken_fraction"]) == (3.0, 0.5, 0.04)
    trace.effect = Effect.judge([0.5, 0.3, 0.2], EffectRule(max_pieces=2), 0.04)
    assert trial_row(spec, trace)["effect"] == "smashed"  # the rule the simulator judged by
    trace.effect = None
    with pytest.raises(EvaluationError, match="no effect"):
        trial_row(spec, trace)


def _feature_columns(frame):
    return [c for c in frame.columns if c not in PARAMETER_COLUMNS]


def test_columns_are_the_registry_names_and_their_features(tmp_path):
    _run(tmp_path)
    frame = load_dataset(tmp_path)
    assert list(frame.columns[: len(PARAMETER_COLUMNS)]) == list(PARAMETER_COLUMNS)
    valid = {feature_name(v.name, f) for v in REGISTRY for f in FEATURES}
    features = _feature_columns(frame)
    assert set(features) <= valid
    for v in REGISTRY:
        if not v.blade_only:
            assert v.name in features, f"canonical feature of {v.name} missing"
    for column in features:
        name = column.split(":")[0]
        assert variable(name).name == name
    assert all(frame.schema[c] == pl.Float64 for c in features)


def test_rows_hold_parameters_features_and_effect(tmp_path):
    report = _run(tmp_path, randomize=0.1)
    broken = [s["material"]["E"] < dataset_trials.BREAKS_BELOW for s in specs(randomize=0.1)]
    assert any(broken) and not all(broken), "the seeds should give whole and broken trials"
    frame = load_dataset(tmp_path)
    assert frame.height == 4 and set(frame["status"]) == {"ok"}
    by_id = {r["trial_id"]: r for r in frame.iter_rows(named=True)}
    for spec, record in zip(specs(randomize=0.1), report.records, strict=True):
        row = by_id[trial_key(spec)]
        assert record.result == {k: row[k] for k in record.result}  # the record holds the row
        assert (row["demo"], row["repeat"], row["seed"]) == (spec["demo"], spec["repeat"], spec["seed"])
        assert row["material.E"] == spec["material"]["E"]
        assert row["material.fracture_stretch"] == spec["material"]["fracture_stretch"]
        broken = spec["material"]["E"] < dataset_trials.BREAKS_BELOW
        assert row["effect.pieces"] == (2.0 if broken else 1.0)
        assert row["effect.largest_fragment"] == pytest.approx(2 / 3 if broken else 1.0)
        assert row["effect"] == ("cracked" if broken else "uncracked")
        trace = synthetic_trace(spec)
        energy = trace.table["simulation.energy"].to_numpy()
        assert row["simulation.energy"] == energy[np.argmax(np.abs(energy))]  # canonical = peak
        assert row["simulation.energy:final"] == energy[-1]
        assert row["simulation.energy:at_contact"] == energy[2]  # first step with contact pairs
    assert frame["demo"].to_list() == ["d0", "d0", "d1", "d1"]
    assert frame["repeat"].to_list() == [0, 1, 0, 1]


def test_failed_trials_are_rows_with_their_error_and_no_features(tmp_path):
    _run(tmp_path, trial=dataset_trials.sometimes_failing_trial)
    frame = load_dataset(tmp_path)
    failed = frame.filter(pl.col("status") == "failed")
    assert failed["repeat"].to_list() == [1, 1]
    assert failed["error"].to_list() == [
        "FloatingPointError: repeat 1 of d0 diverged", "FloatingPointError: repeat 1 of d1 diverged"]
    assert failed.select(_feature_columns(frame)).null_count().row(0) == (2,) * len(_feature_columns(frame))
    assert frame.filter(pl.col("status") == "ok")["error"].null_count() == 2


def test_dataset_round_trips_and_loads_lazily(tmp_path):
    _run(tmp_path)
    path = write_dataset(tmp_path)
    assert path == tmp_path / DATASET_FILE
    gathered = dataset_frame(tmp_path)
    assert load_dataset(tmp_path).equals(gathered)
    assert load_dataset(path).equals(gathered)
    lazy = load_dataset(tmp_path, lazy=True)
    assert isinstance(lazy, pl.LazyFrame) and lazy.collect().equals(gathered)


def test_a_stale_dataset_file_is_not_used(tmp_path):
    _run(tmp_path, demos=("d0",))
    write_dataset(tmp_path)
    _run(tmp_path, demos=("d0", "d1"))
    assert load_dataset(tmp_path).height == 4
    assert pl.read_parquet(tmp_path / DATASET_FILE).height == 2


def test_the_same_trials_give_a_bit_identical_dataset_file(tmp_path):
    _run(tmp_path / "a", randomize=0.1, seed=3)
    _run(tmp_path / "b", randomize=0.1, seed=3)
    a, b = write_dataset(tmp_path / "a"), write_dataset(tmp_path / "b")
    assert a.read_bytes() == b.read_bytes()
    _run(tmp_path / "c", randomize=0.1, seed=4)
    assert write_dataset(tmp_path / "c").read_bytes() != a.read_bytes()


def test_local_pool_and_dask_cluster_write_the_same_dataset(tmp_path):
    require_extra("distributed", "cluster")
    files = []
    for executor in ("local", "dask"):
        folder = tmp_path / executor
        run_batch(dataset_trials.synthetic_trial, specs(randomize=0.1), folder, executor=executor,
                  workers=2, progress=False)
        files.append(write_dataset(folder).read_bytes())
    assert files[0] == files[1]
    assert load_dataset(tmp_path / "local").equals(load_dataset(tmp_path / "dask"))


def test_bad_dataset_paths(tmp_path):
    with pytest.raises(EvaluationError, match="is not a dataset: it has neither 'trials/' nor"):
        load_dataset(tmp_path)
    with pytest.raises(EvaluationError, match="no dataset at"):
        load_dataset(tmp_path / "missing.parquet")
    bad = tmp_path / "bad.parquet"
    bad.write_bytes(b"not parquet at all")
    with pytest.raises(EvaluationError, match="bad.parquet is not a readable parquet dataset"):
        load_dataset(bad)


def _copy_demos(folder, names):
    from toolphys.assets.demos import demos_dir

    folder.mkdir(parents=True)
    for name in names:
        shutil.copy(demos_dir() / "walnut" / f"{name}.parquet", folder / f"{name}.parquet")
    return folder


def test_specs_cover_every_demonstration_times_the_repeats():
    from toolphys.assets import list_demos, load_target
    from toolphys.assets.task import load_task

    specs_ = dataset_specs("walnut", repeats=2, randomize=0.1, seed=1)
    names = list_demos("walnut")
    assert [s["demo"] for s in specs_] == [n for n in names for _ in range(2)]
    assert [s["repeat"] for s in specs_] == [0, 1] * len(names)
    assert all(s["seed"] == trial_seed(1, s["demo_name"], s["repeat"]) for s in specs_)
    nominal = load_task("walnut").material or load_target("walnut").material  # the calibrated one
    for s in specs_:
        assert s["material"] == randomize_material(nominal, 0.1, s["seed"])
        assert s["task"] == "walnut" and s["sim"]["dt"] == 0.001
    assert len({trial_key(s) for s in specs_}) == len(specs_)


def test_keys_do_not_depend_on_where_the_demonstrations_live(tmp_path):
    names = ["walnut-003", "walnut-001"]
    a = dataset_specs("walnut", demos=_copy_demos(tmp_path / "a", names))
    b = dataset_specs("walnut", demos=_copy_demos(tmp_path / "elsewhere" / "b", names))
    assert [s["demo"] for s in a] == ["walnut-001.parquet", "walnut-003.parquet"]
    assert [trial_key(s) for s in a] == [trial_key(s) for s in b]
    assert [s["seed"] for s in a] == [trial_seed(0, n, 0) for n in ("walnut-001", "walnut-003")]


def test_a_changed_sim_setting_changes_the_keys(tmp_path):
    from toolphys.assets import data_dir

    text = (data_dir() / "configs" / "walnut.toml").read_text()
    assert "dhat = 0.0003" in text
    changed = tmp_path / "walnut.toml"
    changed.write_text(text.replace("dhat = 0.0003", "dhat = 0.0004"))
    same = tmp_path / "same.toml"
    same.write_text(text)
    nominal = [trial_key(s) for s in dataset_specs("walnut")]
    assert [trial_key(s) for s in dataset_specs(changed)] != nominal
    assert dataset_specs(same)[0]["task"] == str(same.resolve())
    assert [s["sim"] for s in dataset_specs(same)] == [s["sim"] for s in dataset_specs("walnut")]


def test_the_effect_rule_follows_the_task_labels_without_an_effect_table(tmp_path):
    from toolphys.assets.task import load_task
    from toolphys.evaluate.dataset import effect_rule_table

    assert effect_rule_table(load_task("walnut"))["kind"] == "crack"
    assert effect_rule_table(load_task("carrot"))["kind"] == "cut"
    odd = tmp_path / "odd.toml"
    odd.write_text('[task]\nname = "odd"\ntarget = "walnut"\ntool = "hammer"\neffects = ["dented"]\n')
    with pytest.raises(ConfigError, match=r"effects \['dented'\] match no rule; set \[effect\] kind"):
        effect_rule_table(load_task(odd))
