"""The end-to-end pipeline at reduced size: every stage's output exists and loads; it resumes."""

import json
import math
from pathlib import Path

import pytest

from toolphys import GoalSpec, load_dataset
from toolphys.evaluate.pipeline import PipelineSettings, run_pipeline, task_with_target
from toolphys.plan.strategy import Strategy

SMALL = PipelineSettings(demos=2, steps=30, max_parts=2, rolls=(0.5 * math.pi,), samples=10, learn_time=2.0)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("pipeline")
    lines = []
    result = run_pipeline(out / "run", SMALL, executor="local", workers=2, recordings=out / "recordings",
                          progress=False, log=lines.append)
    return out, result, lines


def test_every_output_exists_and_loads(run):
    """At this size the outcome is fixed, and asserted: the first two demonstrations are fast
    strikes (3.2 and 4.0 m/s) that people saw smash the walnut, and the simulation agrees (30 steps
    on the coarse walnut), so no trial cracked it, there is no effect to learn and the pipeline
    plans for its default strike (2.5 m/s straight down, inside the label rule's cracking band);
    a UR5 delivers it with the hammer's face held by the handle, and the executed
    strike, the robot in the loop, is judged by the task's rule. Learning from cracked trials is tested on the shipped dataset
    (tests/evaluate/test_shipped_datasets.py)."""
    from toolphys.record import read_recording
    from toolphys.sim.trace import Trace

    out, result, lines = run
    files = result.files
    for key in ("dataset", "goal", "strategies", "summary", "best", "trial_trace"):
        assert files[key] and Path(files[key]).exists(), key
    frame = load_dataset(out / "run" / "dataset", lazy=False)
    assert frame.height == SMALL.demos and set(frame["status"]) == {"ok"}
    assert set(frame["effect"]) == set(frame["observed_effect"]) == {"smashed"}
    goal = GoalSpec.load(files["goal"])
    assert goal.to_dict() == result.goal.to_dict()
    assert goal.v_tool == pytest.approx([0.0, 0.0, -2.5])
    summary = json.loads((out / "run" / "summary.json").read_text())
    assert summary["trials"] == {"simulated": 2, "failed": 0, "total": 2, "skipped": 0}
    assert summary["goal_source"].startswith("default strike goal (2.5 m/s down): learning failed")
    assert result.prg is None
    # 2 parts (the handle band p3 and the face p6), one roll: p3 → p6 from both sides of the handle, p6 → p3
    assert summary["plans"]["searched"] == result.plans.height == 3
    valid = result.plans.filter(result.plans["status"] == "ok")
    # the face held by the handle (from one side or both: which local optimum IPOPT reaches on the
    # other side depends on its path, not on the physics)
    pairs = set(zip(valid["affordance"], valid["functional"], strict=True))
    assert pairs and pairs <= {("p3", "p6"), ("p3_back", "p6")}
    best = result.plans.row(0, named=True)
    strategy = Strategy.load(files["best"])
    assert (strategy.affordance, strategy.functional) == (best["affordance"], best["functional"])
    assert result.trial.status == "ok" and result.trial.success == (result.trial.effect == "cracked")
    trace = Trace.load(files["trial_trace"])
    assert trace.n_frames == SMALL.steps + 1 and trace.effect.status == result.trial.effect
    assert "arm.q.elbow_joint" in trace.table.columns  # executed with the robot in the loop
    assert read_recording(files["trial_recording"]) and read_recording(files["plan_recording"])
    assert len(lines) == 4
    assert lines[0].startswith("[1/4] simulated 2 of 2") and lines[-1].startswith("[4/4] executed")


def test_rerun_resumes_the_simulations(run):
    out, first, _ = run
    again = run_pipeline(out / "run", SMALL, executor="serial", recordings=out / "recordings", progress=False,
                         log=lambda line: None)
    assert again.summary["trials"]["skipped"] == 2 and again.summary["trials"]["simulated"] == 2
    assert again.goal.to_dict() == first.goal.to_dict()
    assert again.plans.drop("solve_time").equals(first.plans.drop("solve_time"))  # planning is deterministic


def test_task_copy_changes_the_target_and_drops_the_material_calibrated_for_the_other_mesh(tmp_path):
    from toolphys.assets import load_target
    from toolphys.assets.task import load_task
    from toolphys.evaluate.dataset import dataset_specs

    path = task_with_target("walnut", "walnut_coarse", tmp_path)
    copy, shipped = load_task(path), load_task("walnut")
    assert copy.target == "walnut_coarse" and copy.sim == shipped.sim and copy.name == shipped.name
    assert shipped.material is not None and copy.material is None
    assert shipped.on_target("walnut_coarse").material is None and shipped.on_target("walnut") is shipped
    coarse = load_target("walnut_coarse").material
    assert coarse.E != shipped.material.E  # each mesh has its own calibration
    spec = dataset_specs(path, seed=0)[0]
    assert (spec["material"]["E"], spec["material"]["fracture_stretch"]) == (coarse.E, coarse.fracture_stretch)
    same = load_task(task_with_target("walnut", "walnut", tmp_path / "same"))
    assert same.material == shipped.material
