"""The trial explorer's computations (``notebooks/simulate.py``): a short trial of a task on a
chosen target and material, saved traces to reload, the variables over time, the outcome and the
rerun recording.

The outcome of a trace is its `toolphys.sim.effect.Effect`, judged by the simulator at the end of
the trial by the task's rule (``trace.effect``, as the dataset rows and executed strategies read
it): ``pieces`` (connected components), ``largest_fragment`` (volume fraction) and the ``effect``
label.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from toolphys.errors import EvaluationError

__all__ = [
    "CONTACT_FORCE",
    "TRACE_COLUMNS",
    "trial_task",
    "run_trial",
    "find_traces",
    "material_choices",
    "trial_outcome",
    "trace_figure",
    "frame_summary",
    "frame_figure",
]

#: the trace column of the contact force on the target (N)
CONTACT_FORCE = "simulation.contact_force"

#: trace table columns plotted by default, with their units
TRACE_COLUMNS = {
    CONTACT_FORCE: "N",
    "simulation.energy.kinetic": "J",
    "simulation.energy.elastic": "J",
    "simulation.energy.contact": "J",
    "action.velocity.z": "m/s",
    "min_distance": "m",
    "newton_iterations": "",
}

_TRACE_FILES = ("table.parquet", "frames.npz", "meta.json")


def trial_task(task, target: str | None = None):
    """The task (name, TOML path or ``Task``) with its target replaced by ``target`` when given
    (e.g. ``"walnut_coarse"`` for a trial that answers in seconds)."""
    from toolphys.assets import load_target
    from toolphys.assets.task import Task, load_task

    task = task if isinstance(task, Task) else load_task(task)
    if target is None:
        return task
    load_target(target)
    return dataclasses.replace(task, target=str(target))


def run_trial(task, demo, *, target: str | None = "walnut_coarse", steps: int = 30, material=None, out=None):
    """Simulate ``steps`` steps of a demonstration on the task's (or the given) target.

    Parameters
    ----------
    task : task name, TOML path or ``Task``.  demo : a `Demonstration`, its name or file.
    target : target replacing the task's (None keeps it).  steps : time steps simulated.
    material : target material override (``Material`` or a dict of its fields), None for the task's.
    out : folder to save the trace in, or None.

    Returns
    -------
    Trace
    """
    from toolphys.sim.simulation import simulate

    if steps < 1:
        raise EvaluationError(f"a trial needs at least 1 step, got {steps}")
    return simulate(trial_task(task, target), demo, steps=int(steps), material=material, progress=False, out=out)


def find_traces(root="runs") -> dict[str, Path]:
    """Saved trace folders under ``root`` (any depth): path relative to ``root`` -> folder.

    A trace folder holds ``table.parquet``, ``frames.npz`` and ``meta.json`` (`Trace.save`).
    """
    root = Path(root)
    if not root.is_dir():
        return {}
    folders = sorted(p.parent for p in root.rglob(_TRACE_FILES[0]) if all((p.parent / f).is_file() for f in _TRACE_FILES))
    return {str(folder.relative_to(root)): folder for folder in folders}


def material_choices() -> dict[str, object]:
    """The shipped targets' materials: ``"<target>: <material name>"`` -> `Material`."""
    from toolphys.assets import list_targets, load_material

    return {f"{name}: {m.name}": m for name in list_targets() for m in [load_material(name)]}


def trial_outcome(trace) -> dict:
    """What a trial did, from its trace.

    Returns
    -------
    dict
        ``pieces``, ``largest_fragment`` (volume fraction), ``broken_fraction`` (share of interior
        faces broken), the ``effect`` label and the ``rule`` kind (``crack`` or ``cut``), all of
        the trace's `Effect`; the ``steps`` simulated (the frames after the initial state), the simulated ``duration`` (s), the
        ``peak_contact_force`` (N) and the ``min_distance`` (m) over the trial (NaN when the trace
        lacks the column).
    """
    if trace.n_frames == 0:
        raise EvaluationError("the trace has no frame: nothing was simulated")
    effect = trace.effect
    if effect is None:
        raise EvaluationError("the trace has no effect: its trial was not judged by toolphys.simulate")
    time = trace.table["time"].to_numpy()
    return {
        "pieces": effect.pieces,
        "largest_fragment": effect.largest_fragment,
        "broken_fraction": effect.broken_fraction,
        "effect": effect.status,
        "rule": effect.rule.kind,
        "steps": int(trace.table.height) - 1,
        "duration": float(time[-1] - time[0]) if time.size else 0.0,
        "peak_contact_force": float(trace.table[CONTACT_FORCE].max()) if CONTACT_FORCE in trace.table.columns else float("nan"),
        "min_distance": float(trace.table["min_distance"].min()) if "min_distance" in trace.table.columns else float("nan"),
    }


def trace_figure(trace, columns=None):
    """The trace table's ``columns`` (default `TRACE_COLUMNS` present in it) against time, one
    panel each, as a matplotlib Figure."""
    from matplotlib.figure import Figure

    table = trace.table
    columns = [c for c in TRACE_COLUMNS if c in table.columns] if columns is None else list(columns)
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise EvaluationError(f"trace has no column(s) {missing}; columns: {table.columns}")
    if not columns:
        raise EvaluationError("no column to plot")
    t = table["time"].to_numpy()
    fig = Figure(figsize=(6.0, 1.7 * len(columns) + 0.6), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(columns), 1, sharex=True))
    for ax, name in zip(axes, columns, strict=True):
        ax.plot(t, table[name].to_numpy(), lw=1.5)
        unit = TRACE_COLUMNS.get(name, "")
        ax.set_ylabel(f"{name}\n({unit})" if unit else name, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t (s)")
    return fig


def frame_summary(trace, step: int) -> dict:
    """The trace table's row at frame ``step`` (negative counts from the end) as a dict."""
    n = trace.n_frames
    if not -n <= step < n:
        raise EvaluationError(f"frame {step} is outside the trace's {n} frames (valid: {-n} … {n - 1})")
    return trace.table.row(step % n, named=True)


def frame_figure(trace, step: int, *, view=(20.0, -60.0)):
    """The target's surface (and the tool's, when the trace has one) at frame ``step`` in 3-D,
    zoomed on the target; ``view`` is the camera's (elevation, azimuth) in degrees."""
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    row = frame_summary(trace, step)
    vertices, faces = trace.surface(step)
    fig = Figure(figsize=(4.5, 4.2), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(vertices[faces], facecolor="#b48c5a", edgecolor="#5a4630", linewidth=0.2))
    if trace.tool_rest is not None:
        tool_vertices, tool_faces = trace.tool_surface(step)
        ax.add_collection3d(Poly3DCollection(tool_vertices[tool_faces], facecolor="#7d8796", edgecolor="none", alpha=0.6))
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    middle, radius = 0.5 * (low + high), 0.9 * float(np.max(high - low))
    for setter, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), middle, strict=True):
        setter(m - radius, m + radius)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(*view)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"frame {step % trace.n_frames}: t = {row['time']:.4f} s", fontsize=9)
    return fig
