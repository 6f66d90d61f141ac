"""Build the shipped tool meshes, their part segmentation and their ``tool.toml``.

Run ``python scripts/build_tools.py`` (all tools) or ``python scripts/build_tools.py hammer knife``
from the repository root; ``--out DIR`` writes somewhere other than ``data/tools``. For each tool
``<name>`` it writes ``<out>/<name>/mesh.obj`` (tool frame, metres), ``parts.json`` (the cached
segmentation, see :mod:`toolphys.assets.tool_parts`) and ``tool.toml`` (material, density, the
parts a person grasps and strikes with, blade).

Every shape is built from manifold3d primitives, lofts and boolean unions with fixed
resolutions; the only random shape (the rock) takes a fixed seed, so rebuilding writes identical
files. The tool-frame conventions are those documented in :mod:`toolphys.assets.tools`.

Dimensions are those of common hand tools (a 16 oz claw hammer without its claw, a 15 cm
chef's knife, a 0.6 kg hatchet, a 24 cm pan, a 20 cm combination wrench, 18 cm pliers, a
fist-sized rock, a 10 cm toy duck, a carpenter's mallet, a kitchen spatula, a 20 cm
screwdriver, a 300 ml mug). Each tool is one material (see ``TOOL_DENSITIES``): a tool made of
several (a wooden-handled axe) is modelled in the one that carries most of its mass.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import manifold3d as mf
import numpy as np
import trimesh

from toolphys.assets.mesh_io import load_mesh, write_obj
from toolphys.assets.paths import data_dir
from toolphys.assets.tool_parts import compute_parts, is_band, part_at_point, save_parts
from toolphys.assets.tools import TOOL_DENSITIES
from toolphys.errors import AssetError

__all__ = ["ToolShape", "SHAPES", "build_tool", "grasp_part", "main"]


@dataclass(frozen=True)
class ToolShape:
    """What the builder knows of one tool beyond its mesh.

    grasp_point / strike_point : (3,) tool-frame points (m) on or near the surface; the parts
    containing the nearest surface points become ``human_grasp`` / ``human_strike``.
    palm_side : (3,) tool-frame outward normal of the surface a right hand's palm holds, or None.
    When given, ``human_grasp`` is the part nearest to ``grasp_point`` among those whose normal
    is within 45° of it (`grasp_part`). The segmentation cuts a handle into bands whose frame
    sits on one side of the band; the planner's gripper approaches a part along its normal, so
    the side decides which hand's grip the part is. A right hand's power grip on a handle along
    +x, thumb towards the head (+x) and fingers curled the way the striking face points (−z),
    has its palm's outward normal along thumb × fingers = x × (−z) = +y: the palm lies against
    the handle's −y side (``palm_side = (0, −1, 0)``; see tests/plan/test_human_grip.py).
    handle_end : x (m, tool frame) where the handle meets the head or blade, or None (no
    handle): the bands (`toolphys.assets.tool_parts.is_band`) whose centre lies short of it are
    the tool's ``handle``, anywhere along which a person may hold it.
    min_edge : seam edges shorter than this (m) are collapsed (0: the shape has no seams).
    features : declared parts (name → faces) kept whole by the segmentation, e.g. a cutting edge.
    origin : ``"grip"`` (built in the tool frame), ``"com"`` (no handle: translated so that the
    centre of mass is the origin) or ``"principal"`` (also rotated so that the principal axes of
    inertia are the tool axes, largest extent along x). The two points are moved with the mesh.
    """

    name: str
    material: str
    description: str
    grasp_point: tuple[float, float, float]
    strike_point: tuple[float, float, float]
    palm_side: tuple[float, float, float] | None = None
    blade: bool = False
    blade_normal: tuple[float, float, float] | None = None
    origin: str = "grip"
    n_parts: int = 8
    features: Callable[[trimesh.Trimesh], dict[str, np.ndarray]] | None = None
    min_edge: float = 4.5e-4
    handle_end: float | None = None


# ---------------------------------------------------------------------------------------------
# geometry helpers


def _manifold(vertices: np.ndarray, faces: np.ndarray) -> mf.Manifold:
    """A manifold3d solid from an indexed, outward-wound triangle mesh."""
    mesh = mf.Mesh64(
        vert_properties=np.ascontiguousarray(vertices, dtype=np.float64),
        tri_verts=np.ascontiguousarray(faces, dtype=np.uint64),
    )
    solid = mf.Manifold(mesh)
    if solid.is_empty():
        raise AssetError(f"tool geometry is not a closed 2-manifold: {solid.status()}")
    return solid


def _trimesh(solid: mf.Manifold) -> trimesh.Trimesh:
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
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def collapse_short_edges(v: np.ndarray, f: np.ndarray, min_edge: float) -> tuple[np.ndarray, np.ndarray]:
    """Collapse edges shorter than ``min_edge`` (m) to their midpoints, shortest first, keeping a
    collapse only if the surface stays closed and manifold and no neighbouring face turns by more
    than 45°. Removes the needle triangles that boolean unions leave along their seams."""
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


def _compact(v: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    used = np.unique(f)
    remap = np.full(len(v), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return v[used], remap[f]


def flip_coplanar_edges(v: np.ndarray, f: np.ndarray, sweeps: int = 100) -> np.ndarray:
    """Flip edges between coplanar triangles (normals within 1e-9) when that raises the pair's
    smallest angle; the surface is unchanged, only its triangulation."""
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
    """Solid swept through closed cross-sections (each (m, 3), same m, counter-clockwise seen from
    the first section looking towards the last); a (1, 3) section at either end is an apex.

    Consecutive sections are joined by quads split into two triangles; a full end section is
    closed by a fan to its centroid.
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
    return _manifold(v, f)


