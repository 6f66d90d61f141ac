"""Constructive solid modelling of tools: manifold3d solids, lofts, sweeps, unions, mesh clean-ups.

Lengths are in metres. A *solid* is a ``manifold3d.Manifold``, a closed oriented 2-manifold on
which booleans are exact and robust; a *mesh* is an indexed triangle surface (``vertices`` (n, 3)
float64, ``faces`` (m, 3) int, outward: counter-clockwise seen from outside), or a
``trimesh.Trimesh`` holding one. `manifold_from_mesh` and `trimesh_from_manifold` convert between
the two.

Solids are built from cross-sections: `loft` skins a sequence of closed sections, `bar_x` lofts
superelliptic sections (`superellipse`) along +x, `revolved_z` turns an (r, z) profile about +z,
and `solid_union` merges any number of solids at once. Unions leave needle triangles along their
seams; `collapse_short_edges` removes them and `flip_coplanar_edges` then re-triangulates flat
regions towards better-shaped triangles without moving the surface. Everything is deterministic:
the same calls give bit-identical meshes on one machine.
"""

from __future__ import annotations

from collections.abc import Callable

import manifold3d as mf
import numpy as np
import trimesh

from toolphys.errors import AssetError

__all__ = [
    "manifold_from_mesh",
    "trimesh_from_manifold",
    "collapse_short_edges",
    "flip_coplanar_edges",
    "loft",
    "superellipse",
    "bar_x",
    "revolved_z",
    "solid_union",
]

#: a half width or centre height (m) along a bar: a constant, or a function of u ∈ [0, 1]
Profile = float | Callable[[float], float]


def manifold_from_mesh(vertices: np.ndarray, faces: np.ndarray) -> mf.Manifold:
    """A manifold3d solid from an indexed, outward-wound triangle mesh (vertices in m).

    Raises `AssetError` with manifold3d's status when the mesh is not a closed 2-manifold.
    """
    mesh = mf.Mesh64(
        vert_properties=np.ascontiguousarray(vertices, dtype=np.float64),
        tri_verts=np.ascontiguousarray(faces, dtype=np.uint64),
    )
    solid = mf.Manifold(mesh)
    if solid.is_empty():
        raise AssetError(f"tool geometry is not a closed 2-manifold: {solid.status()}")
    return solid


def trimesh_from_manifold(solid: mf.Manifold) -> trimesh.Trimesh:
    """The triangle surface of a solid (m, float64), unprocessed: vertices and faces as manifold3d
    orders them."""
    mesh = solid.to_mesh64()
    return trimesh.Trimesh(
        vertices=np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3],
        faces=np.asarray(mesh.tri_verts, dtype=np.int64),
        process=False,
    )


def _edge_counts_ok(faces: np.ndarray) -> bool:
    """Every edge shared by exactly two faces, consistently wound, and no repeated face."""
    half = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    if len(np.unique(half, axis=0)) != len(half):
        return False
    und = np.sort(half, axis=1)
    _, counts = np.unique(und, axis=0, return_counts=True)
    return bool(np.all(counts == 2)) and len(np.unique(np.sort(faces, axis=1), axis=0)) == len(faces)


