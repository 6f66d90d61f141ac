"""The rerun recording of a simulated trial (DESIGN §7).

Entities (task frame, metres; timelines ``step`` and ``time``):

* ``/scene/target`` — the target's surface every step, coloured by von Mises stress (blue 0 →
  red at the trial's peak) when the trace carries the ``von_mises`` vertex field and the
  target is still whole; once it has come apart (more than one fragment,
  `toolphys.record.fragments`), and for a trace without stress, each fragment in its own colour
  (`part_colors`, largest fragment first). The surface is logged whole each step, so fragments
  show as they separate.
* ``/scene/tool`` — the tool's surface every step.
* ``/scene/robot/<link>`` — in a co-simulated trial (the trace's ``arm.q.<joint>`` columns and
  ``meta["arm"]``), the robot's visual meshes posed at the arm's joint angles every step
  (`robot_motion`), in the task frame.
* ``/scene/contact_forces`` — contact force on each target vertex in contact, as arrows
  (``contact_force`` vertex field), scaled to 2 cm for the trial's largest force.
* ``/scene/contact_force`` — the resultant contact force (the field's sum, the table's
  ``simulation.contact_force``) as one arrow at the force-weighted mean of the contact
  vertices, scaled to 5 cm for the trial's peak, labelled with its magnitude (N).
* ``/effect/status`` — the effect's status at each step as a text document
  (`toolphys.record.fragments.status_over_time`: the task's rule on that frame's fragments),
  and at the last frame the simulator's judgement; ``/effect/log`` — a text log line whenever
  the status or the number of pieces changes.
* ``/scene/table`` — the table top (static).
* ``/properties/<level>/<name>`` — every registry variable in the table as a time series, the
  dots after the level turned into entity-path slashes (``simulation.energy.kinetic`` →
  ``/properties/simulation/energy/kinetic``); ``/solver/<column>`` — the solver's diagnostics
  (`SOLVER_COLUMNS`).

The blueprint puts the scene on the left above the status text and, on the right, one tab per level (``action``,
``simulation``, ``effect``) and one for the solver (the ``simulation`` tab open, `OPEN_TAB`):
in each tab one time-series view per unit (the registry's SI ``unit`` of each variable),
titled with the quantities it plots and that unit (``contact_force (N)``, ``stress (Pa)``,
``contact_area (m²)``), so that no plot mixes two units (`logged_series`, `trace_blueprint`).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from toolphys.record.fragments import (
    fragment_fractions,
    status_over_time,
    status_text,
    vertex_fragments,
)
from toolphys.record.robot_meshes import RobotMeshes
from toolphys.record.stream import open_recording, part_colors
from toolphys.sim.properties import REGISTRY

__all__ = ["record_trace", "robot_motion", "property_entity", "SOLVER_COLUMNS", "OPEN_TAB", "logged_series",
           "unit_text", "trace_blueprint"]

#: the solver's diagnostics among the columns of ``Trace.table`` (`toolphys.sim.simulation`) and
#: their SI units: Newton iterations and line-search steps per step, the closest distance of a
#: contact pair (m, inf when none is within the barrier's reach), the step's wall time (s) and
#: the barrier stiffness κ (J/m⁴)
SOLVER_COLUMNS = {"newton_iterations": "1", "line_search_steps": "1", "min_distance": "m",
                  "wall_time": "s", "kappa": "J/m^4"}

#: the tab of the blueprint open when the recording is opened
OPEN_TAB = "simulation"


def property_entity(name: str) -> str:
    """Entity path of a registry variable: ``/properties/<level>/<a>/<b>``."""
    level, _, rest = name.partition(".")
    return f"/properties/{level}/" + rest.replace(".", "/")


def logged_series(columns) -> list[tuple[str, str, str, str]]:
    """``(entity path, column, group, unit)`` of every time series `record_trace` logs for a
    table with these ``columns``: the registry's variables in registry order (group: their
    level), then the solver's diagnostics (group ``"solver"``, `SOLVER_COLUMNS`)."""
    columns = set(columns)
    series = [(property_entity(v.name), v.name, v.level, v.unit) for v in REGISTRY if v.name in columns]
    return series + [(f"/solver/{c}", c, "solver", unit) for c, unit in SOLVER_COLUMNS.items() if c in columns]