def superellipse(n: int, half_a: float, half_b: float, power: float = 2.0) -> np.ndarray:
    """(n, 2) points of ``|u/a|^p + |v/b|^p = 1`` counter-clockwise (p = 2: ellipse; large p:
    rounded rectangle)."""
    t = 2.0 * np.pi * (np.arange(n) + 0.5) / n
    c, s = np.cos(t), np.sin(t)
    e = 2.0 / power
    return np.column_stack(
        [half_a * np.sign(c) * np.abs(c) ** e, half_b * np.sign(s) * np.abs(s) ** e]
    )


def bar_x(
    x0: float, x1: float, half_y, half_z, *, n: int = 16, stations: int = 8, power: float = 2.0,
    z_centre=0.0,
) -> mf.Manifold:
    """A bar along +x from ``x0`` to ``x1`` with superelliptic sections of half widths
    ``half_y(u)``, ``half_z(u)`` (callables of u ∈ [0, 1] or constants)."""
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
    """Solid of revolution about +z of a closed (r, z) profile (r ≥ 0, counter-clockwise)."""
    return mf.Manifold.revolve(mf.CrossSection([np.asarray(profile_rz, dtype=np.float64)]), segments)


def _union(*solids: mf.Manifold) -> mf.Manifold:
    return mf.Manifold.batch_boolean(list(solids), mf.OpType.Add)


# ---------------------------------------------------------------------------------------------
# the tools (tool frame: grip end of the handle at the origin, handle along +x)


KNIFE_EDGE_HALF_WIDTH = 0.0003
AXE_EDGE_HALF_WIDTH = 0.0005


