"""Names a person can read for a shipped tool's parts: ``handle``, ``face``, ``blade_left``, …

The segmentation (`toolphys.assets.tool_parts`) names the parts by index, ``p0 … pN`` (and a
declared feature by its own name, ``edge``, ``tip``); those *index names* stay the parts' stored
names (``Part.name``: ``parts.json``, ``tool.toml``'s ``human_grasp``, strategies, results). A
shipped tool's segmented parts also carry a *label* (``Part.label``), the name of the place on
the tool they cover; either name finds the part (`toolphys.assets.types.Tool.part`), and so do
``<name>_back`` and ``<label>_back`` for a band's other side (`tool_parts.back_side`).

The rule, per shape (`toolphys.assets.tool_shapes.ToolShape.part_spots`): every label is tied to
a `PartSpot`, a point on the surface (m) and the direction the surface faces there (None for a
band, which faces every way), moved into the tool frame with the mesh. A part may take a spot's
label when its normal is within 60° of the spot's facing, ``n · f > cos 60°``; the labels go to
the parts by the one-to-one assignment that minimises the summed distances from each spot to
the surface of the part it labels (`scipy.optimize.linear_sum_assignment`), so the names follow
the geometry and not the order k-means happened to number the parts in. Deterministic: same mesh and parts, same
labels. A user's mesh has no spots: its parts keep ``p0 … pN`` only.

Direction words in labels are those of the tool frame: ``front`` +x (away from the grip),
``rear`` −x (``back`` would read as a band's other side), ``left`` +y, ``right`` −y, ``top``
+z, ``bottom`` −z.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

import numpy as np
import trimesh
from scipy.optimize import linear_sum_assignment

from toolphys.assets.types import Part
from toolphys.errors import AssetError

__all__ = ["PartSpot", "FACING_COS", "LABEL_PATTERN", "name_parts", "label_parts"]

#: a part may take a spot's label when ``normal · facing`` exceeds this (cos 60°)
FACING_COS = 0.5

#: what a label looks like: lowercase words joined by ``_``, not an index name (``p3``), not
#: ending in ``_back`` (the suffix of a band's other side)
LABEL_PATTERN = re.compile(r"(?!p\d+$)(?!.*_back$)[a-z][a-z0-9]*(_[a-z0-9]+)*")

_UNFIT = 1e3  # m: the cost of a pairing whose part does not face the spot's way


@dataclass(frozen=True)
class PartSpot:
    """Where on a tool the part labelled ``label`` is.

    point : (3,) point (m) on or near the surface of that part: in the shape's build frame in
    `ToolShape.part_spots`, in the tool frame (the mesh's) for `name_parts`.
    facing : (3,) direction the surface faces there (any length), or None (a band: a handle
    segment all round).
    """

    label: str
    point: tuple[float, float, float]
    facing: tuple[float, float, float] | None = None


def _fits(part: Part, spot: PartSpot) -> bool:
    if spot.facing is None:
        return True
    facing = np.asarray(spot.facing, float)
    return bool(part.normal @ facing > FACING_COS * np.linalg.norm(facing))


def name_parts(mesh: trimesh.Trimesh, parts: tuple[Part, ...], spots: tuple[PartSpot, ...],
               where: str) -> dict[str, str]:
    """Label of each part of ``parts`` (index name → label) by the rule of the module docstring.

    Raises `AssetError` (``where`` names the tool) when there are not as many spots as parts,
    when a label is not a valid one (`LABEL_PATTERN`) or repeats, or when the best assignment
    has to give a part a spot it does not face."""
    labels = [s.label for s in spots]
    if len(spots) != len(parts):
        raise AssetError(f"{where}: {len(spots)} part spots {labels} for {len(parts)} parts "
                         f"{[p.name for p in parts]}; give every part one spot")
    bad = [label for label in labels if not LABEL_PATTERN.fullmatch(label)]
    if bad or len(set(labels)) < len(labels):
        raise AssetError(f"{where}: part labels must be distinct lowercase words joined by '_', "
                         f"neither 'p<k>' nor ending in '_back'; got {labels}")
    cost = np.empty((len(spots), len(parts)))
    points = np.array([s.point for s in spots], float)
    for j, part in enumerate(parts):
        sub = mesh.submesh([part.faces], append=True)
        distance = trimesh.proximity.closest_point(sub, points)[1]
        for i, spot in enumerate(spots):
            cost[i, j] = distance[i] if _fits(part, spot) else _UNFIT + distance[i]
    rows, cols = linear_sum_assignment(cost)
    unfit = [spots[i].label for i, j in zip(rows, cols, strict=True) if cost[i, j] >= _UNFIT]
    if unfit:
        raise AssetError(f"{where}: no one-to-one labelling lets every part face its spot; "
                         f"unmatched: {unfit}")
    by_part = sorted(zip(cols, rows, strict=True))
    return {parts[j].name: spots[i].label for j, i in by_part}


def label_parts(parts: tuple[Part, ...], labels: dict[str, str], where: str) -> tuple[Part, ...]:
    """``parts`` with the labels of ``labels`` (index name → label; parts it lacks keep their name).

    Raises `AssetError` (``where`` names the file) when ``labels`` names a part there is not,
    when a label is not a valid one (`LABEL_PATTERN`), or when a label repeats another part's
    name or label."""
    names = [p.name for p in parts]
    unknown = sorted(set(labels) - set(names))
    if unknown:
        raise AssetError(f"{where}: part labels for parts {unknown} there are not; parts: {names}")
    bad = sorted(label for label in map(str, labels.values()) if not LABEL_PATTERN.fullmatch(label))
    if bad:
        raise AssetError(f"{where}: part labels {bad} are not lowercase words joined by '_' "
                         "(neither 'p<k>' nor ending in '_back')")
    labelled = tuple(replace(p, label=str(labels.get(p.name, p.name))) for p in parts)
    every = names + [p.label for p in labelled if p.label != p.name]
    clashes = sorted({n for n in every if every.count(n) > 1})
    if clashes:
        raise AssetError(f"{where}: part names {clashes} name more than one part")
    return labelled
