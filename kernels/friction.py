"""Lagged smoothed friction (IPC, Li et al. 2020, §5).

Per active pair k, frozen at the previous configuration ``x_prev``:

* the closest-point weights ``w_k`` (4,) that give the pair's relative position
  ``r = Σ_i w_i x_i`` (from the closest point on the second primitive to the first): point–point
  ``[1, −1]``; point–line ``[1, −(1−α), −α]``; point–plane of a triangle
  ``[1, −(1−β₁−β₂), −β₁, −β₂]``; edge–edge ``[1−s, s, −(1−t), −t]``; point–table ``[1]``;
* the tangent basis ``T_k`` (3, 2): orthonormal, orthogonal to ``r`` (to the table's normal,
  :func:`toolphys.kernels.candidates.table_plane`, for point–table; friction depends only on
  ``‖T_kᵀ u‖``, so any such basis gives the same potential);
* the normal force magnitude ``λ_k = −κ m_k b'(d_k²) 2 d_k`` (N), ``m_k`` the edge–edge
  mollifier (1 for the other kinds).

With the tangential displacement ``u_k = T_kᵀ Σ_i w_i (x_i − x_prev,i)`` and ``y = ‖u_k‖``,

    D(x) = Σ_k μ λ_k f₀(y),   f₀(y) = −y³/(3ε²) + y²/ε + ε/3 (y < ε),  y (y ≥ ε),

``ε = ε_v h`` (m). ``f₁ = f₀'`` is IPC's C¹ mollified Coulomb law (``2y/ε − y²/ε²`` below ε,
1 beyond). The Hessian in ``u``, ``μλ[(f₁/y) I + (f₂y − f₁)/y³ u uᵀ]``, is PSD for every y
(its eigenvalues are ``f₁/y`` and ``f₂ = f₁'``, both ≥ 0), so the assembled Hessian
``Jᵀ H_u J`` is PSD without projection.
"""

import numpy as np
from numba import njit

from .barrier import barrier_first_derivative
from .candidates import table_plane
from .collisions import KIND_EE, KIND_EV, KIND_FV, KIND_PV, KIND_SIZE, KIND_VV, collision_distance
from .distance.affine_projection import plane_coordinates
from .distance.edge_edge_mollifier import edge_edge_mollifier
from .distance_type import EE_AUTO, EE_EA_EB, edge_edge_distance_type

__all__ = [
    "smooth_friction_f0",
    "smooth_friction_f1",
    "smooth_friction_f1_over_x",
    "tangent_basis",
    "closest_point_weights",
    "lagged_friction_data",
    "friction_potential",
    "friction_potential_gradient",
    "friction_potential_hessian",
]


@njit(cache=True)
def smooth_friction_f0(y, eps):
    """``f₀(y)`` (m): ``−y³/(3ε²) + y²/ε + ε/3`` for ``y < ε``, ``y`` beyond."""
    if y >= eps:
        return y
    return -y * y * y / (3.0 * eps * eps) + y * y / eps + eps / 3.0


@njit(cache=True)
def smooth_friction_f1(y, eps):
    """``f₁(y) = f₀'(y)``: ``2y/ε − y²/ε²`` for ``y < ε``, 1 beyond."""
    if y >= eps:
        return 1.0
    return 2.0 * y / eps - y * y / (eps * eps)


@njit(cache=True)
def smooth_friction_f1_over_x(y, eps):
    """``f₁(y)/y`` (1/m), finite at ``y = 0`` (``2/ε``)."""
    if y >= eps:
        return 1.0 / y
    return 2.0 / eps - y / (eps * eps)


@njit(cache=True)
def tangent_basis(n):
    """Orthonormal (3, 2) basis of the plane orthogonal to the nonzero vector ``n``."""
    nh = n / np.sqrt(n @ n)
    a = np.zeros(3)
    k = np.argmin(np.abs(nh))
    a[k] = 1.0
    t0 = np.cross(nh, a)
    t0 /= np.sqrt(t0 @ t0)
    t1 = np.cross(nh, t0)
    T = np.empty((3, 2))
    T[:, 0] = t0
    T[:, 1] = t1
    return T