def _normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Unit normals ``(b − a) × (c − a) / |…|`` of the triangles ``f`` (a zero vector for a
    degenerate one)."""
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def _compact(v: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop the vertices no face uses, renumbering the faces (order kept)."""
    used = np.unique(f)
    remap = np.full(len(v), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return v[used], remap[f]


def collapse_short_edges(v: np.ndarray, f: np.ndarray, min_edge: float) -> tuple[np.ndarray, np.ndarray]:
    """Collapse edges shorter than ``min_edge`` (m) to their midpoints, shortest first.

    A collapse of edge (i, j) moves vertex i to ``(v_i + v_j) / 2``, renames j to i and drops
    the triangles that become degenerate; it is kept only if the surface stays closed and
    manifold (`_edge_counts_ok`) and every face around the edge keeps its normal within 45°
    (``n_before · n_after > cos 45°``), else the edge is not tried again. Removes the needle
    triangles that boolean unions leave along their seams. Returns the new vertices and faces,
    unused vertices dropped.
    """
    v, f = v.copy(), f.copy()
    rejected: set[tuple[int, int]] = set()
    while True:
        e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        e = np.unique(e, axis=0)
        length = np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1)
        order = [k for k in np.argsort(length) if length[k] < min_edge and tuple(e[k]) not in rejected]
        if not order:
            return _compact(v, f)
        i, j = (int(x) for x in e[order[0]])
        ring = np.flatnonzero(np.any((f == i) | (f == j), axis=1))
        before = _normals(v, f[ring])
        v_new = v.copy()
        v_new[i] = 0.5 * (v[i] + v[j])
        f_new = np.where(f == j, i, f)
        degenerate = (f_new[:, 0] == f_new[:, 1]) | (f_new[:, 1] == f_new[:, 2]) | (f_new[:, 0] == f_new[:, 2])
        keep = ~degenerate
        after = _normals(v_new, f_new[ring])
        turned = np.einsum("ij,ij->i", before, after)[keep[ring]]
        if np.all(turned > np.cos(np.radians(45.0))) and _edge_counts_ok(f_new[keep]):
            v, f = v_new, f_new[keep]
        else:
            rejected.add((i, j))


def flip_coplanar_edges(v: np.ndarray, f: np.ndarray, sweeps: int = 100) -> np.ndarray:
    """Flip edges between coplanar triangles when that raises the pair's smallest angle.

    Two triangles (c, a, b) and (d, b, a) sharing edge (a, b) are coplanar when their unit
    normals satisfy ``n₁ · n₂ ≥ 1 − 1e-9``; the flip replaces them by (c, a, d) and (d, b, c)
    when edge (c, d) is new, both new normals stay within ``1 − 1e-6`` of ``n₁`` and the smallest
    of the six angles grows. Each sweep visits the pairs worst first and flips a triangle at most
    once; sweeps repeat (at most ``sweeps``) until none flips. The surface is unchanged, only its
    triangulation: returns the new faces over the same vertices ``v``.
    """
    f = f.copy()
    for _ in range(sweeps):
        mesh = trimesh.Trimesh(v, f, process=False)
        adj = mesh.face_adjacency
        n = mesh.face_normals
        angle = trimesh.triangles.angles(v[f]).min(axis=1)
        order = np.argsort(np.minimum(angle[adj[:, 0]], angle[adj[:, 1]]))
        edges = {tuple(e) for e in np.sort(mesh.edges_unique, axis=1)}
        touched = np.zeros(len(f), dtype=bool)
        flips = 0
        for k in order:
            f1, f2 = adj[k]
            if touched[f1] or touched[f2] or n[f1] @ n[f2] < 1.0 - 1e-9:
                continue
            A, B = f[f1], f[f2]
            m = next(q for q in range(3) if A[q] not in B)
            c, a, b = A[m], A[(m + 1) % 3], A[(m + 2) % 3]
            d = next(x for x in B if x not in (a, b))
            if (min(c, d), max(c, d)) in edges:
                continue
            new = np.array([[c, a, d], [d, b, c]])
            if np.any(_normals(v, new) @ n[f1] < 1.0 - 1e-6):
                continue
            if trimesh.triangles.angles(v[new]).min() > min(angle[f1], angle[f2]) + 1e-9:
                f[f1], f[f2] = new
                touched[f1] = touched[f2] = True
                edges.discard((min(a, b), max(a, b)))
                edges.add((min(c, d), max(c, d)))
                flips += 1
        if flips == 0:
            return f
    return f