def hammer() -> mf.Manifold:
    """All-steel hammer: 0.29 m elliptic handle, cylindrical head (axis z) whose flat striking
    face, 26 mm across, faces −z at z = −45 mm; a tapered peen on top."""
    handle = bar_x(0.0, 0.285, lambda u: 0.0062 + 0.0008 * (1 - u), lambda u: 0.0100 + 0.0012 * (1 - u),
                   n=14, stations=12)
    head = revolved_z(
        [(0.0, -0.045), (0.013, -0.045), (0.013, -0.030), (0.013, -0.015), (0.013, 0.0),
         (0.013, 0.015), (0.013, 0.030), (0.009, 0.045), (0.0, 0.045)],
        24,
    ).translate((0.285, 0.0, 0.0))
    return _union(handle, head)


def knife() -> mf.Manifold:
    """All-steel chef's knife, one loft: a 0.10 m elliptic handle, a short bolster, and a
    0.15 m blade (2.2 mm spine tapering to the tip, 35 mm deep at the heel, its edge curving up
    to the tip) whose cutting edge is a 0.6 mm flat facing −z; blade plane x–z."""
    n_side = 5
    def blade_section(u: float) -> np.ndarray:
        spine = 0.006 - 0.008 * max(0.0, (u - 0.6) / 0.4) ** 2
        edge = -0.029 + 0.027 * u**2.2
        t = 0.0011 * (1.0 - 0.7 * u)
        e = KNIFE_EDGE_HALF_WIDTH * (1.0 - 0.5 * u)
        s = np.linspace(0.0, 1.0, n_side + 2)[1:-1]
        right = [(e + (t - e) * si, edge + (spine - edge) * si) for si in s]
        ring = [(e, edge), *right, (t, spine), (-t, spine), *[(-y, z) for y, z in right[::-1]], (-e, edge)]
        return np.asarray(ring)

    def handle_section(u: float, m: int) -> np.ndarray:
        hy, hz = 0.0065, 0.0105 - 0.0015 * u
        angle = np.radians(-90.0 + 360.0 * (np.arange(m) + 0.5) / m)
        c, s = np.cos(angle), np.sin(angle)
        return np.column_stack([hy * np.sign(c) * np.abs(c) ** 0.8, hz * np.sign(s) * np.abs(s) ** 0.8])

    m = len(blade_section(0.0))
    sections = []
    for u in np.linspace(0.0, 1.0, 7):
        yz = handle_section(u, m)
        sections.append(np.column_stack([np.full(m, 0.100 * u), yz]))
    x0, x1 = 0.104, 0.255
    for u in np.linspace(0.0, 1.0, 29)[:-1]:
        yz = blade_section(u)
        sections.append(np.column_stack([np.full(len(yz), x0 + (x1 - x0) * u), yz]))
    sections.append(np.array([[x1, 0.0, -0.002]]))
    return loft(sections)


def knife_features(mesh: trimesh.Trimesh) -> dict[str, np.ndarray]:
    """The cutting edge: the blade's bottom flat (faces beyond the bolster facing down)."""
    c, n = mesh.triangles_center, mesh.face_normals
    return {"edge": np.flatnonzero((c[:, 0] > 0.104) & (np.abs(c[:, 1]) <= KNIFE_EDGE_HALF_WIDTH + 1e-9)
                                   & (n[:, 2] < -0.7))}


def axe() -> mf.Manifold:
    """All-steel hatchet: 0.34 m elliptic handle; a wedge head 90 mm tall through the handle's
    far end, its 75 mm cutting edge (a 1 mm flat) facing −z, its poll on top; blade plane x–z."""
    handle = bar_x(0.0, 0.335, lambda u: 0.0060 + 0.0010 * (1 - u), lambda u: 0.0105 + 0.0015 * (1 - u),
                   n=14, stations=14)
    sections = []
    zs = np.linspace(0.022, -0.068, 12)
    for k, z in enumerate(zs):
        u = k / (len(zs) - 1)
        half_len = 0.020 + 0.018 * u**1.5
        half_t = max(0.0075 * (1.0 - u) ** 0.8, AXE_EDGE_HALF_WIDTH)
        xc = 0.335 - 0.004 * u
        xs = np.linspace(xc - half_len, xc + half_len, 9)
        ring = [(x, -half_t) for x in xs] + [(x, half_t) for x in xs[::-1]]
        sections.append(np.column_stack([[p[0] for p in ring], [p[1] for p in ring], np.full(len(ring), z)]))
    return _union(handle, loft(sections))


