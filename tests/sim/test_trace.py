"""Trace: per-step table, surfaces per frame, save/load round trip, the effect, corrupt files."""

import json

import numpy as np
import pytest
from polars.testing import assert_frame_equal

from toolphys.errors import SimulationError
from toolphys.sim.effect import Effect, EffectRule
from toolphys.sim.scene import build_scene
from toolphys.sim.settings import SimSettings
from toolphys.sim.simulation import Simulation
from toolphys.sim.trace import Trace


@pytest.fixture
def trace(build):
    target = build.box_target()
    demo = build.straight_demo([0.0, 0.0, 0.035], [0.0, 0.0, -0.5])
    scene = build_scene(target, build.BoxTool(), demo, SimSettings(dt=2e-3, steps=4, start_time=0.0))
    return Simulation(scene).run()


def test_table_has_one_row_per_frame_and_the_promised_columns(trace):
    table = trace.table
    assert table.height == trace.n_frames == 5
    for column in ("time", "simulation.energy.kinetic", "simulation.energy.elastic", "simulation.energy.contact",
                   "simulation.contact_force.x", "simulation.contact_force.y", "simulation.contact_force.z",
                   "simulation.contact_force", "min_distance", "newton_iterations", "line_search_steps",
                   "wall_time"):
        assert column in table.columns
    assert np.allclose(np.diff(table["time"].to_numpy()), 2e-3)


def test_surfaces_are_compact_and_tool_follows_its_dof(trace):
    x = trace.positions(2)
    _, surface = trace.topology(2)
    v, f = trace.surface(2)
    assert np.allclose(v[f], x[surface])
    assert v.shape[0] == np.unique(surface).size
    tv, tf = trace.tool_surface(3)
    q = trace.tool_q(3)
    assert np.allclose(tv, trace.tool_rest @ q[3:].reshape(3, 3).T + q[:3])
    assert tf.shape[1] == 3


def test_save_load_round_trip_is_identical(trace, tmp_path):
    trace.events.append({"step": 2, "kind": "test", "broken": [1, 2]})
    trace.save(tmp_path / "t")
    back = Trace.load(tmp_path / "t")
    assert_frame_equal(back.table, trace.table)
    assert back.meta == trace.meta and back.events == trace.events
    for k in range(trace.n_frames):
        assert np.array_equal(back.positions(k), trace.positions(k))
        for a, b in zip(back.topology(k), trace.topology(k), strict=True):
            assert np.array_equal(a, b)
        assert np.array_equal(back.tool_q(k), trace.tool_q(k))
    assert np.array_equal(back.tool_faces, trace.tool_faces)


def test_topology_may_change_between_frames(tmp_path):
    trace = Trace({"name": "two topologies"})
    a = trace.add_topology(np.array([[0, 1, 2, 3]]), np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]]))
    b = trace.add_topology(np.array([[0, 1, 2, 3]]), np.array([[1, 2, 3], [4, 3, 2], [0, 1, 3], [0, 2, 1]]))
    trace.append({"step": 0}, np.zeros((4, 3)), a)
    trace.append({"step": 1}, np.ones((5, 3)), b)
    trace.save(tmp_path / "t")
    back = Trace.load(tmp_path / "t")
    assert back.positions(0).shape == (4, 3) and back.positions(1).shape == (5, 3)
    assert back.surface(1)[0].shape == (5, 3)
    with pytest.raises(SimulationError, match="frames 0..1"):
        back.positions(2)


def test_corrupt_trace_files_are_named(trace, tmp_path):
    folder = trace.save(tmp_path / "t")
    (folder / "meta.json").write_text("{not json")
    with pytest.raises(SimulationError, match="meta.json is not valid JSON"):
        Trace.load(folder)
    trace.save(folder)
    (folder / "frames.npz").write_bytes(b"garbage")
    with pytest.raises(SimulationError, match="frames.npz cannot be read"):
        Trace.load(folder)
    (folder / "frames.npz").unlink()
    with pytest.raises(SimulationError, match="has no frames.npz"):
        Trace.load(folder)


def _one_tet_trace(effect=None):
    trace = Trace({"task": "walnut"}, effect=effect)
    tets = np.array([[0, 1, 2, 3]])
    trace.append({"step": 0}, np.eye(4, 3), trace.add_topology(tets, np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])))
    return trace


def test_the_effect_round_trips_through_a_saved_trace(tmp_path):
    effect = Effect.judge([0.7, 0.2, 0.1], EffectRule(max_pieces=2), 0.04)
    back = Trace.load(_one_tet_trace(effect).save(tmp_path / "t"))
    assert isinstance(back.effect, Effect) and back.effect == effect
    assert (back.effect.status, back.effect.pieces, back.effect.rule.max_pieces) == ("smashed", 3, 2)
    assert "effect" not in back.meta
    assert Trace.load(_one_tet_trace().save(tmp_path / "none")).effect is None


def test_a_trace_holding_its_effect_in_meta_still_loads(tmp_path):
    # traces written before the effect had its own entry: meta["effect"], the dict simulate made
    folder = _one_tet_trace().save(tmp_path / "old")
    old = {"pieces": 1, "fractions": [1.0], "broken_fraction": 0.05, "status": "cracked",
           "rule": vars(EffectRule()).copy()}
    (folder / "meta.json").write_text(json.dumps({"meta": {"task": "walnut", "effect": old}, "events": []}))
    back = Trace.load(folder)
    assert back.effect == Effect((1.0,), 0.05, "cracked", EffectRule()) and back.meta == {"task": "walnut"}
    (folder / "meta.json").write_text(json.dumps({"meta": {"effect": {**old, "status": "sliced"}}, "events": []}))
    with pytest.raises(SimulationError, match="meta.json: effect: status 'sliced'"):
        Trace.load(folder)


def test_the_effect_is_an_effect_or_none():
    trace = _one_tet_trace()
    with pytest.raises(SimulationError, match="effect must be an Effect or None, got dict"):
        trace.effect = {"status": "cracked"}
