"""Bad input and faults: each gives a SimulationError (or ConfigError/AssetError) saying which."""

import dataclasses

import numpy as np
import pytest

from toolphys.assets.task import load_task
from toolphys.errors import AssetError, ConfigError, SimulationError
from toolphys.sim.scene import build_scene
from toolphys.sim.settings import SimSettings
from toolphys.sim.simulation import Simulation
from toolphys.sim.trace import Trace


def test_target_below_the_table(build):
    target = build.box_target(origin=(-0.01, -0.01, -0.001))
    with pytest.raises(SimulationError, match="below the table"):
        build_scene(target, None, None, SimSettings())


def test_tool_intersecting_the_target_at_start(build):
    target = build.box_target()
    tool = build.BoxTool()
    demo = build.straight_demo([0.0, 0.0, 0.02], [0.0, 0.0, -1.0])  # tool centre inside the box top
    scene = build_scene(target, tool, demo, SimSettings(start_time=0.0))
    with pytest.raises(SimulationError, match="intersect at the start"):
        Simulation(scene)


def test_tool_below_the_table_at_start(build):
    target = build.box_target()
    demo = build.straight_demo([0.1, 0.0, 0.005], [0.0, 0.0, -1.0])  # 2 cm tall box centred at 5 mm
    scene = build_scene(target, build.BoxTool(), demo, SimSettings(start_time=0.0))
    with pytest.raises(SimulationError, match="below the table"):
        Simulation(scene)


def test_newton_cap_names_step_keeps_and_saves_trace(build, tmp_path):
    target = build.box_target(origin=(-0.01, -0.01, 0.002))
    settings = SimSettings(dt=5e-3, steps=40, dhat=1e-3, newton_max_iterations=2, newton_tolerance=1e-9)
    sim = Simulation(build_scene(target, None, None, settings))
    with pytest.raises(SimulationError, match=r"step \d+ .*Newton did not converge in 2 iterations") as info:
        sim.run(out=tmp_path / "failed")
    trace = info.value.trace
    assert trace is sim.trace  # the declared field, given where the error is raised
    failed_step = int(str(info.value).split()[1])
    assert trace.n_frames == failed_step  # frames 0 … failed_step − 1 are kept
    saved = Trace.load(tmp_path / "failed")
    assert saved.n_frames == trace.n_frames
    assert "Newton did not converge" in saved.meta["error"]


def test_non_finite_state_names_the_quantity(build):
    target = build.box_target()
    scene = build_scene(target, None, None, SimSettings(steps=3))
    scene.v0[0, 0] = np.nan
    with pytest.raises(SimulationError, match=r"step 1 .*not finite"):
        Simulation(scene).run()


def test_bad_settings_and_task(tmp_path):
    with pytest.raises(ConfigError, match="unknown sim settings.*'bogus'"):
        SimSettings.from_dict({"bogus": 1})
    with pytest.raises(ConfigError, match="'dt' must be a finite number > 0"):
        SimSettings(dt=-1.0)
    with pytest.raises(ConfigError, match="barrier_stiffness"):
        SimSettings(barrier_stiffness="big")
    with pytest.raises(AssetError, match="unknown task 'nope'.*walnut"):
        load_task("nope")
    bad = tmp_path / "bad.toml"
    bad.write_text("[task]\nname = 'x'\n")
    with pytest.raises(AssetError, match=r"missing \['target', 'tool'\]"):
        load_task(bad)
    bad.write_text("[task]\nname='x'\ntarget='walnut'\ntool='hammer'\n[material]\nE=-1\nnu=0.3\nrho=1\nfracture_stretch=1.1\n")
    with pytest.raises(AssetError, match="E must be > 0"):
        load_task(bad)


def test_bad_material_override(build):
    target = build.box_target()
    with pytest.raises(SimulationError, match="nu must be in"):
        build_scene(target, None, None, SimSettings(), material={"nu": 0.5})
    with pytest.raises(SimulationError, match="unknown fields"):
        build_scene(target, None, None, SimSettings(), material={"young": 1.0})
    changed = build_scene(target, None, None, SimSettings(), material={"E": 2e6})
    assert changed.target.material == dataclasses.replace(target.material, E=2e6)
