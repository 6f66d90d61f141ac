"""CCD over a collision mesh: the largest collision-free fraction of a linear step.

For the sweep ``x(t) = x0 + t (x1 − x0)``, ``t ∈ [0, 1]`` (m), the step size is the minimum over
the swept candidates (:func:`toolphys.kernels.candidates.build_swept_candidates`) of each pair's
conservative time of impact (:mod:`toolphys.kernels.ccd`): additive CCD for point–triangle and
edge–edge pairs, the exact point–plane time for each plane vertex against the table
(:func:`toolphys.kernels.candidates.table_plane`). Every fraction in ``[0, t]`` leaves each
candidate pair at least ``0.01 d₀`` apart (``d₀`` its distance at ``x0``); pairs outside the
candidates stay more than ``2·inflation`` apart along the sweep. Mesh arrays as in
:mod:`toolphys.kernels.candidates`.
"""

import numpy as np
from numba import njit

from .candidates import build_swept_candidates, table_plane
from .ccd import CONSERVATIVE_RESCALING, additive_ccd, point_plane_ccd

__all__ = ["collision_free_stepsize"]


@njit(cache=True)
def collision_free_stepsize(x0, x1, vertices, edges, faces, vertex_body, self_contact,
                            plane_vertex, plane_z, inflation):
    """Largest conservative step fraction in [0, 1] for the linear sweep ``x0 → x1`` (m).

    Candidates are pairs whose swept boxes, dilated by ``inflation`` (m), overlap; each gets
    :func:`toolphys.kernels.ccd.additive_ccd` (searching only below the best time so far),
    and each plane vertex :func:`toolphys.kernels.ccd.point_plane_ccd`.
    """
    pt, ee, pv = build_swept_candidates(x0, x1, vertices, edges, faces, vertex_body, self_contact,
                                        plane_vertex, inflation)
    t = 1.0
    origin, normal = table_plane(plane_z)
    for k in range(pv.shape[0]):
        t = min(t, point_plane_ccd(x0[pv[k]], x1[pv[k]], origin, normal))
    X0 = np.empty((4, 3))
    X1 = np.empty((4, 3))
    for k in range(pt.shape[0]):
        ids = (pt[k, 0], faces[pt[k, 1], 0], faces[pt[k, 1], 1], faces[pt[k, 1], 2])
        for i in range(4):
            X0[i] = x0[ids[i]]
            X1[i] = x1[ids[i]]
        t = min(t, additive_ccd(X0, X1, False, t, CONSERVATIVE_RESCALING))
    for k in range(ee.shape[0]):
        ids = (edges[ee[k, 0], 0], edges[ee[k, 0], 1], edges[ee[k, 1], 0], edges[ee[k, 1], 1])
        for i in range(4):
            X0[i] = x0[ids[i]]
            X1[i] = x1[ids[i]]
        t = min(t, additive_ccd(X0, X1, True, t, CONSERVATIVE_RESCALING))
    return t
