"""The registry of physical variables a simulated trial records (DESIGN §3, paper §III-A).

Every variable has a dotted lowercase name whose first word is its level (``action``,
``simulation``, ``effect``); the dots are the hierarchy IDSR deepens (``action.velocity`` →
``action.velocity.x|y|z``), and a parent always has a value of its own (a norm, a sum, a peak).
The simulator fills one column per variable in each step of ``Trace.table``;
:func:`trial_features` turns that per-step table into the per-trial row the dataset holds.

Per-trial features of a variable ``v`` (columns of the dataset):

* ``v`` — its *canonical* feature (``Variable.feature``), the one IDSR learns from;
* ``v:peak`` — the maximum over the steps (of the value; signed components keep their sign of
  largest magnitude), ``v:at_contact`` — the value at the first step with an active contact pair
  on the target (the first step when there is none), ``v:integral`` — ∫ v dt (trapezoid, s·unit).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from toolphys.errors import SimulationError

__all__ = [
    "Variable",
    "REGISTRY",
    "LEVELS",
    "FEATURES",
    "variable",
    "variable_names",
    "children",
    "trial_features",
    "feature_name",
    "column_unit",
    "dataset_units",
]

LEVELS = ("action", "simulation", "effect")
FEATURES = ("peak", "at_contact", "integral", "final")


@dataclass(frozen=True)
class Variable:
    """One physical variable: dotted ``name``, SI ``unit``, ``description``, canonical ``feature``.

    ``blade_only`` variables exist only for tools with a blade (knife cuts).
    """

    name: str
    unit: str
    description: str
    feature: str
    blade_only: bool = False

    @property
    def level(self) -> str:
        return self.name.split(".", 1)[0]

    @property
    def parent(self) -> str | None:
        """The dotted parent variable, ``None`` for a level's roots."""
        head = self.name.rpartition(".")[0]
        return head if "." in head else None


def _vector(name, unit, description, feature, components="xyz"):
    parent = Variable(name, unit, f"{description}: magnitude", feature)
    return [parent] + [
        Variable(f"{name}.{c}", unit, f"{description}: {c} component (task frame)", feature)
        for c in components
    ]


REGISTRY: tuple[Variable, ...] = tuple(
    # --- Action: what a robot controls (the tool's functional point, task frame) ----------------
    _vector("action.position", "m", "functional-part centre relative to the target centre", "at_contact")
    + _vector("action.velocity", "m/s", "functional-part centre velocity", "at_contact")
    + _vector("action.acceleration", "m/s^2", "functional-part centre acceleration", "at_contact")
    + _vector("action.angular_velocity", "rad/s", "tool angular velocity", "at_contact")
    + [
        Variable("action.orientation", "rad",
                 "angle between the functional part's outward normal and the tool velocity (d_tool)",
                 "at_contact"),
        Variable("action.orientation.tilt", "rad",
                 "angle between the functional part's outward normal and gravity (−z)", "at_contact"),
        Variable("action.orientation.blade", "rad",
                 "angle between the blade plane and the cut plane (the plane ⟂ the carrot axis)",
                 "at_contact", blade_only=True),
        Variable("action.effective_mass", "kg",
                 "effective mass behind the functional-part centre along its velocity (tool and hand, or the robot's chain)",
                 "at_contact"),
        Variable("action.momentum", "N s", "momentum delivered: effective mass × functional-part speed", "at_contact"),
        Variable("action.kinetic_energy", "J", "kinetic energy delivered: ½ effective mass × functional-part speed²",
                 "at_contact"),
        Variable("action.part_area", "m^2", "area of the striking part's surface patch", "at_contact"),
        Variable("action.edge_radius", "m", "radius of the blade's edge (half its thickness across the blade plane)",
                 "at_contact", blade_only=True),
    ]
    # --- Simulation: what only the simulator knows ------------------------------------------------
    + [
        Variable("simulation.energy", "J", "total energy of the target: kinetic + elastic + contact", "peak"),
        Variable("simulation.energy.kinetic", "J", "kinetic energy of the target ½ vᵀMv", "peak"),
        Variable("simulation.energy.elastic", "J", "Neo-Hookean strain energy of the target", "peak"),
        Variable("simulation.energy.contact", "J", "barrier (contact) potential κ·B(x)", "peak"),
    ]
    + _vector("simulation.contact_force", "N", "contact force of the tool on the target", "peak")
    + [
        Variable("simulation.contact_area", "m^2", "target surface area in active contact", "peak"),
        Variable("simulation.contact_pressure", "Pa", "mean contact pressure: |contact force| / contact area", "peak"),
        Variable("simulation.contact_pairs", "1", "active contact pairs on the target", "peak"),
        Variable("simulation.impulse", "N s", "accumulated contact impulse on the target |∫F dt|", "final"),
        Variable("simulation.stress", "Pa", "maximum von Mises stress over the target's tets", "peak"),
        Variable("simulation.stress.max", "Pa", "maximum von Mises stress over the tets", "peak"),
        Variable("simulation.stress.mean", "Pa", "volume-weighted mean von Mises stress", "peak"),
        Variable("simulation.strain", "1", "maximum principal Green strain over the tets", "peak"),
        Variable("simulation.broken_faces", "1", "interior faces broken so far", "final"),
    ]
    # --- Effect ------------------------------------------------------------------------------------
    + [
        Variable("effect.pieces", "1", "connected fragments of the target", "final"),
        Variable("effect.largest_fragment", "1", "rest-volume fraction of the largest fragment", "final"),
        Variable("effect.broken_fraction", "1", "share of the target's interior faces broken (the status rule's measure)",
                 "final"),
    ]
)