def loft(sections: list[np.ndarray]) -> mf.Manifold:
    """Solid swept through closed cross-sections.

    ``sections``: each (m, 3) points (m), the same m for all, counter-clockwise seen from the
    first section looking towards the last; a (1, 3) section at either end is an apex. Point i of
    a section is joined to point i of the next by quads split into two triangles (a fan to an
    apex), and a full end section is closed by a fan to its centroid. The faces are reversed if
    the enclosed volume comes out negative, so the solid is outward whichever way the sections
    turn. Raises `AssetError` if the skin is not a closed 2-manifold (sections that intersect).
    """
    m = max(len(s) for s in sections)
    vertices: list[np.ndarray] = []
    starts = []
    n = 0
    for s in sections:
        starts.append(n)
        vertices.append(np.asarray(s, dtype=np.float64))
        n += len(s)
    faces = []
    idx = np.arange(m)
    nxt = (idx + 1) % m
    for k in range(len(sections) - 1):
        a, b = starts[k], starts[k + 1]
        la, lb = len(sections[k]), len(sections[k + 1])
        if la == 1:
            faces += [[a, b + j, b + i] for i, j in zip(idx, nxt, strict=True)]
        elif lb == 1:
            faces += [[a + i, a + j, b] for i, j in zip(idx, nxt, strict=True)]
        else:
            faces += [[a + i, a + j, b + j] for i, j in zip(idx, nxt, strict=True)]
            faces += [[a + i, b + j, b + i] for i, j in zip(idx, nxt, strict=True)]
    for end, sign in ((0, 1), (len(sections) - 1, -1)):
        if len(sections[end]) == 1:
            continue
        c = n
        vertices.append(np.asarray(sections[end], dtype=np.float64).mean(axis=0)[None])
        n += 1
        s = starts[end]
        if sign > 0:
            faces += [[c, s + j, s + i] for i, j in zip(idx, nxt, strict=True)]
        else:
            faces += [[c, s + i, s + j] for i, j in zip(idx, nxt, strict=True)]
    v = np.concatenate(vertices)
    f = np.asarray(faces, dtype=np.int64)
    if trimesh.Trimesh(v, f, process=False).volume < 0:
        f = f[:, ::-1]
    return manifold_from_mesh(v, f)


def superellipse(n: int, half_a: float, half_b: float, power: float = 2.0) -> np.ndarray:
    """(n, 2) points of the superellipse ``|u/a|^p + |v/b|^p = 1``, counter-clockwise.

    Point k is ``(a sgn(cos t) |cos t|^(2/p), b sgn(sin t) |sin t|^(2/p))`` at
    ``t = 2π (k + ½) / n``; ``a = half_a``, ``b = half_b`` (m), ``p = power`` (2: an ellipse;
    large: a rounded rectangle).
    """
    t = 2.0 * np.pi * (np.arange(n) + 0.5) / n
    c, s = np.cos(t), np.sin(t)
    e = 2.0 / power
    return np.column_stack(
        [half_a * np.sign(c) * np.abs(c) ** e, half_b * np.sign(s) * np.abs(s) ** e]
    )


def bar_x(
    x0: float, x1: float, half_y: Profile, half_z: Profile, *, n: int = 16, stations: int = 8,
    power: float = 2.0, z_centre: Profile = 0.0,
) -> mf.Manifold:
    """A bar along +x from ``x0`` to ``x1`` (m): a `loft` of superelliptic sections.

    At ``stations + 1`` evenly spaced ``u ∈ [0, 1]`` (``x = x0 + (x1 − x0) u``) the section is
    the ``n``-point `superellipse` of half widths ``half_y(u)``, ``half_z(u)`` (m) and exponent
    ``power``, centred at ``(y, z) = (0, z_centre(u))``; each of the three is a constant or a
    callable of u.
    """
    sections = []
    for u in np.linspace(0.0, 1.0, stations + 1):
        hy = half_y(u) if callable(half_y) else half_y
        hz = half_z(u) if callable(half_z) else half_z
        zc = z_centre(u) if callable(z_centre) else z_centre
        yz = superellipse(n, hy, hz, power)
        x = x0 + (x1 - x0) * u
        sections.append(np.column_stack([np.full(n, x), yz[:, 0], yz[:, 1] + zc]))
    return loft(sections)


def revolved_z(profile_rz: list[tuple[float, float]], segments: int) -> mf.Manifold:
    """Solid of revolution about +z of a closed (r, z) profile (m; r ≥ 0, counter-clockwise),
    with ``segments`` facets around the axis."""
    return mf.Manifold.revolve(mf.CrossSection([np.asarray(profile_rz, dtype=np.float64)]), segments)


def solid_union(*solids: mf.Manifold) -> mf.Manifold:
    """The boolean union of the solids, computed in one batch."""
    return mf.Manifold.batch_boolean(list(solids), mf.OpType.Add)
