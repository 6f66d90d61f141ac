"""The barrier potential of a collision set (ipc-toolkit's ``BarrierPotential``).

    B(x) = Σ_k w_k m_k(x) b(d_k²(x), d̂²)   (m⁴),

over the collisions k of :mod:`toolphys.kernels.collisions` (``kinds``, ``verts``, ``dtypes``,
``eps_x``, ``weights``): ``w_k`` the merge weight, ``m_k`` the edge–edge mollifier
(:mod:`toolphys.kernels.distance.edge_edge_mollifier`, 1 for the other kinds), ``b`` the log
barrier (:mod:`toolphys.kernels.barrier`), ``d_k²`` the collision's squared distance (m²) and
``dhat2 = d̂²`` (m²). Per collision, with ``g = ∇d²``, ``H = ∇²d²``:

    ∇(m b)  = m b' g + b ∇m,
    ∇²(m b) = m (b'' g gᵀ + b' H) + b ∇²m + ∇m (b' g)ᵀ + (b' g) ∇mᵀ.

The gradient is flat over the full vertex array (3n,), in m³; the Hessian is COO triplets over
3n DOF, in m², each collision's local Hessian optionally projected to PSD
(:mod:`toolphys.kernels.psd`). The solver's κ (J/m⁴) makes ``κB`` an energy.
"""

import numpy as np
from numba import njit

from .barrier import barrier, barrier_first_derivative, barrier_second_derivative
from .collisions import (
    KIND_EE,
    KIND_SIZE,
    collision_distance,
    collision_distance_gradient,
    collision_distance_hessian,
)
from .distance.edge_edge_mollifier import (
    edge_edge_mollifier,
    edge_edge_mollifier_gradient,
    edge_edge_mollifier_hessian,
)
from .psd import project_to_psd

__all__ = ["barrier_potential", "barrier_potential_gradient", "barrier_potential_hessian"]


@njit(cache=True)
def _ee_points(x, v):
    return x[v[0]], x[v[1]], x[v[2]], x[v[3]]


@njit(cache=True)
def barrier_potential(x, kinds, verts, dtypes, eps_x, weights, plane_z, dhat2):
    """``B(x) = Σ_k w_k m_k b(d_k², d̂²)`` (m⁴), ``m_k`` the mollifier for ``EE``, else 1."""
    total = 0.0
    for c in range(kinds.shape[0]):
        b = barrier(collision_distance(x, kinds[c], verts[c], dtypes[c], plane_z), dhat2)
        if kinds[c] == KIND_EE and b != 0.0:
            ea0, ea1, eb0, eb1 = _ee_points(x, verts[c])
            b *= edge_edge_mollifier(ea0, ea1, eb0, eb1, eps_x[c])
        total += weights[c] * b
    return total


@njit(cache=True)
def _local_gradient(x, kind, v, dtype, eps_x, plane_z, dhat2):
    d2 = collision_distance(x, kind, v, dtype, plane_z)
    g = barrier_first_derivative(d2, dhat2) * collision_distance_gradient(x, kind, v, dtype, plane_z)
    if kind == KIND_EE:
        ea0, ea1, eb0, eb1 = _ee_points(x, v)
        mol = edge_edge_mollifier(ea0, ea1, eb0, eb1, eps_x)
        g = mol * g + barrier(d2, dhat2) * edge_edge_mollifier_gradient(ea0, ea1, eb0, eb1, eps_x)
    return g


@njit(cache=True)
def _local_hessian(x, kind, v, dtype, eps_x, plane_z, dhat2):
    d2 = collision_distance(x, kind, v, dtype, plane_z)
    gd = collision_distance_gradient(x, kind, v, dtype, plane_z)
    Hd = collision_distance_hessian(x, kind, v, dtype, plane_z)
    db = barrier_first_derivative(d2, dhat2)
    H = barrier_second_derivative(d2, dhat2) * np.outer(gd, gd) + db * Hd
    if kind == KIND_EE:
        ea0, ea1, eb0, eb1 = _ee_points(x, v)
        mol = edge_edge_mollifier(ea0, ea1, eb0, eb1, eps_x)
        gm = edge_edge_mollifier_gradient(ea0, ea1, eb0, eb1, eps_x)
        Hm = edge_edge_mollifier_hessian(ea0, ea1, eb0, eb1, eps_x)
        gb = db * gd
        H = mol * H + barrier(d2, dhat2) * Hm + np.outer(gm, gb) + np.outer(gb, gm)
    return H


@njit(cache=True)
def barrier_potential_gradient(x, kinds, verts, dtypes, eps_x, weights, plane_z, dhat2):
    """``∂B/∂x`` flattened over the full vertex array, (3n,), in m³."""
    grad = np.zeros(3 * x.shape[0])
    for c in range(kinds.shape[0]):
        kind = kinds[c]
        v = verts[c]
        g = weights[c] * _local_gradient(x, kind, v, dtypes[c], eps_x[c], plane_z, dhat2)
        for i in range(KIND_SIZE[kind]):
            for a in range(3):
                grad[3 * v[i] + a] += g[3 * i + a]
    return grad


@njit(cache=True)
def barrier_potential_hessian(x, kinds, verts, dtypes, eps_x, weights, plane_z, dhat2, project):
    """COO triplets ``(rows, cols, vals)`` of ``∂²B/∂x²`` over 3n DOF (m²); each collision's
    local Hessian is projected to PSD when ``project`` is true."""
    nnz = 0
    for c in range(kinds.shape[0]):
        s = 3 * KIND_SIZE[kinds[c]]
        nnz += s * s
    rows = np.empty(nnz, dtype=np.int64)
    cols = np.empty(nnz, dtype=np.int64)
    vals = np.empty(nnz)
    n = 0
    for c in range(kinds.shape[0]):
        kind = kinds[c]
        v = verts[c]
        H = weights[c] * _local_hessian(x, kind, v, dtypes[c], eps_x[c], plane_z, dhat2)
        if project:
            H = project_to_psd(H)
        size = KIND_SIZE[kind]
        for i in range(size):
            for a in range(3):
                r = 3 * v[i] + a
                for j in range(size):
                    for b in range(3):
                        rows[n] = r
                        cols[n] = 3 * v[j] + b
                        vals[n] = H[3 * i + a, 3 * j + b]
                        n += 1
    return rows, cols, vals
