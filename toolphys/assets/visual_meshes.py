"""Triangle meshes of a robot's visual geometry, each in its own geometry frame (m).

A pinocchio ``GeometryModel`` holds mesh files (COLLADA, STL, OBJ: read with trimesh, scaled by
``meshScale``) and primitives (coal's ``Box``, ``Cylinder``, ``Sphere``, ``Capsule``: tessellated
here, centred on the geometry frame, axis along its z as coal defines them). A mesh file that
cannot be read, or reads as no triangles, is an `AssetError` naming the geometry and the file:
a robot is never drawn with a link silently missing.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from toolphys.errors import AssetError

__all__ = ["VisualMesh", "visual_meshes"]

#: coal primitives drawn, by class name
PRIMITIVES = ("Box", "Cylinder", "Sphere", "Capsule")


class VisualMesh(NamedTuple):
    """One visual geometry: its index in the ``GeometryModel``, its name, vertices (k, 3) in the
    geometry frame (m) and faces (m, 3)."""

    index: int
    name: str
    vertices: np.ndarray
    faces: np.ndarray


def _primitive(geometry):
    import trimesh

    kind = type(geometry).__name__
    if kind == "Box":
        return trimesh.creation.box(extents=2.0 * np.asarray(geometry.halfSide, dtype=float))
    if kind == "Cylinder":
        return trimesh.creation.cylinder(radius=geometry.radius, height=2.0 * geometry.halfLength, sections=24)
    if kind == "Sphere":
        return trimesh.creation.icosphere(subdivisions=2, radius=geometry.radius)
    return trimesh.creation.capsule(height=2.0 * geometry.halfLength, radius=geometry.radius, count=[24, 12])


def _mesh_file(geom):
    import trimesh

    path = geom.meshPath
    try:
        loaded = trimesh.load(path, force="mesh")
    except Exception as error:  # trimesh raises many kinds for an unreadable file
        raise AssetError(f"visual geometry '{geom.name}': cannot read mesh file {path!r} ({error})") from error
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise AssetError(f"visual geometry '{geom.name}': mesh file {path!r} holds no triangles")
    loaded.vertices = np.asarray(loaded.vertices) * np.asarray(geom.meshScale, dtype=float)
    return loaded


def visual_meshes(visual_model) -> list[VisualMesh]:
    """Every geometry of ``visual_model`` (a pinocchio ``GeometryModel``, or None: no meshes) as a
    `VisualMesh`; `AssetError` for an unreadable mesh file or a geometry of another kind."""
    if visual_model is None:
        return []
    out = []
    for i, geom in enumerate(visual_model.geometryObjects):
        kind = type(geom.geometry).__name__
        if kind in PRIMITIVES:
            mesh = _primitive(geom.geometry)
        elif kind.startswith("BVHModel") or geom.meshPath:
            mesh = _mesh_file(geom)
        else:
            raise AssetError(f"visual geometry '{geom.name}' is a {kind}; drawable: mesh files and {', '.join(PRIMITIVES)}")
        out.append(VisualMesh(i, geom.name, np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces)))
    return out
