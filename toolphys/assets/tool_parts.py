"""Partition a tool's surface into parts: the candidate affordance and functional bases.

The paper lets the planner choose *where to hold* a tool (affordance basis) and *what to strike
with* (functional basis) among a few surface patches. :func:`compute_parts` cuts the surface
into ``n_parts`` (6–12) connected patches by spectral clustering of the face-adjacency graph:

* graph: faces are nodes; two faces sharing an edge of length ``ℓ`` with centroids ``d`` apart
  and normals at dihedral angle ``θ`` are joined with weight
  ``w = (ℓ / d) · exp(−(θ / θ₀)²)``, ``θ₀ = 0.5 rad`` for concave and ``0.7 rad`` for convex
  edges, so the cut runs along creases (concave ones first: the minima rule of part perception)
  and otherwise across the shape at its narrowest;
* embedding: the ``k`` smallest non-trivial solutions of ``L v = λ A v`` (``L = D − W`` the graph
  Laplacian, ``A`` the diagonal of face areas, a discretisation of the surface Laplace–Beltrami
  operator that does not depend on mesh resolution), each scaled by ``1/√λ``;
* k-means (fixed seed) on the embedding; then every part is made edge-connected: a
  disconnected label is split into components, and components smaller than 1 % of the area
  (or beyond the requested count) are merged into the neighbour they share the longest
  boundary with (largest summed edge weight), smallest first. Declared parts (a knife's cutting
  edge) can be passed as ``fixed``: they are kept whole and the rest is segmented around them.

Each :class:`~toolphys.assets.types.Part` carries a centre *on* the surface: the centroid of the
face, among those whose normal is within 30° of the patch's area-weighted normal ``n̄ = Σ aₖnₖ``
(all faces when ``|n̄| < 0.3 Σ aₖ``, a band such as a handle segment, whose normals cancel),
closest to the patch's area-weighted centroid; its normal is that face's outward unit
normal; the part frame has z = normal and x = the tool's x axis projected onto the tangent plane
(the tool's y axis when the normal is within 25° of x).

A band has no side of its own: its centre lies on whichever side of the handle the mesh puts
nearest the centroid, so a hand approaching along its normal comes from an arbitrary side, and a
right hand holding the hammer's handle near its end cannot have the face ahead of its thumb.
:func:`back_side` gives the band's other side as a part of its own (named ``<band>_back``):
centre on the face that looks opposite the band's normal (within 30°) nearest the band's
centre mirrored through its centroid, ``2 x̄ − c``, on the band's axis, when a hand has room
there.

Parts are cached in ``parts.json`` beside a shipped mesh together with a SHA-256 of the mesh
arrays, so a stale cache is detected.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla
import trimesh
from sklearn.cluster import KMeans
from threadpoolctl import threadpool_limits

from toolphys.assets.types import Part
from toolphys.errors import AssetError

__all__ = [
    "MIN_PARTS",
    "MAX_PARTS",
    "compute_parts",
    "segment_faces",
    "parts_from_labels",
    "part_frame",
    "part_at_point",
    "BAND_RESULTANT",
    "BAND_SPREAD",
    "BACK_SUFFIX",
    "front_name",
    "HAND_RADIUS",
    "HAND_DEPTH",
    "is_band",
    "back_side",
    "mesh_digest",
    "save_parts",
    "load_parts",
]

MIN_PARTS = 6
MAX_PARTS = 12
_THETA_CONCAVE = 0.5
_THETA_CONVEX = 0.7
_MIN_AREA_FRACTION = 0.01


def _face_graph(mesh: trimesh.Trimesh) -> sp.csr_matrix:
    """Symmetric face-adjacency weights ``w = (ℓ/d) exp(−(θ/θ₀)²)``."""
    adj = np.asarray(mesh.face_adjacency)
    edges = np.asarray(mesh.face_adjacency_edges)
    theta = np.asarray(mesh.face_adjacency_angles)
    convex = np.asarray(mesh.face_adjacency_convex)
    verts = np.asarray(mesh.vertices)
    length = np.linalg.norm(verts[edges[:, 0]] - verts[edges[:, 1]], axis=1)
    centroids = np.asarray(mesh.triangles_center)
    dist = np.linalg.norm(centroids[adj[:, 0]] - centroids[adj[:, 1]], axis=1)
    theta0 = np.where(convex, _THETA_CONVEX, _THETA_CONCAVE)
    w = length / np.maximum(dist, 1e-12) * np.exp(-((theta / theta0) ** 2))
    n = len(mesh.faces)
    W = sp.coo_matrix((w, (adj[:, 0], adj[:, 1])), shape=(n, n))
    return (W + W.T).tocsr()


def _components(labels: np.ndarray, W: sp.csr_matrix) -> np.ndarray:
    """Relabel so that each label is one edge-connected component, in order of first face."""
    coo = W.tocoo()
    same = labels[coo.row] == labels[coo.col]
    G = sp.coo_matrix((np.ones(same.sum()), (coo.row[same], coo.col[same])), shape=W.shape)
    _, comp = sp.csgraph.connected_components(G, directed=False)
    _, first = np.unique(comp, return_index=True)
    order = np.argsort(np.argsort(first))
    return order[comp]


def _merge_small(labels: np.ndarray, W: sp.csr_matrix, area: np.ndarray, n_max: int,
                 min_area: float) -> np.ndarray:
    """Merge the smallest parts into their strongest-joined neighbour (largest summed edge
    weight) until every part has at least ``min_area`` (m²) and there are at most ``n_max``."""
    labels = labels.copy()
    coo = W.tocoo()
    length_weight = coo.data
    while True:
        ids, inv = np.unique(labels, return_inverse=True)
        part_area = np.bincount(inv, weights=area)
        smallest = int(np.argmin(part_area))
        if part_area[smallest] >= min_area and len(ids) <= n_max:
            break
        lab = ids[smallest]
        mask = (labels[coo.row] == lab) & (labels[coo.col] != lab)
        if not mask.any():
            break
        neighbour = labels[coo.col[mask]]
        nb_ids, nb_inv = np.unique(neighbour, return_inverse=True)
        shared = np.bincount(nb_inv, weights=length_weight[mask] + 1e-12)
        labels[labels == lab] = nb_ids[int(np.argmax(shared))]
    _, labels = np.unique(labels, return_inverse=True)
    return labels


def _spectral_labels(mesh: trimesh.Trimesh, faces: np.ndarray, n_parts: int, seed: int,
                     n_max: int) -> np.ndarray:
    """Spectral k-means labels of the sub-surface made of ``faces``, connected and merged."""
    W = _face_graph(mesh)[faces][:, faces]
    area = np.asarray(mesh.area_faces)[faces]
    A = area / area.mean()
    L = (sp.diags(np.asarray(W.sum(axis=1)).ravel()) - W).tocsc()
    M = sp.diags(A).tocsc()
    shift = -1e-6 * float(np.mean(L.diagonal() / A))
    evals, evecs = sla.eigsh(L, n_parts + 1, M=M, sigma=shift, which="LM", v0=np.ones(len(faces)))
    order = np.argsort(evals)
    evals, evecs = evals[order], evecs[:, order]
    emb = evecs[:, 1:] / np.sqrt(np.maximum(evals[1:], 1e-12))
    emb = emb * np.sign(emb[np.argmax(np.abs(emb), axis=0), np.arange(emb.shape[1])])
    with threadpool_limits(1):  # many small BLAS calls: threads only add overhead
        labels = KMeans(n_clusters=n_parts, n_init=10, random_state=seed).fit_predict(emb, sample_weight=A)
    labels = _components(labels, W)
    return _merge_small(labels, W, area, n_max, _MIN_AREA_FRACTION * float(np.sum(mesh.area_faces)))


def segment_faces(mesh: trimesh.Trimesh, n_parts: int = 8, seed: int = 0,
                  fixed: dict[str, np.ndarray] | None = None) -> tuple[np.ndarray, list[str]]:
    """Part label of every face and the part names; see the module docstring for the method.

    Parameters
    ----------
    mesh : closed triangle mesh (m).
    n_parts : number of parts wanted, in [6, 12] (the result has between 6 and 12).
    seed : k-means seed.
    fixed : parts declared by the caller (name → face indices), e.g. a knife's cutting edge;
        they are kept as given and the other faces are segmented into the remaining parts.

    Returns
    -------
    labels : (n_faces,) int, part index of each face; the segmented parts come first, named
        ``p0 …``, then the fixed ones under their own names.
    names : name of each part index.
    """
    if not MIN_PARTS <= n_parts <= MAX_PARTS:
        raise AssetError(f"n_parts = {n_parts} is outside the valid range [{MIN_PARTS}, {MAX_PARTS}]")
    n_faces = len(mesh.faces)
    if n_faces < 2 * MAX_PARTS:
        raise AssetError(
            f"mesh has {n_faces} faces; at least {2 * MAX_PARTS} are needed to cut it into parts"
        )
    fixed = dict(fixed or {})
    labels = np.full(n_faces, -1, dtype=np.int64)
    for name, faces in fixed.items():
        faces = np.asarray(faces, dtype=np.int64)
        if len(faces) == 0 or np.any(labels[faces] >= 0):
            raise AssetError(f"fixed part '{name}' is empty or overlaps another fixed part")
        labels[faces] = 0
    free = np.flatnonzero(labels < 0)
    sub = _spectral_labels(mesh, free, n_parts - len(fixed), seed, MAX_PARTS - len(fixed))
    labels[free] = sub
    n_free = int(sub.max()) + 1
    names = [f"p{i}" for i in range(n_free)]
    for k, (name, faces) in enumerate(fixed.items()):
        labels[np.asarray(faces, dtype=np.int64)] = n_free + k
        names.append(name)
    if not MIN_PARTS <= len(names) <= MAX_PARTS:
        raise AssetError(
            f"segmentation gave {len(names)} parts, outside [{MIN_PARTS}, {MAX_PARTS}]; "
            "try another n_parts"
        )
    return labels, names


def part_frame(center: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """4×4 transform tool ← part: origin ``center``, z ``normal``, x the tool x axis projected
    onto the tangent plane (the tool y axis if ``|normal · x| > cos 25°``), y = z × x."""
    z = normal / np.linalg.norm(normal)
    ref = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < np.cos(np.radians(25.0)) else np.array([0.0, 1.0, 0.0])
    x = ref - (ref @ z) * z
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, center
    return T


#: a part whose area-weighted normal resultant is below this fraction of its area is a band
BAND_RESULTANT = 0.3

#: a band's normals lie across its axis: least eigenvalue of their second moment below this
BAND_SPREAD = 0.1

#: suffix of the name of a band's other side (`back_side`)
BACK_SUFFIX = "_back"

def front_name(name: str) -> str:
    """The name of the part whose surface ``name`` is: ``"p0"`` for ``"p0_back"`` and ``"p0"``
    (and ``"handle"`` for ``"handle_back"``)."""
    return name.removesuffix(BACK_SUFFIX)


#: m: radius and depth of the space a hand needs beside a grasp (`back_side`)
HAND_RADIUS = 0.02
HAND_DEPTH = 0.08


def is_band(mesh: trimesh.Trimesh, part: Part) -> bool:
    """Whether ``part`` wraps around an axis of the tool (a handle segment): its normals cancel,
    ``|Σ aₖnₖ| < 0.3 Σ aₖ``, and all lie nearly across one axis ``a``, the least eigenvalue of
    ``Σ aₖ nₖnₖᵀ / Σ aₖ`` being below ``0.1`` (``|nₖ·a|`` about 0.3 or less on average)."""
    a = np.asarray(mesh.area_faces)[part.faces]
    n = np.asarray(mesh.face_normals)[part.faces]
    if np.linalg.norm((n * a[:, None]).sum(axis=0)) >= BAND_RESULTANT * a.sum():
        return False
    second_moment = np.einsum("k,ki,kj->ij", a, n, n) / a.sum()
    return bool(np.linalg.eigvalsh(second_moment)[0] < BAND_SPREAD)


def back_side(mesh: trimesh.Trimesh, part: Part, *, hand_radius: float = HAND_RADIUS,
              hand_depth: float = HAND_DEPTH) -> Part | None:
    """The other side of the band ``part`` as a `Part` named ``<name>_back`` and labelled
    ``<label>_back`` (module docstring): same faces, area and index, centre and normal on the
    side opposite ``part.normal``.

    None when ``part`` is not a band (`is_band`), when none of its faces looks the other way, or
    when the hand has no room there: a tool vertex lies within ``hand_radius`` (m) of the
    approach line, between 5 mm and ``hand_depth`` (m) out from the centre along the normal
    (the head of a hammer beside its handle's neck)."""
    if not is_band(mesh, part):
        return None
    faces = np.asarray(part.faces)
    area = np.asarray(mesh.area_faces)[faces]
    centroids = np.asarray(mesh.triangles_center)[faces]
    normals = np.asarray(mesh.face_normals)[faces]
    mirrored = 2.0 * (centroids * area[:, None]).sum(axis=0) / area.sum() - np.asarray(part.center, float)
    opposite = np.flatnonzero(normals @ np.asarray(part.normal, float) < -np.cos(np.radians(30.0)))
    if not len(opposite):
        return None
    best = opposite[np.argmin(np.linalg.norm(centroids[opposite] - mirrored, axis=1))]
    center, normal = centroids[best].copy(), normals[best] / np.linalg.norm(normals[best])
    offset = np.asarray(mesh.vertices, float) - center
    along = offset @ normal
    across = np.linalg.norm(offset - along[:, None] * normal, axis=1)
    if np.any((along > 0.005) & (along < hand_depth) & (across < hand_radius)):
        return None
    return Part(index=part.index, name=part.name + BACK_SUFFIX, faces=faces, center=center, normal=normal,
                area=part.area, frame=part_frame(center, normal), label=part.label + BACK_SUFFIX)


def parts_from_labels(mesh: trimesh.Trimesh, labels: np.ndarray,
                      names: list[str] | None = None) -> tuple[Part, ...]:
    """One `Part` per label: faces, centre on the surface, outward normal there, area, frame."""
    area = np.asarray(mesh.area_faces)
    centroids = np.asarray(mesh.triangles_center)
    normals = np.asarray(mesh.face_normals)
    parts = []
    for index in range(int(labels.max()) + 1):
        faces = np.flatnonzero(labels == index)
        a = area[faces]
        mean_c = (centroids[faces] * a[:, None]).sum(axis=0) / a.sum()
        mean_n = (normals[faces] * a[:, None]).sum(axis=0)
        norm = np.linalg.norm(mean_n)
        candidates = faces
        if norm > BAND_RESULTANT * a.sum():
            agree = faces[normals[faces] @ (mean_n / norm) > np.cos(np.radians(30.0))]
            if len(agree):
                candidates = agree
        best = candidates[np.argmin(np.linalg.norm(centroids[candidates] - mean_c, axis=1))]
        center = centroids[best].copy()
        normal = normals[best] / np.linalg.norm(normals[best])
        parts.append(
            Part(index=index, name=names[index] if names else f"p{index}", faces=faces.astype(np.int64), center=center,
                 normal=normal, area=float(a.sum()), frame=part_frame(center, normal))
        )
    return tuple(parts)


def compute_parts(mesh: trimesh.Trimesh, n_parts: int = 8, seed: int = 0,
                  fixed: dict[str, np.ndarray] | None = None) -> tuple[Part, ...]:
    """Segment ``mesh`` (see :func:`segment_faces`) and build its parts."""
    labels, names = segment_faces(mesh, n_parts, seed, fixed)
    return parts_from_labels(mesh, labels, names)


def part_at_point(mesh: trimesh.Trimesh, parts: tuple[Part, ...], point) -> Part:
    """The part holding the face nearest to ``point`` (m, tool frame)."""
    _, _, face = trimesh.proximity.closest_point(mesh, np.asarray(point, dtype=float)[None])
    for part in parts:
        if face[0] in part.faces:
            return part
    raise AssetError(f"no part holds face {int(face[0])}: the parts do not cover the mesh")


def mesh_digest(mesh: trimesh.Trimesh) -> str:
    """SHA-256 of the float64 vertices and int64 faces (identifies the mesh a cache belongs to)."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    return h.hexdigest()


def save_parts(path: str | Path, mesh: trimesh.Trimesh, parts: tuple[Part, ...]) -> None:
    """Write ``parts`` and the mesh digest as JSON (centres and normals to 17 digits)."""
    doc = {
        "mesh_sha256": mesh_digest(mesh),
        "parts": [
            {
                "name": p.name,
                "faces": [int(f) for f in p.faces],
                "center": [float(c) for c in p.center],
                "normal": [float(c) for c in p.normal],
                "area": float(p.area),
            }
            for p in parts
        ],
    }
    Path(path).write_text(json.dumps(doc, indent=1) + "\n")


def load_parts(path: str | Path, mesh: trimesh.Trimesh) -> tuple[Part, ...]:
    """Read parts written by :func:`save_parts`; `AssetError` if the file belongs to another mesh
    or does not cover every face exactly once."""
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
        entries = doc["parts"]
        digest = doc["mesh_sha256"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise AssetError(f"parts file '{path}' is unreadable: {exc}") from exc
    if digest != mesh_digest(mesh):
        raise AssetError(
            f"parts file '{path}' was computed for a different mesh; rebuild it with "
            "`python scripts/build_tools.py`"
        )
    parts = []
    for index, e in enumerate(entries):
        center = np.asarray(e["center"], dtype=np.float64)
        normal = np.asarray(e["normal"], dtype=np.float64)
        parts.append(
            Part(index=index, name=str(e["name"]), faces=np.asarray(e["faces"], dtype=np.int64),
                 center=center, normal=normal, area=float(e["area"]),
                 frame=part_frame(center, normal))
        )
    covered = np.sort(np.concatenate([p.faces for p in parts]))
    if not np.array_equal(covered, np.arange(len(mesh.faces))):
        raise AssetError(f"parts file '{path}' does not cover each of the {len(mesh.faces)} faces once")
    return tuple(parts)