_BY_NAME = {v.name: v for v in REGISTRY}


def variable(name: str) -> Variable:
    """The registry entry ``name``; `SimulationError` listing the valid names otherwise."""
    try:
        return _BY_NAME[name]
    except KeyError:
        raise SimulationError(f"no variable '{name}' in the registry; valid: {', '.join(_BY_NAME)}") from None


def variable_names(level: str | None = None, *, blade: bool = True) -> list[str]:
    """Registry names, optionally of one level; ``blade=False`` leaves out blade-only variables."""
    return [v.name for v in REGISTRY if (level is None or v.level == level) and (blade or not v.blade_only)]


def children(name: str) -> list[str]:
    """Direct children of ``name`` in the dotted hierarchy."""
    depth = name.count(".") + 1
    return [v.name for v in REGISTRY if v.name.startswith(name + ".") and v.name.count(".") == depth]


def feature_name(name: str, feature: str) -> str:
    """Dataset column of a feature: the bare name for the canonical one, ``name:feature`` else."""
    if feature not in FEATURES:
        raise SimulationError(f"unknown feature '{feature}'; valid: {', '.join(FEATURES)}")
    return name if feature == variable(name).feature else f"{name}:{feature}"


def column_unit(column: str) -> str:
    """The SI unit string of a dataset column ``name`` or ``name:feature``: the variable's own,
    times ``s`` for ``:integral`` (∫ v dt); `SimulationError` for a name or feature not in the
    registry."""
    name, _, feature = column.partition(":")
    unit = variable(name).unit
    if feature and feature not in FEATURES:
        raise SimulationError(f"column '{column}': unknown feature '{feature}'; valid: {', '.join(FEATURES)}")
    if feature != "integral":
        return unit
    return "s" if unit == "1" else f"s {unit}"


def dataset_units(columns) -> dict[str, str]:
    """Column -> unit string (:func:`column_unit`) of every column naming a registry variable;
    the other columns (trial id, seed, status, labels) are left out. What IDSR takes as ``units``."""
    out = {}
    for column in columns:
        name, _, feature = column.partition(":")
        if name in _BY_NAME and (not feature or feature in FEATURES):
            out[column] = column_unit(column)
    return out


def _peak(values: np.ndarray) -> float:
    i = int(np.argmax(np.abs(values)))
    return float(values[i])


def trial_features(table, *, time_column: str = "time", contact_column: str = "simulation.contact_pairs") -> dict:
    """Per-trial features of every registry variable present in a per-step table.

    Parameters
    ----------
    table : polars DataFrame (``Trace.table``) with a ``time`` column (s) and registry columns.

    Returns
    -------
    dict mapping dataset column names to floats: for each variable ``v`` in the table, ``v``
    (canonical feature) and ``v:peak``, ``v:at_contact``, ``v:integral``, ``v:final`` for the others.
    """
    if time_column not in table.columns:
        raise SimulationError(f"per-step table has no '{time_column}' column; columns: {table.columns}")
    if table.height == 0:
        raise SimulationError("per-step table is empty: no step was simulated")
    t = table[time_column].to_numpy().astype(float)
    contact = np.nonzero(table[contact_column].to_numpy() > 0)[0] if contact_column in table.columns else []
    first = int(contact[0]) if len(contact) else 0
    out = {}
    for var in REGISTRY:
        if var.name not in table.columns:
            continue
        values = table[var.name].to_numpy().astype(float)
        features = {
            "peak": _peak(values),
            "at_contact": float(values[first]),
            "integral": float(np.trapezoid(values, t)) if len(t) > 1 else 0.0,
            "final": float(values[-1]),
        }
        for feature, value in features.items():
            out[feature_name(var.name, feature)] = value
    return out
