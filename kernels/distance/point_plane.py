"""Point–plane distances.

* ``point_plane_distance(p, origin, normal) = ((p − origin)·n)² / ‖n‖²`` (m²), the table
  plane; gradient (3,) and Hessian (3, 3) with respect to ``p`` only (the plane is static).
  ``point_plane_signed_distance = (p − origin)·n / ‖n‖`` (m), positive on the side ``n`` points
  to: which side of the table a point is on (ipc-toolkit's ``signed/point_plane``).
* ``point_triangle_plane_distance(p, t0, t1, t2)``: distance to the plane through a triangle,
  the ``P_T`` branch of the point–triangle distance; gradient (12,) and Hessian (12, 12) over
  ``[p, t0, t1, t2]``. ``d = ‖r‖²`` for the residual ``r = w − b1 u − b2 v`` at the
  barycentrics ``b1 = ((w × v)·n)/(n·n)``, ``b2 = ((u × w)·n)/(n·n)`` (``u = t1 − t0``,
  ``v = t2 − t0``, ``w = p − t0``, ``n = u × v``), projected onto ``n`` to drop its rounding
  (:mod:`.affine_projection`): equal to ``(w·n)²/(n·n)`` but accurate for slivers; undefined
  (ZeroDivisionError) for a degenerate triangle, ``n = 0``.
"""

import numpy as np
from numba import njit

from .affine_projection import (
    affine_projection_distance,
    affine_projection_distance_gradient,
    affine_projection_distance_hessian,
)

__all__ = [
    "point_plane_signed_distance",
    "point_plane_distance",
    "point_plane_distance_gradient",
    "point_plane_distance_hessian",
    "point_triangle_plane_distance",
    "point_triangle_plane_distance_gradient",
    "point_triangle_plane_distance_hessian",
]

_C0 = np.array([1.0, -1.0, 0.0, 0.0])
_D = np.array([[0.0, 0.0], [1.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])


@njit(cache=True)
def point_plane_signed_distance(p, origin, normal):
    """``(p − origin)·n / ‖n‖`` in m, positive on the side ``normal`` points to."""
    return ((p - origin) @ normal) / np.sqrt(normal @ normal)


@njit(cache=True)
def point_plane_distance(p, origin, normal):
    """``((p − origin)·n)² / ‖n‖²`` in m² (``normal`` need not be unit)."""
    s = (p - origin) @ normal
    return s * s / (normal @ normal)


@njit(cache=True)
def point_plane_distance_gradient(p, origin, normal):
    """``2 ((p − origin)·n) n / ‖n‖²`` (3,), in m."""
    return 2.0 * ((p - origin) @ normal) / (normal @ normal) * normal


@njit(cache=True)
def point_plane_distance_hessian(p, origin, normal):
    """``2 n nᵀ / ‖n‖²`` (3, 3)."""
    return 2.0 * np.outer(normal, normal) / (normal @ normal)


@njit(cache=True)
def _stack(p, t0, t1, t2):
    X = np.empty((4, 3))
    X[0] = p
    X[1] = t0
    X[2] = t1
    X[3] = t2
    return X


@njit(cache=True)
def point_triangle_plane_distance(p, t0, t1, t2):
    """Squared distance (m²) from ``p`` to the plane through ``t0, t1, t2``."""
    return affine_projection_distance(_stack(p, t0, t1, t2), _C0, _D)


@njit(cache=True)
def point_triangle_plane_distance_gradient(p, t0, t1, t2):
    """Gradient (12,) of :func:`point_triangle_plane_distance` over ``[p, t0, t1, t2]``."""
    return affine_projection_distance_gradient(_stack(p, t0, t1, t2), _C0, _D)


@njit(cache=True)
def point_triangle_plane_distance_hessian(p, t0, t1, t2):
    """Hessian (12, 12) of :func:`point_triangle_plane_distance`."""
    return affine_projection_distance_hessian(_stack(p, t0, t1, t2), _C0, _D)
