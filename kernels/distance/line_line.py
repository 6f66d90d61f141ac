"""Squared distance between the infinite lines through ``ea0, ea1`` and ``eb0, eb1``.

``d = min_{s,t} ‖ea0 + s(ea1 − ea0) − eb0 − t(eb1 − eb0)‖² = ((ea0 − eb0)·n)² / ‖n‖²`` with
``n = (ea1 − ea0) × (eb1 − eb0)`` (m²); gradient (12,) and Hessian (12, 12) over
``[ea0, ea1, eb0, eb1]``. The ``EA_EB`` branch of the edge–edge distance. Computed not by that
formula (first order in the rounding of ``n``) but as the squared norm of the residual at
``(s, t)`` from Cramer's rule with ``n``, projected onto ``n`` to drop its rounding
(:mod:`.affine_projection`): accurate for nearly parallel lines; undefined
(ZeroDivisionError) for exactly parallel ones.
"""

import numpy as np
from numba import njit

from .affine_projection import (
    affine_projection_distance,
    affine_projection_distance_gradient,
    affine_projection_distance_hessian,
)

__all__ = ["line_line_distance", "line_line_distance_gradient", "line_line_distance_hessian"]

_C0 = np.array([1.0, 0.0, -1.0, 0.0])
_D = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])


@njit(cache=True)
def _stack(ea0, ea1, eb0, eb1):
    X = np.empty((4, 3))
    X[0] = ea0
    X[1] = ea1
    X[2] = eb0
    X[3] = eb1
    return X


@njit(cache=True)
def line_line_distance(ea0, ea1, eb0, eb1):
    """Squared distance (m²) between the two lines."""
    return affine_projection_distance(_stack(ea0, ea1, eb0, eb1), _C0, _D)


@njit(cache=True)
def line_line_distance_gradient(ea0, ea1, eb0, eb1):
    """Gradient (12,) of :func:`line_line_distance` over ``[ea0, ea1, eb0, eb1]``."""
    return affine_projection_distance_gradient(_stack(ea0, ea1, eb0, eb1), _C0, _D)


@njit(cache=True)
def line_line_distance_hessian(ea0, ea1, eb0, eb1):
    """Hessian (12, 12) of :func:`line_line_distance`."""
    return affine_projection_distance_hessian(_stack(ea0, ea1, eb0, eb1), _C0, _D)
