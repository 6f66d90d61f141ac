"""Normal contact: the IPC barrier over a collision mesh and its active collision set.

IPC contact (Li et al. 2020) with ipc-toolkit's conventions: squared distances, the barrier
``b(d², d̂²) = −(d² − d̂²)² ln(d²/d̂²)``, collision sets merged by closest feature, edge–edge
mollification, additive CCD (conservative: no fraction of the step it returns brings a pair
closer than 0.01× its initial distance, and the returned fraction itself leaves the pair that
limits it 0.1× its initial distance apart).

:class:`BarrierContact` is the model over one :class:`~toolphys.sim.collision_mesh.CollisionMesh`
with activation distance ``d̂`` (m): it builds the active set
(:mod:`toolphys.kernels.collisions`), the collision-free step size
(:mod:`toolphys.kernels.collision_ccd`), the minimum distance and the intersection test
(:mod:`toolphys.kernels.proximity`). :class:`ContactSet` (ipc-toolkit's ``NormalCollisions``)
is one active set, evaluated at any x: distances, the barrier potential ``B`` (m⁴,
:mod:`toolphys.kernels.barrier_potential`) with its gradient and Hessian, contact forces
``−κ∂B/∂x`` and the lagged friction of its pairs. The solver owns κ, the time step and the
tool's affine DOF.
"""

from __future__ import annotations

import numpy as np

from toolphys.errors import SimulationError
from toolphys.kernels.barrier_potential import (
    barrier_potential,
    barrier_potential_gradient,
    barrier_potential_hessian,
)
from toolphys.kernels.collision_ccd import collision_free_stepsize
from toolphys.kernels.collisions import KIND_PV, build_collisions, collision_distances
from toolphys.kernels.proximity import has_intersections, minimum_distance
from toolphys.sim.collision_mesh import CollisionMesh, checked_positions
from toolphys.sim.friction_collisions import FrictionSet

__all__ = ["BarrierContact", "ContactSet"]


class BarrierContact:
    """IPC barrier contact over a :class:`CollisionMesh` with activation distance ``dhat`` (m).

    Holds the mesh's index arrays in kernel form; every call rebuilds its spatial hash.
    """

    def __init__(self, mesh: CollisionMesh, dhat: float):
        if not (np.isfinite(dhat) and dhat > 0.0):
            raise SimulationError(f"BarrierContact: dhat must be a positive length in m, got {dhat}")
        self.mesh = mesh
        self.dhat = float(dhat)
        self._faces = mesh.faces.astype(np.int64)
        self._edges = mesh.edges.astype(np.int64)
        self._vertices = np.unique(np.concatenate([self._faces.ravel(), self._edges.ravel()]))
        self._vertex_body = mesh.vertex_body.astype(np.int64)
        self._self_contact = mesh.self_contact.copy()
        self._plane_vertex = mesh.plane_bodies[mesh.vertex_body].copy()
        self._edge_rest_length2 = None
        if mesh.rest_positions is not None:
            self._edge_rest_length2 = self._edge_length2(mesh.rest_positions)

    def _edge_length2(self, x):
        d = x[self._edges[:, 1]] - x[self._edges[:, 0]]
        return np.ascontiguousarray(np.einsum("ij,ij->i", d, d))

    def _mesh_args(self):
        return (self._vertices, self._edges, self._faces, self._vertex_body, self._self_contact,
                self._plane_vertex, self.mesh.plane_z)

    def build(self, x) -> ContactSet:
        """Active set at ``x`` (n, 3): every point–triangle, edge–edge (mollified) and
        point–plane pair closer than ``dhat``. Raises SimulationError when a pair is at zero
        distance (touching or intersecting)."""
        x = checked_positions(x, self.mesh.num_vertices, "BarrierContact.build")
        if self._edge_rest_length2 is None:
            self._edge_rest_length2 = self._edge_length2(x)
        v, e, f, vb, sc, pv, pz = self._mesh_args()
        kinds, verts, dtypes, eps_x, weights = build_collisions(
            x, v, e, f, vb, sc, pv, pz, self.dhat, self._edge_rest_length2
        )
        cs = ContactSet(kinds, verts, dtypes, eps_x, weights, pz, self.dhat, x)
        if cs.num_pairs and cs.min_distance <= 0.0:
            k = int(np.argmin(cs.distances(x)))
            names = ("point–point", "point–edge", "point–triangle", "edge–edge", "point–table")
            ids = [int(i) for i in verts[k] if i >= 0]
            raise SimulationError(
                f"BarrierContact.build: a {names[kinds[k]]} pair (vertices {ids}) is at zero "
                "distance: the configuration touches or intersects; contact needs every pair "
                "strictly apart"
            )
        return cs

    def collision_free_stepsize(self, x0, x1) -> float:
        """Conservative CCD step fraction in [0, 1] over the linear sweep ``x0 → x1`` (all
        bodies and the plane); 1.0 when nothing is hit. Every fraction in ``[0, t]`` leaves each
        pair at least ``min(0.01 d₀, d̂)`` apart (``d₀`` its distance at ``x0``; see
        :mod:`toolphys.kernels.ccd`), so no iterate ever intersects."""
        n = self.mesh.num_vertices
        x0 = checked_positions(x0, n, "BarrierContact.collision_free_stepsize (x0)")
        x1 = checked_positions(x1, n, "BarrierContact.collision_free_stepsize (x1)")
        v, e, f, vb, sc, pv, pz = self._mesh_args()
        return float(collision_free_stepsize(x0, x1, v, e, f, vb, sc, pv, pz, 0.5 * self.dhat))

    def minimum_distance(self, x, bound: float | None = None) -> float:
        """Smallest distance (m) over all pairs closer than ``bound`` (default ``dhat``);
        ``inf`` when none is."""
        x = checked_positions(x, self.mesh.num_vertices, "BarrierContact.minimum_distance")
        bound = self.dhat if bound is None else float(bound)
        v, e, f, vb, sc, pv, pz = self._mesh_args()
        return float(minimum_distance(x, v, e, f, vb, sc, pv, pz, bound))

    def has_intersections(self, x) -> bool:
        """Whether an edge crosses a triangle (bodies that may collide, no shared vertex) or a
        plane-body vertex lies below the plane."""
        x = checked_positions(x, self.mesh.num_vertices, "BarrierContact.has_intersections")
        v, e, f, vb, sc, pv, pz = self._mesh_args()
        return bool(has_intersections(x, v, e, f, vb, sc, pv, pz))


