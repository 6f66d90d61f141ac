"""Squared edge–edge (segment–segment) distance with automatic closest-feature type.

By type (:mod:`toolphys.kernels.distance_type`): two end points → point–point; an end point
and the other edge's interior → point–line; ``EA_EB`` → line–line; in m². Gradient (12,) and
Hessian (12, 12) over ``[ea0, ea1, eb0, eb1]``. ``dtype = EE_AUTO`` (the default) chooses the
type with :func:`toolphys.kernels.distance_type.edge_edge_distance_type`: ``EA_EB`` whenever
the segments' closest points are both interior, also for nearly parallel edges; only edges
parallel to within ``‖ua × ub‖² ≤ EDGE_EDGE_PARALLEL_TOLERANCE ‖ua‖²‖ub‖²`` (sin²θ ≤ 1e−14),
or with a zero-length edge, always get an end point type. The line–line distance is accurate
down to that tolerance (cross-product solve, :mod:`.affine_projection`: ≤ 1e−17 D² at
sin²θ = 1e−14), so the automatic distance equals the classifier's to rounding. Its Hessian
grows like ``1 + d/(ℓ² sin²θ)`` near parallel (ℓ the edge lengths), which the barrier's
edge–edge mollifier (:mod:`.edge_edge_mollifier`, ∝ sin²θ there) offsets.
"""

import numpy as np
from numba import njit

from ..distance_type import EE_AUTO, EE_EA_EB, edge_edge_distance_type
from .embedding import embed_gradient, embed_hessian
from .line_line import line_line_distance, line_line_distance_gradient, line_line_distance_hessian
from .point_line import (
    point_line_distance,
    point_line_distance_gradient,
    point_line_distance_hessian,
)
from .point_point import (
    point_point_distance,
    point_point_distance_gradient,
    point_point_distance_hessian,
)

__all__ = ["edge_edge_distance", "edge_edge_distance_gradient", "edge_edge_distance_hessian"]

# EA0_EB0, EA0_EB1, EA1_EB0, EA1_EB1: slots of the two end points
_PP_SLOTS = np.array([[0, 2], [0, 3], [1, 2], [1, 3]])
# EA_EB0, EA_EB1, EA0_EB, EA1_EB: slots of [point, line start, line end]
_PL_SLOTS = np.array([[2, 0, 1], [3, 0, 1], [0, 2, 3], [1, 2, 3]])


@njit(cache=True)
def _point(ea0, ea1, eb0, eb1, k):
    if k == 0:
        return ea0
    if k == 1:
        return ea1
    if k == 2:
        return eb0
    return eb1


@njit(cache=True)
def _resolve(ea0, ea1, eb0, eb1, dtype):
    return edge_edge_distance_type(ea0, ea1, eb0, eb1) if dtype == EE_AUTO else dtype


@njit(cache=True)
def edge_edge_distance(ea0, ea1, eb0, eb1, dtype=EE_AUTO):
    """Squared distance (m²) between segments ``ea0 ea1`` and ``eb0 eb1``."""
    t = _resolve(ea0, ea1, eb0, eb1, dtype)
    if t < 4:
        s = _PP_SLOTS[t]
        return point_point_distance(_point(ea0, ea1, eb0, eb1, s[0]), _point(ea0, ea1, eb0, eb1, s[1]))
    if t < EE_EA_EB:
        s = _PL_SLOTS[t - 4]
        return point_line_distance(
            _point(ea0, ea1, eb0, eb1, s[0]),
            _point(ea0, ea1, eb0, eb1, s[1]),
            _point(ea0, ea1, eb0, eb1, s[2]),
        )
    return line_line_distance(ea0, ea1, eb0, eb1)


@njit(cache=True)
def edge_edge_distance_gradient(ea0, ea1, eb0, eb1, dtype=EE_AUTO):
    """Gradient (12,) of :func:`edge_edge_distance` over ``[ea0, ea1, eb0, eb1]``, in m."""
    t = _resolve(ea0, ea1, eb0, eb1, dtype)
    if t < 4:
        s = _PP_SLOTS[t]
        g = point_point_distance_gradient(
            _point(ea0, ea1, eb0, eb1, s[0]), _point(ea0, ea1, eb0, eb1, s[1])
        )
        return embed_gradient(g, s, 4)
    if t < EE_EA_EB:
        s = _PL_SLOTS[t - 4]
        g = point_line_distance_gradient(
            _point(ea0, ea1, eb0, eb1, s[0]),
            _point(ea0, ea1, eb0, eb1, s[1]),
            _point(ea0, ea1, eb0, eb1, s[2]),
        )
        return embed_gradient(g, s, 4)
    return line_line_distance_gradient(ea0, ea1, eb0, eb1)


@njit(cache=True)
def edge_edge_distance_hessian(ea0, ea1, eb0, eb1, dtype=EE_AUTO):
    """Hessian (12, 12) of :func:`edge_edge_distance` over ``[ea0, ea1, eb0, eb1]``."""
    t = _resolve(ea0, ea1, eb0, eb1, dtype)
    if t < 4:
        s = _PP_SLOTS[t]
        H = point_point_distance_hessian(
            _point(ea0, ea1, eb0, eb1, s[0]), _point(ea0, ea1, eb0, eb1, s[1])
        )
        return embed_hessian(H, s, 4)
    if t < EE_EA_EB:
        s = _PL_SLOTS[t - 4]
        H = point_line_distance_hessian(
            _point(ea0, ea1, eb0, eb1, s[0]),
            _point(ea0, ea1, eb0, eb1, s[1]),
            _point(ea0, ea1, eb0, eb1, s[2]),
        )
        return embed_hessian(H, s, 4)
    return line_line_distance_hessian(ea0, ea1, eb0, eb1)
