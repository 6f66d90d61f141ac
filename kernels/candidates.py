"""Candidates: primitive pairs the broad phase cannot rule out (ipc-toolkit's ``Candidates``).

A collision mesh is passed as arrays over the full vertex array ``x`` (n, 3) in m:
``vertices`` (V,) the vertices on a face or edge, ``edges`` (E, 2), ``faces`` (F, 3),
``vertex_body`` (n,), ``self_contact`` (bodies,) bool, ``plane_vertex`` (n,) bool (the vertex
may touch the table plane ``z = plane_z``).

Two primitives may collide when they share no vertex and belong to different bodies or to one
body with self-contact. Candidate kinds, each (k, 2) int64 unless said otherwise:

* point–triangle ``[vertex id, face index]`` and edge–edge ``[edge a, edge b]`` (a < b): their
  axis-aligned boxes (:mod:`toolphys.kernels.broad_phase`) overlap;
* edge–face ``[edge index, face index]``, for the intersection test;
* plane–vertex (k,) vertex ids: plane vertices whose signed height above the table,
  :func:`toolphys.kernels.distance.point_plane.point_plane_signed_distance` with the plane of
  :func:`table_plane`, is below a distance.

:func:`build_candidates` finds every pair closer than a distance ``d`` (m): vertex boxes
dilated by ``d``, face boxes exact, edge boxes by ``d/2`` each (two boxes closer than their
dilations overlap). :func:`build_swept_candidates` finds every pair whose boxes over the
linear sweep ``x0 → x1``, each dilated by ``inflation`` (m), overlap, and every plane vertex.
"""

import numpy as np
from numba import njit

from .broad_phase import (
    edge_boxes,
    face_boxes,
    spatial_hash_pairs,
    suggest_cell_size,
    swept_edge_boxes,
    swept_face_boxes,
    swept_vertex_boxes,
    vertex_boxes,
)
from .distance.point_plane import point_plane_signed_distance

__all__ = [
    "table_plane",
    "allowed_pair",
    "point_triangle_candidates",
    "edge_edge_candidates",
    "edge_face_candidates",
    "plane_vertex_candidates",
    "build_candidates",
    "build_swept_candidates",
]


@njit(cache=True)
def table_plane(plane_z):
    """``(origin, normal)`` of the table ``z = plane_z`` (m): ``(0, 0, plane_z)`` and the unit
    ``+z``, the free side."""
    return np.array([0.0, 0.0, plane_z]), np.array([0.0, 0.0, 1.0])


@njit(cache=True)
def allowed_pair(body_a, body_b, self_contact):
    """Two primitives of bodies ``body_a`` and ``body_b`` may collide."""
    return body_a != body_b or self_contact[body_a]


@njit(cache=True)
def point_triangle_candidates(lo_v, hi_v, lo_f, hi_f, vertices, faces, vertex_body, self_contact):
    """(k, 2) ``[vertex id, face index]`` pairs whose boxes overlap, excluding a face's own
    vertices and pairs of one body without self-contact."""
    cell = max(suggest_cell_size(lo_v, hi_v), suggest_cell_size(lo_f, hi_f))
    pairs = spatial_hash_pairs(lo_v, hi_v, lo_f, hi_f, cell, False)
    out = np.empty((pairs.shape[0], 2), dtype=np.int64)
    m = 0
    for k in range(pairs.shape[0]):
        v = vertices[pairs[k, 0]]
        f = pairs[k, 1]
        if v == faces[f, 0] or v == faces[f, 1] or v == faces[f, 2]:
            continue
        if not allowed_pair(vertex_body[v], vertex_body[faces[f, 0]], self_contact):
            continue
        out[m, 0] = v
        out[m, 1] = f
        m += 1
    return out[:m]


@njit(cache=True)
def edge_edge_candidates(lo_e, hi_e, edges, vertex_body, self_contact):
    """(k, 2) ``[edge a, edge b]`` pairs (a < b) whose boxes overlap, excluding edges that share
    a vertex and pairs of one body without self-contact."""
    pairs = spatial_hash_pairs(lo_e, hi_e, lo_e, hi_e, suggest_cell_size(lo_e, hi_e), True)
    out = np.empty((pairs.shape[0], 2), dtype=np.int64)
    m = 0
    for k in range(pairs.shape[0]):
        a = pairs[k, 0]
        b = pairs[k, 1]
        a0 = edges[a, 0]
        a1 = edges[a, 1]
        b0 = edges[b, 0]
        b1 = edges[b, 1]
        if a0 == b0 or a0 == b1 or a1 == b0 or a1 == b1:
            continue
        if not allowed_pair(vertex_body[a0], vertex_body[b0], self_contact):
            continue
        out[m, 0] = a
        out[m, 1] = b
        m += 1
    return out[:m]