def axe_features(mesh: trimesh.Trimesh) -> dict[str, np.ndarray]:
    """The cutting edge: the head's bottom flat."""
    c, n = mesh.triangles_center, mesh.face_normals
    return {"edge": np.flatnonzero((c[:, 2] < -0.0679) & (n[:, 2] < -0.99))}


def frying_pan() -> mf.Manifold:
    """Aluminium frying pan: 0.24 m across the rim, 45 mm deep, 3.5 mm wall, 0.18 m handle; the
    outside of the flat bottom faces −z."""
    r_rim, r_bot, depth, wall = 0.120, 0.100, 0.045, 0.0035
    profile = [(0.0, -depth), (r_bot, -depth), (r_rim, 0.0), (r_rim - wall, 0.0),
               (r_bot - wall * 0.9, -depth + wall), (0.0, -depth + wall)]
    pan = revolved_z(profile, 40).translate((0.180 + r_rim - 0.004, 0.0, 0.0))
    handle = bar_x(0.0, 0.182, 0.0085, lambda u: 0.0075 - 0.0025 * u, n=12, stations=9, power=3.0,
                   z_centre=lambda u: -0.004 + 0.002 * u)
    return _union(pan, handle)


def wrench() -> mf.Manifold:
    """Steel combination wrench, 0.20 m: a flat 5 mm shank with an open-end head (19 mm jaw) at
    the far end and a box-end ring at the grip end; flat in the x–y plane, thickness along z."""
    shank = mf.CrossSection.square((0.150, 0.016), center=True).translate((0.100, 0.0))
    head = mf.CrossSection.circle(0.020, 28).translate((0.178, 0.0))
    jaw = mf.CrossSection.square((0.040, 0.019), center=True).rotate(15.0).translate((0.195, 0.004))
    ring = mf.CrossSection.circle(0.016, 28).translate((0.016, 0.0))
    hole = mf.CrossSection.circle(0.0095, 12).translate((0.016, 0.0))
    outline = (shank + head + ring) - jaw - hole
    return mf.Manifold.extrude(outline, 0.006).translate((0.0, 0.0, -0.003)).refine_to_length(0.015)


def pliers() -> mf.Manifold:
    """Steel slip-joint pliers, closed, 0.18 m: two handles diverging towards the grip end, a
    pivot boss and tapered jaws at the far end; flat in the x–y plane."""
    handle_a = mf.CrossSection([np.array([[0.112, 0.0], [0.112, 0.010], [0.0, 0.034], [0.0, 0.020]])])
    handle_b = handle_a.mirror((0.0, 1.0))
    jaws = mf.CrossSection([np.array([[0.100, -0.011], [0.180, -0.003], [0.180, 0.003], [0.100, 0.011]])])
    boss = mf.CrossSection.circle(0.013, 24).translate((0.112, 0.0))
    plate = mf.Manifold.extrude(handle_a + handle_b + jaws + boss, 0.010).translate((0.0, 0.0, -0.005))
    return plate.refine_to_length(0.012)


