"""`toolphys.simulate` by task and demonstration names, and the ``simulate`` CLI job."""

import numpy as np

import toolphys
from toolphys.run.cli import main
from toolphys.sim.trace import Trace


def test_simulate_by_names_starts_lead_time_before_contact():
    demo = toolphys.load_demo("walnut-000")
    trace = toolphys.simulate("walnut", "walnut-000", steps=2, progress=False)
    assert trace.n_frames == 3
    assert trace.meta["task"] == "walnut" and trace.meta["demo"] == "walnut-000"
    lead = toolphys.load_task("walnut").sim["lead_time"]
    assert np.isclose(trace.table["time"][0], demo.meta["t_contact"] - lead)
    # the target starts at rest on the table, the tool at the demonstration's pose
    assert trace.table["simulation.energy.elastic"][0] < 1e-12
    assert trace.positions(0)[:, 2].min() > 0


def test_the_tasks_calibrated_material_applies_to_its_own_target_only():
    calibrated = toolphys.load_task("walnut").material
    own = toolphys.simulate("walnut", "walnut-000", steps=1, progress=False).meta["material"]
    assert (own["E"], own["fracture_stretch"]) == (calibrated.E, calibrated.fracture_stretch)
    coarse = toolphys.load_target("walnut_coarse").material
    other = toolphys.simulate("walnut", "walnut-000", steps=1, target="walnut_coarse", progress=False).meta["material"]
    assert (other["E"], other["fracture_stretch"]) == (coarse.E, coarse.fracture_stretch) != (calibrated.E,
                                                                                               calibrated.fracture_stretch)


def test_cli_simulate_writes_a_trace(tmp_path, capsys):
    out = tmp_path / "trial"
    code = main(["simulate", "--task", "walnut", "--demo", "walnut-000", "--steps", "2", "--dt", "0.002",
                 "--out", str(out), "--no-progress"])
    assert code == 0
    printed = capsys.readouterr().out
    assert "Newton iterations per step" in printed and str(out) in printed
    trace = Trace.load(out)
    assert trace.n_frames == 3
    assert trace.effect.status in trace.effect.rule.statuses and f"status {trace.effect.status}" in printed
    assert np.allclose(np.diff(trace.table["time"].to_numpy()), 0.002)