class ContactSet:
    """The active pairs of one :meth:`BarrierContact.build`, evaluated at any x.

    Attributes
    ----------
    num_pairs : int
        Active pairs (point–point, point–edge, point–triangle, edge–edge, point–plane).
    min_distance : float
        Smallest pair distance at the build configuration (m); inf when there is no pair.
    kinds, verts, dtypes, eps_x, weights : arrays
        The collision set in kernel form (:mod:`toolphys.kernels.collisions`); ``weights`` counts
        the point–triangle/edge–edge candidates merged into each pair.
    """

    def __init__(self, kinds, verts, dtypes, eps_x, weights, plane_z, dhat, x_build):
        self.kinds = kinds
        self.weights = weights
        self.verts = verts
        self.dtypes = dtypes
        self.eps_x = eps_x
        self.plane_z = float(plane_z)
        self.dhat = float(dhat)
        self.dhat2 = self.dhat * self.dhat
        self.num_vertices = x_build.shape[0]
        self.num_pairs = int(kinds.shape[0])
        d2 = self.distances(x_build)
        self.min_distance = float(np.sqrt(d2.min())) if d2.size else float("inf")

    def _x(self, x, where):
        return checked_positions(x, self.num_vertices, f"ContactSet.{where}")

    @property
    def plane_vertex_pairs(self) -> np.ndarray:
        """(num_pairs,) bool: which pairs are point–table (plane–vertex) pairs."""
        return self.kinds == KIND_PV

    def subset(self, mask, x) -> ContactSet:
        """The pairs selected by the boolean ``mask`` (num_pairs,), as a contact set whose
        ``min_distance`` is taken at ``x`` (n, 3)."""
        return ContactSet(self.kinds[mask], self.verts[mask], self.dtypes[mask], self.eps_x[mask],
                          self.weights[mask], self.plane_z, self.dhat, self._x(x, "subset"))

    def distances(self, x) -> np.ndarray:
        """Squared distance (m²) of each pair at ``x``, (num_pairs,)."""
        return collision_distances(self._x(x, "distances"), self.kinds, self.verts, self.dtypes,
                                   self.plane_z)

    def energy(self, x) -> float:
        """``B(x) = Σ_k w_k b(d_k², d̂²)`` in m⁴ (mollified for edge–edge; the solver multiplies
        by κ)."""
        return float(barrier_potential(self._x(x, "energy"), self.kinds, self.verts, self.dtypes,
                                       self.eps_x, self.weights, self.plane_z, self.dhat2))

    def gradient(self, x) -> np.ndarray:
        """``∂B/∂x`` (3n,), in m³."""
        return barrier_potential_gradient(self._x(x, "gradient"), self.kinds, self.verts,
                                          self.dtypes, self.eps_x, self.weights, self.plane_z,
                                          self.dhat2)

    def hessian(self, x, project: bool = True):
        """COO triplets ``(rows, cols, vals)`` of ``∂²B/∂x²`` over 3n DOF (m²), each pair's local
        Hessian projected to PSD (unless ``project`` is False)."""
        return barrier_potential_hessian(self._x(x, "hessian"), self.kinds, self.verts,
                                         self.dtypes, self.eps_x, self.weights, self.plane_z,
                                         self.dhat2, bool(project))

    def vertex_forces(self, x, kappa) -> np.ndarray:
        """Contact forces ``−κ ∂B/∂x`` per vertex, (n, 3), in N for κ in J/m⁴ (``κB`` in J)."""
        return -float(kappa) * self.gradient(x).reshape(-1, 3)

    def friction(self, x_prev, kappa, mu, eps_v_dt) -> FrictionSet:
        """Lagged smoothed friction (IPC, Li et al. 2020) of these pairs.

        Normal force magnitudes ``λ_k = −κ b'(d_k²) 2 d_k`` (N) and tangent bases
        are frozen at ``x_prev``; ``mu`` is the friction coefficient, ``eps_v_dt`` (m) the
        tangential displacement below which friction is static-like (ε_v·dt). ``mu = 0`` gives
        an empty set.
        """
        return FrictionSet(self, self._x(x_prev, "friction"), float(kappa), float(mu), float(eps_v_dt))
