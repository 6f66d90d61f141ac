"""Build a shipped target's files from its shape: ``mesh.npz`` and ``material.toml``.

`build_target` writes ``<out>/<name>/`` for a target of
`toolphys.assets.target_shapes.TARGET_SHAPES`: it designs the closed surface of the target's
shape (`toolphys.assets.target_shapes.target_surface`), tet-meshes it with TetGen under a
quality bound (`toolphys.assets.targets.tetrahedralize`: radius–edge ratio ≤ ``MAX_RADIUS_EDGE``,
dihedral angles ≥ ``MIN_DIHEDRAL``), searching the maximum tet volume that gives the wanted
vertex count (`mesh_to_count`), lays a carrot on its lower side (`rest_on_lower_side`), rests the
mesh on the table (`toolphys.assets.targets.place_on_table`) and saves it with the shape's
default material. Deterministic: the surfaces are seeded and TetGen is deterministic for a given
input, so building twice gives the same files on one machine.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

from toolphys.assets.target_shapes import (
    DEFAULT_MATERIALS,
    TARGET_SHAPES,
    WALNUT_SEED,
    target_surface,
)
from toolphys.assets.targets import place_on_table, save_target, tetrahedralize
from toolphys.assets.tet_quality import tet_quality
from toolphys.assets.types import Target
from toolphys.errors import AssetError

__all__ = ["build_target", "mesh_to_count", "rest_on_lower_side", "MAX_RADIUS_EDGE", "MIN_DIHEDRAL"]

MAX_RADIUS_EDGE = 1.5  # TetGen's bound on circumradius / shortest edge
MIN_DIHEDRAL = np.radians(12.0)  # rad

MATERIAL_COMMENT = (
    "Default material of this target, not yet calibrated against observed effects.\n"
    "`python -m toolphys.run calibrate` rewrites E and fracture_stretch (paper Sec. III-A, Fig. 4).\n"
    "Written by scripts/build_targets.py."
)


def rest_on_lower_side(vertices: np.ndarray) -> np.ndarray:
    """Rotate about y so the body lies on the lower hull edge (x–z projection) under its centroid.

    Take the edge ``(p, q)`` of the convex hull of the vertices' (x, z) whose outward normal
    points down and whose x-span holds the vertices' mean x, of slope
    ``α = arctan((q_z − p_z) / (q_x − p_x))``; the vertices are rotated about y by
    ``x' = x cos α + z sin α``, ``z' = z cos α − x sin α``, which makes that edge horizontal.
    Raises `AssetError` when no such edge exists.
    """
    xz = vertices[:, [0, 2]]
    hull = ConvexHull(xz)
    centroid_x = vertices[:, 0].mean()
    for simplex in hull.simplices:
        p, q = xz[simplex]
        outward = hull.equations[np.flatnonzero((hull.simplices == simplex).all(axis=1))[0], :2]
        if outward[1] < 0.0 and min(p[0], q[0]) <= centroid_x <= max(p[0], q[0]):
            slope = np.arctan((q[1] - p[1]) / (q[0] - p[0]))
            c, s = np.cos(-slope), np.sin(-slope)
            rotation = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
            return vertices @ rotation.T
    raise AssetError("rest_on_lower_side: no lower hull edge lies under the centroid")


def mesh_to_count(surface_vertices, surface_faces, n_vertices: int, tolerance: float = 0.01):
    """Tet-mesh the surface with the max tet volume that gives ``n_vertices`` ± ``tolerance``
    (relative).

    The max volume is bisected in log scale (its geometric mean) over [1e-12, 1e-5] m³, at most
    60 times, stopping at the first mesh within the tolerance. Returns ``((vertices, tets,
    surface), max_volume)`` of the mesh whose vertex count came closest.
    """
    lo, hi = 1e-12, 1e-5
    best = None
    for _ in range(60):
        max_volume = np.sqrt(lo * hi)
        mesh = tetrahedralize(
            surface_vertices,
            surface_faces,
            max_volume=max_volume,
            max_radius_edge=MAX_RADIUS_EDGE,
            min_dihedral=MIN_DIHEDRAL,
        )
        n = len(mesh[0])
        if best is None or abs(n - n_vertices) < abs(len(best[0][0]) - n_vertices):
            best = (mesh, max_volume)
        if abs(n - n_vertices) <= tolerance * n_vertices:
            break
        if n > n_vertices:
            lo = max_volume
        else:
            hi = max_volume
    return best


def build_target(name: str, out: Path) -> Path:
    """Build target ``name`` of `TARGET_SHAPES` into ``out/<name>/`` (mesh.npz, material.toml);
    returns the folder. Its ``meta`` records the shape, seed, extent (m), TetGen's switches and
    the mesh quality (`toolphys.assets.tet_quality.tet_quality`). Raises `AssetError` for an
    unknown name, listing the valid ones."""
    if name not in TARGET_SHAPES:
        raise AssetError(f"no target shape named '{name}'; valid: {sorted(TARGET_SHAPES)}")
    shape, n_vertices, n_surface = TARGET_SHAPES[name]
    surface_vertices, surface_faces = target_surface(shape, n_surface)
    material, source = DEFAULT_MATERIALS[shape]
    (vertices, tets, surface), max_volume = mesh_to_count(surface_vertices, surface_faces, n_vertices)
    if shape == "carrot":
        vertices = rest_on_lower_side(vertices)
    vertices = place_on_table(vertices)
    quality = tet_quality(vertices, tets)
    meta = {
        "shape": shape,
        "seed": WALNUT_SEED if shape == "walnut" else None,
        "extent_m": (vertices.max(axis=0) - vertices.min(axis=0)).tolist(),
        "mesher": "tetgen",
        "tetgen": {
            "max_volume_m3": max_volume,
            "max_radius_edge": MAX_RADIUS_EDGE,
            "min_dihedral_deg": float(np.degrees(MIN_DIHEDRAL)),
            "keep_surface": True,
        },
        "quality": quality.to_dict(),
        "built_by": "scripts/build_targets.py",
    }
    target = Target(name=name, vertices=vertices, tets=tets, surface=surface, material=material, meta=meta)
    return save_target(target, Path(out) / name, material_source=source, material_comment=MATERIAL_COMMENT)
