"""Collisions: the active set built from candidates, and each collision's squared distance.

A collision set (ipc-toolkit's ``NormalCollisions``) holds, per active pair, its ``kind``,
up to four vertex ids ``verts`` (−1 padded), the edge–edge distance type ``dtype``, the
mollifier threshold ``eps_x`` (m⁴) and the weight ``weights``:

* ``KIND_VV`` ``[p, q]``: point–point; ``KIND_EV`` ``[p, e0, e1]``: point–line;
* ``KIND_FV`` ``[p, t0, t1, t2]``: point–triangle plane;
* ``KIND_EE`` ``[ea0, ea1, eb0, eb1]``: edge–edge, mollified: ``m(x) b(d²)``;
* ``KIND_PV`` ``[p]``: point–table plane, ``d² = ((p − o)·n)²`` with the table's origin ``o``
  and unit normal ``n`` (:func:`toolphys.kernels.candidates.table_plane`).

Each squared distance (m²), its gradient (3·size,) and Hessian (3·size, 3·size) over the
collision's vertices are the :mod:`toolphys.kernels.distance` kernels of its kind.

As in ipc-toolkit, point–triangle and edge–edge candidates within ``d̂`` are classified by
their closest features and merged: a vertex nearest to an edge shared by two faces gives one
``EV`` pair of weight 2. The weights make the barrier potential
(:mod:`toolphys.kernels.barrier_potential`) exactly IPC's sum over all point–triangle and
edge–edge pairs (Li et al. 2020, eq. 5). Edge–edge pairs nearer to parallel than the mollifier
threshold ``eps_x = 1e−3 ‖ea0 − ea1‖² ‖eb0 − eb1‖²`` (rest lengths) stay ``EE`` with the
distance type chosen at each evaluation. Mesh arrays as in :mod:`toolphys.kernels.candidates`;
``edge_rest_length2`` (E,) m².
"""

import numpy as np
from numba import njit, types
from numba.typed import Dict

from .candidates import build_candidates, table_plane
from .distance.edge_edge import (
    edge_edge_distance,
    edge_edge_distance_gradient,
    edge_edge_distance_hessian,
)
from .distance.edge_edge_mollifier import edge_edge_cross_squarednorm
from .distance.point_line import (
    point_line_distance,
    point_line_distance_gradient,
    point_line_distance_hessian,
)
from .distance.point_plane import (
    point_plane_distance,
    point_plane_distance_gradient,
    point_plane_distance_hessian,
    point_triangle_plane_distance,
    point_triangle_plane_distance_gradient,
    point_triangle_plane_distance_hessian,
)
from .distance.point_point import (
    point_point_distance,
    point_point_distance_gradient,
    point_point_distance_hessian,
)
from .distance_type import (
    EE_AUTO,
    EE_EA_EB,
    PT_P_T,
    edge_edge_type_and_distance,
    point_triangle_type_and_distance,
)

__all__ = [
    "KIND_VV", "KIND_EV", "KIND_FV", "KIND_EE", "KIND_PV", "KIND_SIZE",
    "build_collisions",
    "collision_distance",
    "collision_distance_gradient",
    "collision_distance_hessian",
    "collision_distances",
]

KIND_VV, KIND_EV, KIND_FV, KIND_EE, KIND_PV = 0, 1, 2, 3, 4
KIND_SIZE = np.array([2, 3, 4, 4, 1])
_KEY_TYPE = types.UniTuple(types.int64, 4)


@njit(cache=True)
def _add(index, kinds, verts, dtypes, eps, weights, m, key, kind, v0, v1, v2, v3, dtype, eps_x):
    if key in index:
        weights[index[key]] += 1.0
        return m
    index[key] = m
    weights[m] = 1.0
    kinds[m] = kind
    verts[m, 0] = v0
    verts[m, 1] = v1
    verts[m, 2] = v2
    verts[m, 3] = v3
    dtypes[m] = dtype
    eps[m] = eps_x
    return m + 1