@njit(cache=True)
def _segment_parameter(p, e0, e1):
    e = e1 - e0
    return ((p - e0) @ e) / (e @ e)


@njit(cache=True)
def closest_point_weights(x, kind, v, dtype):
    """Closest-point weights of one collision pair.

    Parameters
    ----------
    x : (n, 3) float64
        Positions, in m.
    kind : int
        ``KIND_VV … KIND_PV`` (:mod:`toolphys.kernels.collisions`).
    v : (4,) int64
        The pair's vertex ids (−1 padded).
    dtype : int
        Edge–edge distance type (``EE_AUTO`` to classify here); unused for other kinds.

    Returns
    -------
    (4,) float64
        ``w`` with ``Σ_i w_i x[v_i]`` the pair's relative position (module docstring).

    Notes
    -----
    The point–plane barycentrics ``β₁, β₂`` (``p − t0 = β₁ (t1 − t0) + β₂ (t2 − t0) + γ n``)
    and the ``EA_EB`` parameters (``eb0 − ea0 = s (ea1 − ea0) − t (eb1 − eb0) + γ n``) are
    :func:`toolphys.kernels.distance.affine_projection.plane_coordinates` of
    ``w = b1 u + b2 v + γ n``, Cramer's rule with the normal ``n = u × v``,
    ``b1 = ((w × v)·n)/(n·n)``, ``b2 = ((u × w)·n)/(n·n)``: ``(β₁, β₂) = (b1, b2)`` for
    ``w, u, v = p − t0, t1 − t0, t2 − t0`` and ``(s, −t)`` for ``eb0 − ea0, ea1 − ea0,
    eb1 − eb0``. It is the projection of the typed point–plane and line–line distances,
    accurate for slivers and nearly parallel edges, where the Gram normal equations cancel.
    """
    w = np.zeros(4)
    if kind == KIND_VV:
        w[0] = 1.0
        w[1] = -1.0
    elif kind == KIND_EV:
        a = _segment_parameter(x[v[0]], x[v[1]], x[v[2]])
        w[0] = 1.0
        w[1] = -(1.0 - a)
        w[2] = -a
    elif kind == KIND_FV:
        b1, b2, _ = plane_coordinates(x[v[0]] - x[v[1]], x[v[2]] - x[v[1]], x[v[3]] - x[v[1]])
        w[0] = 1.0
        w[1] = -(1.0 - b1 - b2)
        w[2] = -b1
        w[3] = -b2
    elif kind == KIND_EE:
        ea0 = x[v[0]]
        ea1 = x[v[1]]
        eb0 = x[v[2]]
        eb1 = x[v[3]]
        t = edge_edge_distance_type(ea0, ea1, eb0, eb1) if dtype == EE_AUTO else dtype
        if t == EE_EA_EB:
            # eb0 − ea0 = s (ea1 − ea0) − t (eb1 − eb0) + γ n at the lines' closest points
            s, mt, _ = plane_coordinates(eb0 - ea0, ea1 - ea0, eb1 - eb0)
            tt = -mt
        elif t < 4:
            s = float(t // 2)
            tt = float(t % 2)
        elif t < 6:
            tt = float(t - 4)
            s = _segment_parameter(x[v[2 + t - 4]], ea0, ea1)
        else:
            s = float(t - 6)
            tt = _segment_parameter(x[v[t - 6]], eb0, eb1)
        w[0] = 1.0 - s
        w[1] = s
        w[2] = -(1.0 - tt)
        w[3] = -tt
    else:
        w[0] = 1.0
    return w


@njit(cache=True)
def lagged_friction_data(x_prev, kinds, verts, dtypes, eps_x, weights, plane_z, dhat2, kappa):
    """Normal force magnitudes λ (k,) in N (times each pair's merge weight), closest-point
    weights (k, 4) and tangent bases (k, 3, 2), all at ``x_prev`` (m), for stiffness ``kappa``."""
    k = kinds.shape[0]
    lam = np.zeros(k)
    W = np.zeros((k, 4))
    T = np.zeros((k, 3, 2))
    for c in range(k):
        kind = kinds[c]
        v = verts[c]
        d2 = collision_distance(x_prev, kind, v, dtypes[c], plane_z)
        f = -kappa * weights[c] * barrier_first_derivative(d2, dhat2) * 2.0 * np.sqrt(d2)
        if kind == KIND_EE:
            f *= edge_edge_mollifier(x_prev[v[0]], x_prev[v[1]], x_prev[v[2]], x_prev[v[3]], eps_x[c])
        lam[c] = f
        w = closest_point_weights(x_prev, kind, v, dtypes[c])
        W[c] = w
        if kind == KIND_PV:
            n = table_plane(plane_z)[1]
        else:
            n = np.zeros(3)
            for i in range(KIND_SIZE[kind]):
                n += w[i] * x_prev[v[i]]
        T[c] = tangent_basis(n)
    return lam, W, T


@njit(cache=True)
def _tangential_displacement(x, x_prev, kind, v, w, T):
    du = np.zeros(3)
    for i in range(KIND_SIZE[kind]):
        du += w[i] * (x[v[i]] - x_prev[v[i]])
    return T.T @ du


@njit(cache=True)
def friction_potential(x, x_prev, kinds, verts, lam, W, T, mu, eps):
    """``D(x) = Σ_k μ λ_k f₀(‖u_k‖)`` in J (m·N)."""
    total = 0.0
    for c in range(kinds.shape[0]):
        u = _tangential_displacement(x, x_prev, kinds[c], verts[c], W[c], T[c])
        total += mu * lam[c] * smooth_friction_f0(np.sqrt(u @ u), eps)
    return total


@njit(cache=True)
def friction_potential_gradient(x, x_prev, kinds, verts, lam, W, T, mu, eps):
    """``∂D/∂x`` (3n,) in N: ``∂D/∂x_i = w_i T μλ (f₁(y)/y) u``."""
    grad = np.zeros(3 * x.shape[0])
    for c in range(kinds.shape[0]):
        kind = kinds[c]
        v = verts[c]
        u = _tangential_displacement(x, x_prev, kind, v, W[c], T[c])
        y = np.sqrt(u @ u)
        g3 = T[c] @ (mu * lam[c] * smooth_friction_f1_over_x(y, eps) * u)
        for i in range(KIND_SIZE[kind]):
            for a in range(3):
                grad[3 * v[i] + a] += W[c, i] * g3[a]
    return grad


@njit(cache=True)
def friction_potential_hessian(x, x_prev, kinds, verts, lam, W, T, mu, eps):
    """COO triplets ``(rows, cols, vals)`` of ``∂²D/∂x²`` (N/m), PSD by construction:
    ``∂²D/∂x_i∂x_j = w_i w_j T H_u Tᵀ``, ``H_u = μλ[(f₁/y) I + (f₂y − f₁)/y³ u uᵀ]``."""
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
        u = _tangential_displacement(x, x_prev, kind, v, W[c], T[c])
        y = np.sqrt(u @ u)
        Hu = smooth_friction_f1_over_x(y, eps) * np.eye(2)
        if y > 0.0:
            if y < eps:
                Hu -= np.outer(u, u) / (eps * eps * y)
            else:
                Hu -= np.outer(u, u) / (y * y * y)
        H3 = mu * lam[c] * (T[c] @ Hu @ T[c].T)
        size = KIND_SIZE[kind]
        for i in range(size):
            for a in range(3):
                for j in range(size):
                    for b in range(3):
                        rows[n] = 3 * v[i] + a
                        cols[n] = 3 * v[j] + b
                        vals[n] = W[c, i] * W[c, j] * H3[a, b]
                        n += 1
    return rows, cols, vals