@njit(cache=True)
def edge_face_candidates(lo_e, hi_e, lo_f, hi_f, edges, faces, vertex_body, self_contact):
    """(k, 2) ``[edge index, face index]`` pairs whose boxes overlap, excluding an edge and a
    face that share a vertex and pairs of one body without self-contact."""
    cell = max(suggest_cell_size(lo_e, hi_e), suggest_cell_size(lo_f, hi_f))
    pairs = spatial_hash_pairs(lo_e, hi_e, lo_f, hi_f, cell, False)
    out = np.empty((pairs.shape[0], 2), dtype=np.int64)
    m = 0
    for k in range(pairs.shape[0]):
        e = pairs[k, 0]
        f = pairs[k, 1]
        e0 = edges[e, 0]
        e1 = edges[e, 1]
        f0 = faces[f, 0]
        f1 = faces[f, 1]
        f2 = faces[f, 2]
        if e0 == f0 or e0 == f1 or e0 == f2 or e1 == f0 or e1 == f1 or e1 == f2:
            continue
        if not allowed_pair(vertex_body[e0], vertex_body[f0], self_contact):
            continue
        out[m, 0] = e
        out[m, 1] = f
        m += 1
    return out[:m]


@njit(cache=True)
def plane_vertex_candidates(x, vertices, plane_vertex, plane_z, distance):
    """(k,) ids, in the order of ``vertices``, of the plane vertices less than ``distance`` (m)
    above the table (signed: a vertex below it is always one)."""
    origin, normal = table_plane(plane_z)
    out = np.empty(vertices.shape[0], dtype=np.int64)
    m = 0
    for k in range(vertices.shape[0]):
        v = vertices[k]
        if plane_vertex[v] and point_plane_signed_distance(x[v], origin, normal) < distance:
            out[m] = v
            m += 1
    return out[:m]


@njit(cache=True)
def build_candidates(x, vertices, edges, faces, vertex_body, self_contact, plane_vertex, plane_z,
                     distance):
    """Every pair that may be closer than ``distance`` (m) at ``x``: point–triangle (k, 2),
    edge–edge (k, 2) and plane–vertex (k,) candidates."""
    lo_v, hi_v = vertex_boxes(x, vertices, distance)
    lo_f, hi_f = face_boxes(x, faces, 0.0)
    lo_e, hi_e = edge_boxes(x, edges, 0.5 * distance)
    pt = point_triangle_candidates(lo_v, hi_v, lo_f, hi_f, vertices, faces, vertex_body, self_contact)
    ee = edge_edge_candidates(lo_e, hi_e, edges, vertex_body, self_contact)
    pv = plane_vertex_candidates(x, vertices, plane_vertex, plane_z, distance)
    return pt, ee, pv


@njit(cache=True)
def build_swept_candidates(x0, x1, vertices, edges, faces, vertex_body, self_contact, plane_vertex,
                           inflation):
    """Every pair whose boxes over the sweep ``x0 → x1`` (m), dilated by ``inflation`` (m),
    overlap: point–triangle (k, 2) and edge–edge (k, 2) candidates; and every plane vertex
    (k,), whose exact point–plane CCD costs less than a box test."""
    lo_v, hi_v = swept_vertex_boxes(x0, x1, vertices, inflation)
    lo_f, hi_f = swept_face_boxes(x0, x1, faces, inflation)
    lo_e, hi_e = swept_edge_boxes(x0, x1, edges, inflation)
    pt = point_triangle_candidates(lo_v, hi_v, lo_f, hi_f, vertices, faces, vertex_body, self_contact)
    ee = edge_edge_candidates(lo_e, hi_e, edges, vertex_body, self_contact)
    pv = vertices[plane_vertex[vertices]]
    return pt, ee, pv
