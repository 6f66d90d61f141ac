"""A simulated trial's rerun recording: what it logs, read back from the file."""

import numpy as np
import pytest

from toolphys import simulate
from toolphys.record import read_recording
from toolphys.record.trace import property_entity, record_trace
from toolphys.sim.properties import REGISTRY, variable_names


@pytest.fixture(scope="module")
def trace():
    # a hammer strike on the coarse walnut: contact starts within these steps
    return simulate("walnut", "walnut-013", steps=24, target="walnut_coarse", progress=False)


def test_every_registry_variable_is_in_the_trace_with_a_unit(trace):
    for name in variable_names(blade=False):
        assert name in trace.table.columns, name
        values = trace.table[name].to_numpy()
        assert np.all(np.isfinite(values)), name
    assert all(v.unit for v in REGISTRY)
    assert trace.table["simulation.contact_pairs"].max() > 0  # the hammer did touch the walnut


def test_contact_force_field_sums_to_the_contact_force(trace):
    table = trace.table
    k = int(np.argmax(table["simulation.contact_force"].to_numpy()))
    field = trace.vertex_field(k, "contact_force")
    total = [table[f"simulation.contact_force.{a}"][k] for a in "xyz"]
    assert np.allclose(field.sum(axis=0), total, rtol=1e-9, atol=1e-9)
    assert trace.vertex_field(k, "von_mises").shape == (len(trace.positions(k)),)


def test_recording_logs_the_scene_and_every_variable(trace, tmp_path):
    path = record_trace(trace, tmp_path / "trial.rrd")
    entities = read_recording(path)
    target = entities["/scene/target"]
    assert {"Mesh3D:vertex_positions", "Mesh3D:vertex_colors", "Mesh3D:triangle_indices"} <= target.components
    assert target.rows == trace.n_frames and "step" in target.timelines
    assert entities["/scene/tool"].rows == trace.n_frames + 1  # the static mesh, then its pose per frame
    assert "Arrows3D:vectors" in entities["/scene/contact_forces"].components
    for name in variable_names(blade=False):
        scalars = entities[property_entity(name)]
        assert "Scalars:scalars" in scalars.components and scalars.rows == trace.n_frames, name
    assert property_entity("simulation.energy.kinetic") == "/properties/simulation/energy/kinetic"


def test_trace_round_trips_with_its_fields(trace, tmp_path):
    from toolphys.sim import Trace

    loaded = Trace.load(trace.save(tmp_path / "trace"))
    assert loaded.table.equals(trace.table)
    assert loaded.effect == trace.effect
    for k in (0, trace.n_frames - 1):
        assert np.array_equal(loaded.positions(k), trace.positions(k))
        for name in trace.field_names:
            assert np.array_equal(loaded.vertex_field(k, name), trace.vertex_field(k, name))
