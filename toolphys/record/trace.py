"""The rerun recording of a simulated trial (DESIGN §7).

Entities (task frame, metres; timelines ``step`` and ``time``):

* ``/scene/target`` — the target's surface every step, coloured by von Mises stress (blue 0 →
  red at the trial's peak) when the trace carries the ``von_mises`` vertex field, else by
  fragment; the surface is logged whole each step, so fragments show as they separate.
* ``/scene/tool`` — the tool's surface every step.
* ``/scene/contact_forces`` — contact force on each target vertex in contact, as arrows
  (``contact_force`` vertex field), scaled to 2 cm for the trial's largest force.
* ``/scene/table`` — the table top (static).
* ``/properties/<level>/<name>`` — every registry variable in the table as a time series, the
  dots after the level turned into entity-path slashes (``simulation.energy.kinetic`` →
  ``/properties/simulation/energy/kinetic``); ``/solver/<column>`` — the solver's diagnostics.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from toolphys.record.stream import open_recording, part_colors
from toolphys.sim.properties import REGISTRY

__all__ = ["record_trace", "property_entity"]

SOLVER_COLUMNS = ("newton_iterations", "line_search_steps", "min_distance", "wall_time", "kappa")


def property_entity(name: str) -> str:
    """Entity path of a registry variable: ``/properties/<level>/<a>/<b>``."""
    level, _, rest = name.partition(".")
    return f"/properties/{level}/" + rest.replace(".", "/")


def _blueprint(title: str):
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="/scene", name=title),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/properties/action", name="action"),
                rrb.TimeSeriesView(origin="/properties/simulation", name="simulation"),
                rrb.TimeSeriesView(origin="/properties/effect", name="effect"),
                rrb.TimeSeriesView(origin="/solver", name="solver"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def _stress_colors(values: np.ndarray, peak: float) -> np.ndarray:
    import matplotlib

    cmap = matplotlib.colormaps["turbo"]
    return (cmap(np.clip(values / peak, 0.0, 1.0))[:, :3] * 255).astype(np.uint8)


def _fragment_colors(n_vertices: int, tets: np.ndarray, used: np.ndarray) -> np.ndarray:
    """Colour per used vertex by the connected component of the tets (through shared vertices)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    rows = np.repeat(tets, 4, axis=1).ravel()
    cols = np.tile(tets, (1, 4)).ravel()
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_vertices, n_vertices))
    _, labels = connected_components(graph, directed=False)
    palette = part_colors(int(labels.max()) + 1)
    return palette[labels[used]]


def record_trace(trace, path) -> Path:
    """Write the recording of ``trace`` (a `toolphys.sim.Trace`) to ``path`` and return it."""
    meta = trace.meta
    title = f"{meta.get('task', 'trial')} · {meta.get('demo', '')}".strip(" ·")
    rec = open_recording(path, "toolphys-trial", _blueprint(title))
    rec.log("/scene", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("/scene/table", rr.Boxes3D(centers=[[0, 0, -0.001]], half_sizes=[[0.12, 0.12, 0.001]],
                                        colors=[[150, 130, 110]]), static=True)
    table = trace.table
    times = table["time"].to_numpy() if "time" in table.columns else np.arange(trace.n_frames) * 1e-3
    stress_peak = max((float(np.max(f)) for k in range(trace.n_frames)
                       if (f := trace.vertex_field(k, "von_mises")) is not None and len(f)), default=0.0)
    force_peak = max((float(np.max(np.linalg.norm(f, axis=1))) for k in range(trace.n_frames)
                      if (f := trace.vertex_field(k, "contact_force")) is not None and len(f)), default=0.0)
    if trace.tool_rest is not None:
        rec.log("/scene/tool", rr.Mesh3D(vertex_positions=trace.tool_rest, triangle_indices=trace.tool_faces,
                                         albedo_factor=[170, 170, 180, 255]), static=True)
    for k in range(trace.n_frames):
        rec.set_time("step", sequence=k)
        rec.set_time("time", duration=float(times[k]))
        x = trace.positions(k)
        tets, surface = trace.topology(k)
        used, faces = np.unique(surface, return_inverse=True)
        stress = trace.vertex_field(k, "von_mises")
        colors = (_stress_colors(stress[used], stress_peak) if stress is not None and stress_peak > 0
                  else _fragment_colors(len(x), tets, used))
        rec.log("/scene/target", rr.Mesh3D(vertex_positions=x[used], triangle_indices=faces.reshape(-1, 3),
                                           vertex_colors=colors))
        if trace.tool_rest is not None:
            rec.log("/scene/tool", rr.Mesh3D.from_fields(vertex_positions=trace.tool_surface(k)[0]))
        force = trace.vertex_field(k, "contact_force")
        if force is not None and force_peak > 0:
            active = np.nonzero(np.linalg.norm(force, axis=1) > 1e-6 * force_peak)[0]
            rec.log("/scene/contact_forces", rr.Arrows3D(origins=x[active], vectors=force[active] * (0.02 / force_peak),
                                                         colors=[[230, 60, 40]]))
    steps = rr.TimeColumn("step", sequence=np.arange(trace.n_frames))
    time_column = rr.TimeColumn("time", duration=times)
    for var in REGISTRY:
        if var.name in table.columns:
            rec.send_columns(property_entity(var.name), indexes=[steps, time_column],
                             columns=rr.Scalars.columns(scalars=table[var.name].to_numpy().astype(float)))
    for column in SOLVER_COLUMNS:
        if column in table.columns:
            rec.send_columns(f"/solver/{column}", indexes=[steps, time_column],
                             columns=rr.Scalars.columns(scalars=table[column].to_numpy().astype(float)))
    rec.flush()
    return Path(path)
