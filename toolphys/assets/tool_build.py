"""Build a shipped tool's files from its shape: ``mesh.obj``, ``parts.json`` and ``tool.toml``.

`build_tool` writes ``<out>/<name>/`` for a tool of `toolphys.assets.tool_shapes.TOOL_SHAPES`:

1. the solid is built and triangulated (`toolphys.assets.solid_modelling`); if the shape has
   seams (``min_edge > 0``), edges shorter than ``min_edge`` (m) are collapsed and coplanar
   edges flipped;
2. the mesh is moved into the tool frame (`tool_frame`: the build frame itself, or the centre of
   mass at the origin, or also the principal axes of inertia as the axes) and written as
   ``mesh.obj`` (m);
3. the mesh as `toolphys.assets.mesh_io.load_mesh` reads it back is segmented into parts
   (`toolphys.assets.tool_parts.compute_parts`, the shape's features kept whole), cached in
   ``parts.json``;
4. ``tool.toml`` names the material and its density (kg/m³, ``TOOL_DENSITIES``), the part a
   person grasps (`grasp_part`) and strikes with (the one nearest the strike point), the handle's
   parts (the bands short of ``handle_end``) and the blade; its ``[part_labels]`` table gives
   each segmented part's label (index name → label, `toolphys.assets.part_names.name_parts`
   from the shape's ``part_spots``).

Deterministic: building twice gives byte-identical files on one machine.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import trimesh

from toolphys.assets.mesh_io import load_mesh, write_obj
from toolphys.assets.part_names import PartSpot, label_parts, name_parts
from toolphys.assets.solid_modelling import (
    collapse_short_edges,
    flip_coplanar_edges,
    trimesh_from_manifold,
)
from toolphys.assets.tool_parts import compute_parts, is_band, part_at_point, save_parts
from toolphys.assets.tool_shapes import TOOL_SHAPES, ToolShape
from toolphys.assets.tools import TOOL_DENSITIES
from toolphys.assets.types import Part
from toolphys.errors import AssetError

__all__ = ["build_tool", "grasp_part", "tool_frame"]


def tool_frame(mesh: trimesh.Trimesh, origin: str) -> np.ndarray:
    """4×4 transform tool ← build frame for ``origin`` (see `ToolShape`).

    ``"grip"``: the identity. ``"com"``: the translation by −c, c the centre of mass (m).
    ``"principal"``: ``x ↦ A (x − c)`` with the rows of A the eigenvectors of the inertia tensor
    about c, smallest moment (longest extent) first, each signed so that the farther extreme of
    the vertices along it is on its + side, and the third flipped if needed so that det A = +1.
    """
    T = np.eye(4)
    if origin == "grip":
        return T
    com = mesh.center_mass
    T[:3, 3] = -com
    if origin == "principal":
        _, vectors = np.linalg.eigh(mesh.moment_inertia)
        axes = vectors.T.copy()
        centred = mesh.vertices - com
        for k in range(3):
            proj = centred @ axes[k]
            if proj.max() < -proj.min():
                axes[k] = -axes[k]
        if np.linalg.det(axes) < 0:
            axes[2] = -axes[2]
        T[:3, :3] = axes
        T[:3, 3] = -axes @ com
    return T


def grasp_part(mesh: trimesh.Trimesh, parts: tuple[Part, ...], grasp_point, palm_side=None) -> Part:
    """The part a person holds: the one nearest to ``grasp_point`` (m, tool frame).

    With ``palm_side`` (a tool-frame direction, see `ToolShape`), only the parts whose unit
    normal ``n`` satisfies ``n · s > cos 45°`` (``s`` the normalised palm side) are candidates;
    the nearest by surface distance wins, ties to the lower part index. Raises `AssetError` when
    no part faces the palm side.
    """
    if palm_side is None:
        return part_at_point(mesh, parts, grasp_point)
    side = np.asarray(palm_side, float) / np.linalg.norm(palm_side)
    facing = [p for p in parts if p.normal @ side > np.cos(np.pi / 4)]
    if not facing:
        raise AssetError(f"no part's normal is within 45° of palm_side {side.tolist()}; "
                         f"part normals: {[np.round(p.normal, 3).tolist() for p in parts]}")
    point = np.asarray(grasp_point, float)

    def distance(part):
        sub = mesh.submesh([part.faces], append=True)
        return float(trimesh.proximity.closest_point(sub, point[None])[1][0])

    return min(facing, key=lambda p: (distance(p), p.index))


def _spots_in_tool_frame(spots: tuple[PartSpot, ...], T: np.ndarray) -> tuple[PartSpot, ...]:
    """The spots moved with the mesh by ``T`` (tool ← build frame): points and facings."""
    return tuple(
        PartSpot(s.label, tuple(T[:3, :3] @ np.asarray(s.point) + T[:3, 3]),
                 None if s.facing is None else tuple(T[:3, :3] @ np.asarray(s.facing)))
        for s in spots
    )


def _tool_toml(shape: ToolShape, density: float, grasp: str, strike: str, handle: list[str],
               grasp_point, strike_point, labels: dict[str, str]) -> str:
    """The text of ``tool.toml`` (the fields `toolphys.assets.tools.load_tool` reads)."""
    def vec(v):
        return "[" + ", ".join(f"{float(c):.6g}" for c in v) + "]"

    lines = [
        f'name = "{shape.name}"',
        f'description = "{shape.description}"',
        'mesh = "mesh.obj"',
        'parts = "parts.json"',
        f'material = "{shape.material}"',
        f"density = {density:.6g}  # kg/m^3",
        f'human_grasp = "{grasp}"',
        *([f"handle = {json.dumps(handle)}  # the parts of the handle, where a person may hold it"] if handle else []),
        f'human_strike = "{strike}"',
        f"grasp_point = {vec(grasp_point)}  # m, tool frame",
        f"strike_point = {vec(strike_point)}  # m, tool frame",
        f"blade = {'true' if shape.blade else 'false'}",
    ]
    if shape.blade_normal is not None:
        lines.append(f"blade_normal = {vec(shape.blade_normal)}")
    if labels:
        lines += ["", "[part_labels]  # each part's label, from its place on the tool; the index name stays valid",
                  *(f'{name} = "{label}"' for name, label in labels.items())]
    return "\n".join(lines) + "\n"


def build_tool(name: str, out: Path) -> Path:
    """Build tool ``name`` of `TOOL_SHAPES` into ``out/<name>/`` (mesh.obj, parts.json,
    tool.toml); returns the folder. Raises `AssetError` for an unknown name, listing the valid ones."""
    if name not in TOOL_SHAPES:
        raise AssetError(f"no tool shape named '{name}'; valid: {sorted(TOOL_SHAPES)}")
    shape, make = TOOL_SHAPES[name]
    mesh = trimesh_from_manifold(make())
    if shape.min_edge > 0:
        v, f = collapse_short_edges(np.asarray(mesh.vertices), np.asarray(mesh.faces), shape.min_edge)
        mesh = trimesh.Trimesh(v, flip_coplanar_edges(v, f), process=False)
    T = tool_frame(mesh, shape.origin)
    mesh.apply_transform(T)
    grasp_point = T[:3, :3] @ np.asarray(shape.grasp_point) + T[:3, 3]
    strike_point = T[:3, :3] @ np.asarray(shape.strike_point) + T[:3, 3]
    folder = Path(out) / name
    folder.mkdir(parents=True, exist_ok=True)
    write_obj(mesh, folder / "mesh.obj")
    mesh = load_mesh(folder / "mesh.obj")
    fixed = shape.features(mesh) if shape.features else None
    parts = compute_parts(mesh, n_parts=shape.n_parts, fixed=fixed)
    save_parts(folder / "parts.json", mesh, parts)
    segmented = tuple(p for p in parts if p.name not in (fixed or {}))
    labels = name_parts(mesh, segmented, _spots_in_tool_frame(shape.part_spots, T),
                        f"tool shape '{name}'") if shape.part_spots else {}
    label_parts(parts, labels, f"tool shape '{name}'")  # refuses a label that is a feature's name
    grasp = grasp_part(mesh, parts, grasp_point, shape.palm_side).name
    strike = part_at_point(mesh, parts, strike_point).name
    handle = [] if shape.handle_end is None else \
        [p.name for p in parts if is_band(mesh, p) and p.center[0] < shape.handle_end]
    density = TOOL_DENSITIES[shape.material]
    (folder / "tool.toml").write_text(_tool_toml(shape, density, grasp, strike, handle, grasp_point, strike_point,
                                                     labels))
    return folder