@njit(cache=True)
def build_collisions(x, vertices, edges, faces, vertex_body, self_contact, plane_vertex,
                     plane_z, dhat, edge_rest_length2):
    """Active collision set: every pair closer than ``dhat`` (m), merged by closest feature.

    Returns
    -------
    kinds (k,) int64, verts (k, 4) int64, dtypes (k,) int64, eps_x (k,) float64, weights (k,)
        See the module docstring; ``weights`` counts the candidates merged into each pair.
    """
    dhat2 = dhat * dhat
    pt, ee, pv = build_candidates(x, vertices, edges, faces, vertex_body, self_contact,
                                  plane_vertex, plane_z, dhat)
    cap = pt.shape[0] + ee.shape[0] + pv.shape[0]
    kinds = np.empty(cap, dtype=np.int64)
    verts = np.full((cap, 4), -1, dtype=np.int64)
    dtypes = np.full(cap, -1, dtype=np.int64)
    eps = np.zeros(cap)
    weights = np.zeros(cap)
    index = Dict.empty(key_type=_KEY_TYPE, value_type=types.int64)
    m = 0
    for k in range(pt.shape[0]):
        v = pt[k, 0]
        f = pt[k, 1]
        t = (faces[f, 0], faces[f, 1], faces[f, 2])
        p = x[v]
        t0 = x[t[0]]
        t1 = x[t[1]]
        t2 = x[t[2]]
        dtype, d2 = point_triangle_type_and_distance(p, t0, t1, t2)
        if d2 >= dhat2:
            continue
        if dtype < 3:
            w = t[dtype]
            m = _add(index, kinds, verts, dtypes, eps, weights, m, (KIND_VV, min(v, w), max(v, w), -1),
                     KIND_VV, v, w, -1, -1, -1, 0.0)
        elif dtype < PT_P_T:
            e0 = t[dtype - 3]
            e1 = t[(dtype - 2) % 3]
            m = _add(index, kinds, verts, dtypes, eps, weights, m, (KIND_EV, v, min(e0, e1), max(e0, e1)),
                     KIND_EV, v, e0, e1, -1, -1, 0.0)
        else:
            m = _add(index, kinds, verts, dtypes, eps, weights, m, (KIND_FV, v, f, -1),
                     KIND_FV, v, t[0], t[1], t[2], -1, 0.0)
    for k in range(ee.shape[0]):
        a = ee[k, 0]
        b = ee[k, 1]
        ids = (edges[a, 0], edges[a, 1], edges[b, 0], edges[b, 1])
        ea0 = x[ids[0]]
        ea1 = x[ids[1]]
        eb0 = x[ids[2]]
        eb1 = x[ids[3]]
        dtype, d2 = edge_edge_type_and_distance(ea0, ea1, eb0, eb1)
        if d2 >= dhat2:
            continue
        eps_x = 1e-3 * edge_rest_length2[a] * edge_rest_length2[b]
        if edge_edge_cross_squarednorm(ea0, ea1, eb0, eb1) < eps_x:
            m = _add(index, kinds, verts, dtypes, eps, weights, m, (KIND_EE, a, b, -1),
                     KIND_EE, ids[0], ids[1], ids[2], ids[3], EE_AUTO, eps_x)
        elif dtype == EE_EA_EB:
            m = _add(index, kinds, verts, dtypes, eps, weights, m, (KIND_EE, a, b, -1),
                     KIND_EE, ids[0], ids[1], ids[2], ids[3], EE_EA_EB, eps_x)
        elif dtype < 4:
            v = ids[dtype // 2]
            w = ids[2 + dtype % 2]
            m = _add(index, kinds, verts, dtypes, eps, weights, m, (KIND_VV, min(v, w), max(v, w), -1),
                     KIND_VV, v, w, -1, -1, -1, 0.0)
        else:
            # EA_EB0, EA_EB1: a point of b against edge a; EA0_EB, EA1_EB: a point of a against b
            if dtype < 6:
                v = ids[2 + dtype - 4]
                e0 = ids[0]
                e1 = ids[1]
            else:
                v = ids[dtype - 6]
                e0 = ids[2]
                e1 = ids[3]
            m = _add(index, kinds, verts, dtypes, eps, weights, m, (KIND_EV, v, min(e0, e1), max(e0, e1)),
                     KIND_EV, v, e0, e1, -1, -1, 0.0)
    for k in range(pv.shape[0]):
        kinds[m] = KIND_PV
        verts[m, 0] = pv[k]
        weights[m] = 1.0
        m += 1
    return kinds[:m].copy(), verts[:m].copy(), dtypes[:m].copy(), eps[:m].copy(), weights[:m].copy()


@njit(cache=True)
def collision_distance(x, kind, v, dtype, plane_z):
    """Squared distance (m²) of one collision (``kind``, vertex ids ``v`` (4,), ``dtype``)."""
    if kind == KIND_VV:
        return point_point_distance(x[v[0]], x[v[1]])
    if kind == KIND_EV:
        return point_line_distance(x[v[0]], x[v[1]], x[v[2]])
    if kind == KIND_FV:
        return point_triangle_plane_distance(x[v[0]], x[v[1]], x[v[2]], x[v[3]])
    if kind == KIND_EE:
        return edge_edge_distance(x[v[0]], x[v[1]], x[v[2]], x[v[3]], dtype)
    origin, normal = table_plane(plane_z)
    return point_plane_distance(x[v[0]], origin, normal)


@njit(cache=True)
def collision_distance_gradient(x, kind, v, dtype, plane_z):
    """Gradient (3·size,) of :func:`collision_distance` over the collision's vertices, in m."""
    if kind == KIND_VV:
        return point_point_distance_gradient(x[v[0]], x[v[1]])
    if kind == KIND_EV:
        return point_line_distance_gradient(x[v[0]], x[v[1]], x[v[2]])
    if kind == KIND_FV:
        return point_triangle_plane_distance_gradient(x[v[0]], x[v[1]], x[v[2]], x[v[3]])
    if kind == KIND_EE:
        return edge_edge_distance_gradient(x[v[0]], x[v[1]], x[v[2]], x[v[3]], dtype)
    origin, normal = table_plane(plane_z)
    return point_plane_distance_gradient(x[v[0]], origin, normal)


@njit(cache=True)
def collision_distance_hessian(x, kind, v, dtype, plane_z):
    """Hessian (3·size, 3·size) of :func:`collision_distance` (dimensionless)."""
    if kind == KIND_VV:
        return point_point_distance_hessian(x[v[0]], x[v[1]])
    if kind == KIND_EV:
        return point_line_distance_hessian(x[v[0]], x[v[1]], x[v[2]])
    if kind == KIND_FV:
        return point_triangle_plane_distance_hessian(x[v[0]], x[v[1]], x[v[2]], x[v[3]])
    if kind == KIND_EE:
        return edge_edge_distance_hessian(x[v[0]], x[v[1]], x[v[2]], x[v[3]], dtype)
    origin, normal = table_plane(plane_z)
    return point_plane_distance_hessian(x[v[0]], origin, normal)


@njit(cache=True)
def collision_distances(x, kinds, verts, dtypes, plane_z):
    """Squared distance (m²) of every collision, (k,)."""
    out = np.empty(kinds.shape[0])
    for c in range(kinds.shape[0]):
        out[c] = collision_distance(x, kinds[c], verts[c], dtypes[c], plane_z)
    return out
