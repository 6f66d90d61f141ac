"""Whole-mesh checks at one configuration: the minimum distance and whether anything intersects.

``minimum_distance`` is ``min(√d²)`` (m) over the point–triangle and edge–edge candidates and
the plane vertices closer than a bound (:func:`toolphys.kernels.candidates.build_candidates`),
``d²`` the typed point–triangle / edge–edge distance (:mod:`toolphys.kernels.distance_type`) or
the point–plane distance to the table (:func:`toolphys.kernels.candidates.table_plane`), 0 for a
vertex below the table. ``has_intersections`` is whether an edge crosses a face it may collide
with (:func:`toolphys.kernels.intersection.segment_triangle_intersect` over the edge–face
candidates) or a plane vertex lies below the table (its signed distance is negative). Mesh
arrays as in :mod:`toolphys.kernels.candidates`.
"""

import numpy as np
from numba import njit

from .broad_phase import edge_boxes, face_boxes
from .candidates import (
    build_candidates,
    edge_face_candidates,
    plane_vertex_candidates,
    table_plane,
)
from .distance.point_plane import point_plane_distance, point_plane_signed_distance
from .distance_type import edge_edge_type_and_distance, point_triangle_type_and_distance
from .intersection import segment_triangle_intersect

__all__ = ["minimum_distance", "has_intersections"]


@njit(cache=True)
def minimum_distance(x, vertices, edges, faces, vertex_body, self_contact, plane_vertex,
                     plane_z, bound):
    """Smallest unsquared distance (m) over all point–triangle, edge–edge and point–plane pairs
    closer than ``bound`` (m); ``inf`` when there is none."""
    pt, ee, pv = build_candidates(x, vertices, edges, faces, vertex_body, self_contact,
                                  plane_vertex, plane_z, bound)
    best = np.inf
    origin, normal = table_plane(plane_z)
    for k in range(pv.shape[0]):
        p = x[pv[k]]
        if point_plane_signed_distance(p, origin, normal) > 0.0:
            best = min(best, point_plane_distance(p, origin, normal))
        else:
            best = 0.0
    for k in range(pt.shape[0]):
        f = pt[k, 1]
        best = min(best, point_triangle_type_and_distance(x[pt[k, 0]], x[faces[f, 0]], x[faces[f, 1]], x[faces[f, 2]])[1])
    for k in range(ee.shape[0]):
        a = ee[k, 0]
        b = ee[k, 1]
        best = min(best, edge_edge_type_and_distance(x[edges[a, 0]], x[edges[a, 1]], x[edges[b, 0]], x[edges[b, 1]])[1])
    if best >= bound * bound:
        return np.inf
    return np.sqrt(best)


@njit(cache=True)
def has_intersections(x, vertices, edges, faces, vertex_body, self_contact, plane_vertex, plane_z):
    """True when an edge crosses a face it shares no vertex with (of bodies that may collide),
    or a plane vertex lies below the plane ``z = plane_z``."""
    if plane_vertex_candidates(x, vertices, plane_vertex, plane_z, 0.0).shape[0] > 0:
        return True
    lo_e, hi_e = edge_boxes(x, edges, 0.0)
    lo_f, hi_f = face_boxes(x, faces, 0.0)
    ef = edge_face_candidates(lo_e, hi_e, lo_f, hi_f, edges, faces, vertex_body, self_contact)
    for k in range(ef.shape[0]):
        e0 = edges[ef[k, 0], 0]
        e1 = edges[ef[k, 0], 1]
        f = ef[k, 1]
        if segment_triangle_intersect(x[e0], x[e1], x[faces[f, 0]], x[faces[f, 1]], x[faces[f, 2]]):
            return True
    return False