def rock() -> mf.Manifold:
    """A fist-sized granite cobble: an ellipsoid (semi-axes 55, 40, 32 mm) with low-frequency
    random radial bumps (seeded)."""
    rng = np.random.default_rng(20220420)
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    dirs = rng.normal(size=(10, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    amps = rng.uniform(-0.08, 0.08, size=10)
    u = np.asarray(sphere.vertices)
    radial = 1.0 + np.sum(amps[None, :] * np.exp(-(1.0 - u @ dirs.T) * 3.0), axis=1)
    v = u * radial[:, None] * np.array([0.055, 0.040, 0.032])
    return _manifold(v, np.asarray(sphere.faces))


def toy_duck() -> mf.Manifold:
    """A Psyduck-like plastic toy, 0.11 m tall: blobby body, big round head, flat beak towards
    +x, two stubby arms; stands on the table."""
    def ellipsoid(r, centre, segments=24):
        return mf.Manifold.sphere(1.0, segments).scale(r).translate(centre)

    body = ellipsoid((0.036, 0.032, 0.030), (0.0, 0.0, 0.030))
    head = ellipsoid((0.032, 0.032, 0.029), (0.004, 0.0, 0.078))
    beak = ellipsoid((0.020, 0.016, 0.006), (0.032, 0.0, 0.071), 16)
    arm_l = ellipsoid((0.010, 0.008, 0.016), (0.010, 0.030, 0.036), 12)
    arm_r = ellipsoid((0.010, 0.008, 0.016), (0.010, -0.030, 0.036), 12)
    return _union(body, head, beak, arm_l, arm_r)


def mallet() -> mf.Manifold:
    """Beech carpenter's mallet: 0.26 m round handle, a cylindrical head 70 mm across and 120 mm
    long (axis z), its striking faces along ±z; the person strikes with the −z face."""
    handle = bar_x(0.0, 0.275, lambda u: 0.0125 - 0.0015 * u, lambda u: 0.0135 - 0.0015 * u,
                   n=16, stations=10)
    zs = [-0.060, -0.040, -0.020, 0.0, 0.020, 0.040, 0.060]
    profile = [(0.0, zs[0]), *[(0.035, z) for z in zs], (0.0, zs[-1])]
    head = revolved_z(profile, 28).translate((0.290, 0.0, 0.0))
    return _union(handle, head)


def spatula() -> mf.Manifold:
    """Nylon kitchen spatula, 0.30 m: a flat 0.19 m handle and a 3 mm blade 95 × 75 mm bent
    15° down; the blade's underside faces −z."""
    handle = bar_x(0.0, 0.200, 0.0095, 0.0045, n=12, stations=10, power=3.0)
    outline = mf.CrossSection([np.array([[0.0, -0.009], [0.095, -0.037], [0.100, -0.030],
                                         [0.100, 0.030], [0.095, 0.037], [0.0, 0.009]])])
    blade = mf.Manifold.extrude(outline, 0.003, n_divisions=1).translate((0.0, 0.0, -0.0015))
    blade = blade.rotate((0.0, 15.0, 0.0)).translate((0.192, 0.0, 0.0))
    return _union(handle, blade).refine_to_length(0.020)


def screwdriver() -> mf.Manifold:
    """Flat-blade screwdriver, 0.21 m: a fluted 0.10 m plastic handle, a 6 mm shaft and a flat
    tip facing +x. Modelled in plastic: the handle carries most of the mass."""
    angle = np.radians(np.arange(48) * 7.5)
    r = 0.0145 + 0.0012 * np.cos(6 * angle)
    outline = mf.CrossSection([np.column_stack([r * np.cos(angle), r * np.sin(angle)])])
    grip = mf.Manifold.extrude(outline, 0.100, n_divisions=5).rotate((0.0, 90.0, 0.0))
    shaft = bar_x(0.095, 0.200, 0.003, 0.003, n=12, stations=6)
    tip = loft([np.array([[0.199, -0.003, -0.003], [0.199, 0.003, -0.003], [0.199, 0.003, 0.003],
                          [0.199, -0.003, 0.003]]),
                np.array([[0.210, -0.0035, -0.0006], [0.210, 0.0035, -0.0006], [0.210, 0.0035, 0.0006],
                          [0.210, -0.0035, 0.0006]])])
    return _union(grip, shaft, tip)


def screwdriver_features(mesh: trimesh.Trimesh) -> dict[str, np.ndarray]:
    """The blade tip: the flat end face at x = 0.21 m."""
    c, n = mesh.triangles_center, mesh.face_normals
    return {"tip": np.flatnonzero((c[:, 0] > 0.2099) & (n[:, 0] > 0.99))}


def mug() -> mf.Manifold:
    """Stoneware mug, 300 ml: 82 mm across, 95 mm tall, 5 mm wall, 7 mm bottom, a D-shaped
    handle towards +x; standing, opening up."""
    r, h, wall, bottom = 0.041, 0.095, 0.005, 0.007
    profile = [(0.0, 0.0), (r, 0.0), (r, 0.03), (r, 0.06), (r, h), (r - wall, h), (r - wall, 0.06),
               (r - wall, 0.03), (r - wall, bottom), (0.0, bottom)]
    cup = revolved_z(profile, 36)
    loop = mf.CrossSection.circle(0.030, 24) - mf.CrossSection.circle(0.021, 24)
    loop = loop.scale((0.9, 1.0))
    handle = mf.Manifold.extrude(loop, 0.012).translate((0.0, 0.0, -0.006)).rotate((90.0, 0.0, 0.0))
    handle = handle.translate((r + 0.004, 0.0, 0.050)) - mf.Manifold.cylinder(h, r - wall, r - wall, 36)
    return _union(cup, handle)


SHAPES: dict[str, tuple[ToolShape, object]] = {
    "hammer": (
        ToolShape(
            "hammer", "steel",
            "all-steel hammer, 0.33 m, flat striking face (normal −z) at the far end",
            grasp_point=(0.14, 0.0, -0.011), strike_point=(0.285, 0.0, -0.045), palm_side=(0.0, -1.0, 0.0),
            handle_end=0.26,
        ),
        hammer,
    ),
    "knife": (
        ToolShape(
            "knife", "steel",
            "all-steel chef's knife, 0.26 m, cutting edge facing −z, blade plane normal ±y",
            grasp_point=(0.05, 0.0, -0.011), strike_point=(0.17, 0.0, -0.0245),
            blade=True, blade_normal=(0.0, 1.0, 0.0), features=knife_features, n_parts=10, min_edge=0.0,
            handle_end=0.10,
        ),
        knife,
    ),
    "axe": (
        ToolShape("axe", "steel", "all-steel hatchet, 0.37 m, cutting edge facing −z, blade plane normal ±y",
                  grasp_point=(0.15, 0.0, -0.012), strike_point=(0.335, 0.0, -0.068),
                  blade=True, blade_normal=(0.0, 1.0, 0.0), features=axe_features, n_parts=10,
                  handle_end=0.29),
        axe,
    ),
    "frying_pan": (
        ToolShape("frying_pan", "aluminium", "aluminium frying pan, 24 cm, bottom facing −z",
                  grasp_point=(0.09, 0.0, 0.0), strike_point=(0.30, 0.0, -0.045)),
        frying_pan,
    ),
    "wrench": (
        ToolShape("wrench", "steel", "steel combination wrench, 0.20 m, flat in x–y",
                  grasp_point=(0.09, 0.0, -0.003), strike_point=(0.178, -0.020, 0.0), n_parts=10),
        wrench,
    ),
    "pliers": (
        ToolShape("pliers", "steel", "steel slip-joint pliers (closed), 0.18 m, flat in x–y",
                  grasp_point=(0.05, 0.02, -0.005), strike_point=(0.112, 0.0, -0.005)),
        pliers,
    ),
    "rock": (
        ToolShape("rock", "stone", "granite cobble, 11 cm, principal axes, origin at the COM",
                  grasp_point=(0.0, 0.0, 0.05), strike_point=(0.0, 0.0, -0.05), origin="principal"),
        rock,
    ),
    "toy_duck": (
        ToolShape("toy_duck", "plastic", "Psyduck-like plastic toy, 0.11 m tall, beak towards +x",
                  grasp_point=(0.0, 0.0, 0.12), strike_point=(0.0, 0.0, -0.05), origin="com"),
        toy_duck,
    ),
    "mallet": (
        ToolShape("mallet", "wood", "beech mallet, 0.33 m, striking face (normal −z) at the far end",
                  grasp_point=(0.12, 0.0, -0.013), strike_point=(0.29, 0.0, -0.06), handle_end=0.25),
        mallet,
    ),
    "spatula": (
        ToolShape("spatula", "plastic", "nylon spatula, 0.30 m, blade underside facing −z",
                  grasp_point=(0.10, 0.0, -0.0045), strike_point=(0.245, 0.0, -0.017)),
        spatula,
    ),
    "screwdriver": (
        ToolShape("screwdriver", "plastic", "flat-blade screwdriver, 0.21 m, tip facing +x",
                  grasp_point=(0.05, 0.0, -0.015), strike_point=(0.21, 0.0, 0.0),
                  features=screwdriver_features),
        screwdriver,
    ),
    "mug": (
        ToolShape("mug", "ceramic", "stoneware mug, 300 ml, handle towards +x, opening up",
                  grasp_point=(0.08, 0.0, 0.05), strike_point=(0.0, 0.0, -0.05), origin="com"),
        mug,
    ),
}


# ---------------------------------------------------------------------------------------------
# building


def _tool_frame(mesh: trimesh.Trimesh, origin: str) -> np.ndarray:
    """4×4 transform tool ← build frame for ``origin`` (see `ToolShape`): identity for a grip
    origin; minus the centre of mass; and for ``"principal"`` the rotation onto the principal
    axes of inertia (smallest moment = longest extent first, each axis signed so that the farther
    extreme is on its + side, right-handed)."""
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


def grasp_part(mesh: trimesh.Trimesh, parts, grasp_point, palm_side=None):
    """The part a person holds: the one nearest to ``grasp_point`` (m, tool frame), among the
    parts whose normal is within 45° of ``palm_side`` when it is given (see `ToolShape`)."""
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


def _toml(shape: ToolShape, density: float, grasp: str, strike: str, handle: list[str], grasp_point,
          strike_point) -> str:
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
    return "\n".join(lines) + "\n"


def build_tool(name: str, out: Path) -> Path:
    """Build tool ``name`` into ``out/<name>/`` (mesh.obj, parts.json, tool.toml); returns the folder."""
    if name not in SHAPES:
        raise AssetError(f"no tool shape named '{name}'; valid: {sorted(SHAPES)}")
    shape, make = SHAPES[name]
    mesh = _trimesh(make())
    if shape.min_edge > 0:
        v, f = collapse_short_edges(np.asarray(mesh.vertices), np.asarray(mesh.faces), shape.min_edge)
        mesh = trimesh.Trimesh(v, flip_coplanar_edges(v, f), process=False)
    T = _tool_frame(mesh, shape.origin)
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
    grasp = grasp_part(mesh, parts, grasp_point, shape.palm_side).name
    strike = part_at_point(mesh, parts, strike_point).name
    handle = [] if shape.handle_end is None else \
        [p.name for p in parts if is_band(mesh, p) and p.center[0] < shape.handle_end]
    density = TOOL_DENSITIES[shape.material]
    (folder / "tool.toml").write_text(_toml(shape, density, grasp, strike, handle, grasp_point, strike_point))
    return folder


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help=f"tools to build (default: all of {sorted(SHAPES)})")
    parser.add_argument("--out", type=Path, default=data_dir() / "tools", help="output folder")
    args = parser.parse_args(argv)
    for name in args.names or sorted(SHAPES):
        folder = build_tool(name, args.out)
        mesh = load_mesh(folder / "mesh.obj")
        parts = json.loads((folder / "parts.json").read_text())["parts"]
        print(f"{name:12s} {len(mesh.faces):5d} faces  {len(parts):2d} parts  -> {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
