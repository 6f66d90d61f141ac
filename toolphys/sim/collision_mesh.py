"""The collision mesh: what collides, over the solver's full vertex array (ipc-toolkit's
``CollisionMesh``).

The solver passes the full vertex array ``x`` (n, 3) in m (target vertices, then tool vertices).
A :class:`CollisionMesh` holds the surface faces and edges over it, each vertex's body, which
bodies collide with themselves and which touch the table plane ``z = plane_z`` (m). Nothing
caches topology beyond one mesh: after fracture, build a new one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from toolphys.errors import SimulationError

__all__ = ["CollisionMesh", "checked_positions"]


def _check_index_array(name, a, width, n_vertices=None):
    a = np.asarray(a)
    if a.size == 0:
        return np.zeros((0, width), dtype=np.int32)
    if a.ndim != 2 or a.shape[1] != width or not np.issubdtype(a.dtype, np.integer):
        raise SimulationError(
            f"CollisionMesh.{name}: expected an integer array of shape (k, {width}), "
            f"got dtype {a.dtype} and shape {a.shape}"
        )
    if a.min() < 0 or (n_vertices is not None and a.max() >= n_vertices):
        raise SimulationError(
            f"CollisionMesh.{name}: vertex indices must lie in [0, {n_vertices}), "
            f"got range [{a.min()}, {a.max()}]"
        )
    return a.astype(np.int32)


def _edges_of_faces(faces):
    if faces.shape[0] == 0:
        return np.zeros((0, 2), dtype=np.int32)
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0).astype(np.int32)


@dataclass
class CollisionMesh:
    """Everything that collides, over the solver's full vertex array ``x`` (n, 3) in metres.

    Attributes
    ----------
    faces : (F, 3) int32
        Surface triangles, indices into x.
    edges : (E, 2) int32
        Surface edges, indices into x.
    vertex_body : (n,) int32
        Body id of each vertex.
    self_contact : (n_bodies,) bool
        Whether a body collides with itself (True for the deformable target: its fragments
        collide after fracture; False for the rigid tool).
    plane_bodies : (n_bodies,) bool
        Which bodies touch the table plane ``z = plane_z``.
    plane_z : float
        Height of the table plane (m).
    rest_positions : (n, 3) float64 or None
        Rest positions (m), for the edge–edge mollifier threshold
        ``eps_x = 1e−3 ‖ea0 − ea1‖² ‖eb0 − eb1‖²``. When None, the edge lengths at the first
        configuration a :class:`~toolphys.sim.normal_collisions.BarrierContact`
        sees are used as rest lengths.

    Primitives that share a vertex never form a pair. Vertices on no face or edge are ignored.
    """

    faces: np.ndarray
    edges: np.ndarray
    vertex_body: np.ndarray
    self_contact: np.ndarray
    plane_bodies: np.ndarray
    plane_z: float = 0.0
    rest_positions: np.ndarray | None = field(default=None)

    def __post_init__(self):
        self.vertex_body = np.asarray(self.vertex_body, dtype=np.int32).reshape(-1)
        n = self.vertex_body.shape[0]
        self.faces = _check_index_array("faces", self.faces, 3, n)
        self.edges = _check_index_array("edges", self.edges, 2, n)
        self.self_contact = np.asarray(self.self_contact, dtype=bool).reshape(-1)
        self.plane_bodies = np.asarray(self.plane_bodies, dtype=bool).reshape(-1)
        n_bodies = int(self.vertex_body.max()) + 1 if n else 0
        if n and self.vertex_body.min() < 0:
            raise SimulationError("CollisionMesh.vertex_body: body ids must be ≥ 0")
        for name in ("self_contact", "plane_bodies"):
            if getattr(self, name).shape[0] < n_bodies:
                raise SimulationError(
                    f"CollisionMesh.{name}: needs one entry per body ({n_bodies} bodies), "
                    f"got {getattr(self, name).shape[0]}"
                )
        if self.rest_positions is not None:
            self.rest_positions = np.ascontiguousarray(self.rest_positions, dtype=np.float64)
            if self.rest_positions.shape != (n, 3):
                raise SimulationError(
                    f"CollisionMesh.rest_positions: expected shape ({n}, 3), "
                    f"got {self.rest_positions.shape}"
                )
        self.plane_z = float(self.plane_z)

    @property
    def num_vertices(self) -> int:
        """Length n of the full vertex array."""
        return int(self.vertex_body.shape[0])

    @classmethod
    def from_bodies(cls, bodies, plane_z=0.0, rest_positions=None):
        """Collision mesh of several bodies laid out consecutively in x.

        Parameters
        ----------
        bodies : list of (vertex_offset, n_vertices, surface_faces_local (k, 3), self_contact,
            touches_plane)
            Body ``i`` owns vertices ``vertex_offset … vertex_offset + n_vertices − 1``; its
            surface faces index its own vertices from 0. Its edges are its faces' edges.
        plane_z : float
            Height of the table plane (m).
        rest_positions : (n, 3) array or None
            See the class attributes.
        """
        if not bodies:
            raise SimulationError("CollisionMesh.from_bodies: needs at least one body")
        n = max(int(off) + int(nv) for off, nv, _, _, _ in bodies)
        vertex_body = np.full(n, -1, dtype=np.int32)
        faces, edges, self_contact, plane = [], [], [], []
        for i, (off, nv, f, sc, tp) in enumerate(bodies):
            off, nv = int(off), int(nv)
            if np.any(vertex_body[off:off + nv] >= 0):
                raise SimulationError(
                    f"CollisionMesh.from_bodies: body {i} vertices [{off}, {off + nv}) overlap "
                    "another body's"
                )
            vertex_body[off:off + nv] = i
            f = np.asarray(f)
            if f.size and (f.min() < 0 or f.max() >= nv):
                raise SimulationError(
                    f"CollisionMesh.from_bodies: body {i} faces index [0, {nv}), "
                    f"got range [{f.min()}, {f.max()}]"
                )
            f = f.reshape(-1, 3).astype(np.int32) + off
            faces.append(f)
            edges.append(_edges_of_faces(f))
            self_contact.append(bool(sc))
            plane.append(bool(tp))
        unowned = vertex_body < 0
        if np.any(unowned):
            raise SimulationError(
                f"CollisionMesh.from_bodies: vertices {np.flatnonzero(unowned)[:5].tolist()} "
                "belong to no body (bodies must cover 0 … n−1)"
            )
        return cls(
            faces=np.concatenate(faces),
            edges=np.concatenate(edges),
            vertex_body=vertex_body,
            self_contact=np.array(self_contact),
            plane_bodies=np.array(plane),
            plane_z=plane_z,
            rest_positions=rest_positions,
        )


def checked_positions(x, n, where) -> np.ndarray:
    """``x`` as a C-contiguous float64 (n, 3) array of finite positions (m); `SimulationError`
    naming ``where`` otherwise."""
    x = np.asarray(x, dtype=np.float64)
    if x.shape != (n, 3):
        raise SimulationError(f"{where}: x must have shape ({n}, 3), got {x.shape}")
    if not np.all(np.isfinite(x)):
        bad = np.flatnonzero(~np.isfinite(x).all(axis=1))
        raise SimulationError(f"{where}: non-finite positions at vertices {bad[:5].tolist()}")
    return np.ascontiguousarray(x)
