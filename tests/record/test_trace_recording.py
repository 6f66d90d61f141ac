"""A simulated trial's rerun recording: what it logs, read back from the file."""

import numpy as np
import pytest
import rerun.blueprint as rrb

from toolphys import simulate
from toolphys.record import read_recording
from toolphys.record.trace import (
    SOLVER_COLUMNS,
    logged_series,
    property_entity,
    record_trace,
    trace_blueprint,
    unit_text,
)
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


@pytest.fixture(scope="module")
def recording(trace, tmp_path_factory):
    return record_trace(trace, tmp_path_factory.mktemp("recording") / "trial.rrd")


def test_recording_logs_the_scene_and_every_variable(trace, recording):
    entities = read_recording(recording)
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


def _views(container):
    """Every view under a blueprint container, depth first."""
    for item in container.contents:
        if isinstance(item, rrb.Container):
            yield from _views(item)
        else:
            yield item


def test_each_time_series_view_holds_one_unit_and_every_series_is_in_the_view_of_its_unit(trace, recording):
    unit = {property_entity(v.name): v.unit for v in REGISTRY}
    unit |= {f"/solver/{column}": u for column, u in SOLVER_COLUMNS.items()}
    views = [v for v in _views(trace_blueprint("trial", logged_series(trace.table.columns)).root_container)
             if isinstance(v, rrb.TimeSeriesView)]
    for view in views:
        units = {unit[path] for path in view.contents}
        assert len(units) == 1, (view.name, units)
        assert view.name.endswith(f"({unit_text(units.pop())})"), view.name
    series = [path for path, e in read_recording(recording).items() if "Scalars:scalars" in e.components]
    assert {"/properties/simulation/stress", "/properties/simulation/contact_area"} <= set(series)
    for path in series:
        holding = [view.name for view in views if path in view.contents]
        assert len(holding) == 1, (path, holding)
        assert holding[0].endswith(f"({unit_text(unit[path])})"), (path, holding)
    assert unit_text("m^2") == "m²" and unit_text("J/m^4") == "J/m⁴" and unit_text("N s") == "N s"
