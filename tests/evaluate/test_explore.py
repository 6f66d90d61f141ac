"""The trial explorer's computations (toolphys.evaluate.explore), as notebooks/simulate.py shows them."""

import pytest

from tests.evaluate.dataset_trials import BREAKS_BELOW, NOMINAL, specs, synthetic_trace
from toolphys.assets import load_task
from toolphys.errors import AssetError, EvaluationError
from toolphys.evaluate.explore import (
    find_traces,
    frame_figure,
    frame_summary,
    material_choices,
    run_trial,
    trace_figure,
    trial_outcome,
    trial_task,
)
from toolphys.sim import Trace


def spec_with(E):
    spec = specs(demos=("d0",), repeats=1)[0]
    spec["material"] = {**spec["material"], "E": E}
    return spec


def breaking_spec():
    return spec_with(0.5 * BREAKS_BELOW)


def test_trial_task_replaces_the_target_only_when_asked():
    task = trial_task("walnut", "walnut_coarse")
    assert task.target == "walnut_coarse" and task.name == "walnut" and task.sim == load_task("walnut").sim
    assert trial_task("walnut").target == "walnut"
    with pytest.raises(AssetError, match="no_such_target"):
        trial_task("walnut", "no_such_target")


def test_saved_traces_are_found_and_reload(tmp_path):
    trace = synthetic_trace(specs(demos=("d0",), repeats=1)[0])
    trace.save(tmp_path / "a" / "t0")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "table.parquet").write_bytes(b"")  # not a whole trace
    found = find_traces(tmp_path)
    assert found == {"a/t0": tmp_path / "a" / "t0"}
    assert Trace.load(found["a/t0"]).table.equals(trace.table)


def test_outcome_counts_the_fragments_by_the_task_rule():
    whole = trial_outcome(synthetic_trace(spec_with(2.0 * BREAKS_BELOW)))
    assert (whole["pieces"], whole["largest_fragment"], whole["effect"]) == (1, 1.0, "uncracked")
    broken = trial_outcome(synthetic_trace(breaking_spec()))
    assert broken["pieces"] == 2 and broken["largest_fragment"] == pytest.approx(2 / 3)
    assert broken["effect"] == "cracked"
    # five frames: the initial state and four steps of 1 ms
    assert broken["steps"] == 4 and broken["duration"] == pytest.approx(broken["steps"] * 1e-3)
    force = synthetic_trace(breaking_spec()).table["simulation.contact_force"].to_numpy()
    assert broken["peak_contact_force"] == pytest.approx(force.max())


def test_materials_are_the_shipped_targets():
    choices = material_choices()
    assert any(key.startswith("walnut_coarse: ") for key in choices)
    assert all(m.E > 0 and m.fracture_stretch > 1 for m in choices.values())


def test_figures_and_frames():
    trace = synthetic_trace(breaking_spec())
    fig = trace_figure(trace, ["simulation.contact_pairs"])
    assert len(fig.axes) == 1 and list(fig.axes[0].lines[0].get_ydata()) == [0, 0, 1, 1, 1]
    with pytest.raises(EvaluationError, match="no column"):
        trace_figure(trace, ["nope"])
    assert frame_summary(trace, -1)["time"] == pytest.approx(4e-3)
    with pytest.raises(EvaluationError, match="frame 9 is outside"):
        frame_summary(trace, 9)
    assert "frame 4" in frame_figure(trace, -1).axes[0].get_title()


def test_a_short_coarse_trial_runs_and_is_saved(tmp_path):
    trace = run_trial("walnut", "walnut-000", target="walnut_coarse", steps=2, material=NOMINAL, out=tmp_path / "t")
    assert trace.n_frames == 3 and trace.meta["target"] == "walnut_coarse"
    assert trace.meta["material"]["E"] == NOMINAL.E
    assert Trace.load(tmp_path / "t").n_frames == 3 and Trace.load(tmp_path / "t").effect == trace.effect
    assert trial_outcome(trace)["effect"] == trace.effect.status
    with pytest.raises(EvaluationError, match="at least 1 step"):
        run_trial("walnut", "walnut-000", steps=0)