def unit_text(unit: str) -> str:
    """A unit as a title shows it, powers as superscripts: ``"m^2"`` → ``"m²"``."""
    return re.sub(r"\^(\d)", lambda m: "⁰¹²³⁴⁵⁶⁷⁸⁹"[int(m.group(1))], unit)


def _quantity(column: str) -> str:
    """The quantity a column belongs to: ``simulation.energy.kinetic`` → ``energy``."""
    parts = column.split(".")
    return parts[1] if len(parts) > 1 else column


def trace_blueprint(title: str, series) -> rrb.Blueprint:
    """The scene and, per group of `logged_series` ``series``, a tab holding one time-series
    view per unit, titled ``"<quantities> (<unit>)"`` and showing exactly that unit's series."""
    tabs = []
    for group in dict.fromkeys(g for _, _, g, _ in series):
        views = []
        for unit in dict.fromkeys(u for _, _, g, u in series if g == group):
            mine = [(path, column) for path, column, g, u in series if g == group and u == unit]
            quantities = " · ".join(dict.fromkeys(_quantity(column) for _, column in mine))
            views.append(rrb.TimeSeriesView(origin="/", contents=[path for path, _ in mine],
                                            name=f"{quantities} ({unit_text(unit)})"))
        tabs.append(rrb.Vertical(*views, name=group))
    names = [tab.name for tab in tabs]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin="/scene", name=title),
                rrb.TextDocumentView(origin="/effect/status", name="effect"),
                row_shares=[6, 1],
            ),
            rrb.Tabs(*tabs, active_tab=names.index(OPEN_TAB) if OPEN_TAB in names else None),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def _stress_colors(values: np.ndarray, peak: float) -> np.ndarray:
    import matplotlib

    cmap = matplotlib.colormaps["turbo"]
    return (cmap(np.clip(values / peak, 0.0, 1.0))[:, :3] * 255).astype(np.uint8)


def _fragment_colors(n_vertices: int, tets: np.ndarray, used: np.ndarray) -> np.ndarray:
    """Colour per used vertex by its fragment, the largest fragment (most vertices) first."""
    labels = vertex_fragments(n_vertices, tets)
    order = np.argsort(-np.bincount(labels[np.unique(tets)], minlength=labels.max() + 1), kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return part_colors(len(order))[rank[labels[used]]]


def _log_resultant(rec, points: np.ndarray, forces: np.ndarray, peak: float) -> None:
    """The resultant of ``forces`` (N) at their magnitude-weighted mean point, 5 cm at ``peak``."""
    total = forces.sum(axis=0)
    weight = np.linalg.norm(forces, axis=1)
    at = (weight @ points) / weight.sum()
    rec.log("/scene/contact_force", rr.Arrows3D(origins=[at], vectors=[total * (0.05 / max(peak, 1e-300))],
                                                colors=[[250, 200, 40]], labels=[f"{np.linalg.norm(total):.1f} N"]))


def _log_status(rec, trace, k: int, statuses, previous: str | None) -> str:
    """Log frame ``k``'s status document (and a log line when it changed); returns its line."""
    fractions = fragment_fractions(trace, k)
    table = trace.table
    broken = float(table["effect.broken_fraction"][k]) if "effect.broken_fraction" in table.columns else 0.0
    effect = trace.effect
    line = status_text(None if statuses is None else statuses[k], fractions, broken,
                       None if effect is None else effect.rule.kind)
    text = f"step {k}: {line}"
    if k == trace.n_frames - 1 and effect is not None:
        text += (f"\n\njudged by the simulator at the end of the trial: {effect.status}, {effect.pieces} "
                 f"piece{'s' if effect.pieces != 1 else ''}")
    rec.log("/effect/status", rr.TextDocument(text))
    if line != previous:
        rec.log("/effect/log", rr.TextLog(f"step {k}: {line}"))
    return line


def robot_motion(trace):
    """``(robot, q, origin)`` of a co-simulated trace: the `Robot` named in ``meta["arm"]`` (with
    its visual meshes), its joint angles per frame (frames, nq) from the ``arm.q.<joint>``
    columns in the model's joint order, and the task frame's origin in the robot's world (m);
    None for a trace without an arm."""
    arm = trace.meta.get("arm")
    if not arm or "task_origin" not in arm:
        return None
    from toolphys.assets import load_robot

    robot = load_robot(arm["robot"])
    columns = [f"arm.q.{name}" for name in robot.model.names[1:]]
    if not all(c in trace.table.columns for c in columns):
        return None
    q = np.column_stack([trace.table[c].to_numpy() for c in columns])
    return robot, q, np.asarray(arm["task_origin"], float)


def record_trace(trace, path) -> Path:
    """Write the recording of ``trace`` (a `toolphys.sim.Trace`) to ``path`` and return it."""
    meta = trace.meta
    title = f"{meta.get('task', 'trial')} · {meta.get('demo', '')}".strip(" ·")
    table = trace.table
    series = logged_series(table.columns)
    rec = open_recording(path, "toolphys-trial", trace_blueprint(title, series))
    rec.log("/scene", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("/scene/table", rr.Boxes3D(centers=[[0, 0, -0.001]], half_sizes=[[0.12, 0.12, 0.001]],
                                        colors=[[150, 130, 110]]), static=True)
    times = table["time"].to_numpy() if "time" in table.columns else np.arange(trace.n_frames) * 1e-3
    stress_peak = max((float(np.max(f)) for k in range(trace.n_frames)
                       if (f := trace.vertex_field(k, "von_mises")) is not None and len(f)), default=0.0)
    force_peak = max((float(np.max(np.linalg.norm(f, axis=1))) for k in range(trace.n_frames)
                      if (f := trace.vertex_field(k, "contact_force")) is not None and len(f)), default=0.0)
    if trace.tool_rest is not None:
        rec.log("/scene/tool", rr.Mesh3D(vertex_positions=trace.tool_rest, triangle_indices=trace.tool_faces,
                                         albedo_factor=[170, 170, 180, 255]), static=True)
    total_peak = max((float(np.linalg.norm(f.sum(axis=0))) for k in range(trace.n_frames)
                      if (f := trace.vertex_field(k, "contact_force")) is not None and len(f)), default=0.0)
    motion = robot_motion(trace)
    meshes = None
    if motion is not None:
        robot, arm_q, origin = motion
        meshes = RobotMeshes(robot, "/scene/robot", origin)
        meshes.log_static(rec)
    statuses = status_over_time(trace)
    line = None
    for k in range(trace.n_frames):
        rec.set_time("step", sequence=k)
        rec.set_time("time", duration=float(times[k]))
        x = trace.positions(k)
        tets, surface = trace.topology(k)
        used, faces = np.unique(surface, return_inverse=True)
        stress = trace.vertex_field(k, "von_mises")
        whole = len(fragment_fractions(trace, k)) == 1
        colors = (_stress_colors(stress[used], stress_peak) if stress is not None and stress_peak > 0 and whole
                  else _fragment_colors(len(x), tets, used))
        rec.log("/scene/target", rr.Mesh3D(vertex_positions=x[used], triangle_indices=faces.reshape(-1, 3),
                                           vertex_colors=colors))
        if trace.tool_rest is not None:
            rec.log("/scene/tool", rr.Mesh3D.from_fields(vertex_positions=trace.tool_surface(k)[0]))
        if meshes is not None:
            meshes.log_pose(rec, arm_q[k])
        force = trace.vertex_field(k, "contact_force")
        if force is not None and force_peak > 0:
            active = np.nonzero(np.linalg.norm(force, axis=1) > 1e-6 * force_peak)[0]
            rec.log("/scene/contact_forces", rr.Arrows3D(origins=x[active], vectors=force[active] * (0.02 / force_peak),
                                                         colors=[[230, 60, 40]]))
            if len(active):
                _log_resultant(rec, x[active], force[active], total_peak)
            else:
                rec.log("/scene/contact_force", rr.Clear(recursive=False))
        line = _log_status(rec, trace, k, statuses, line)
    steps = rr.TimeColumn("step", sequence=np.arange(trace.n_frames))
    time_column = rr.TimeColumn("time", duration=times)
    for entity, column, _, _ in series:
        rec.send_columns(entity, indexes=[steps, time_column],
                         columns=rr.Scalars.columns(scalars=table[column].to_numpy().astype(float)))
    rec.flush()
    return Path(path)
