"""Conservative continuous collision detection over linear trajectories (additive CCD).

Additive CCD (Li, Kaufman, Jiang 2021; ipc-toolkit's ``additive_ccd``): after subtracting the
mean displacement of the pair's points, the pair's distance can shrink by at most
``L = max |Δp| + max |Δq|`` (the largest displacements of the two primitives) per unit of step,
so it cannot fall below ``(1 − s) d`` before the step fraction ``s d / L``. The kernel advances
by such safe fractions, re-measuring the exact distance each time, until the distance drops
below the gap ``g = (1 − s) d₀`` or the step ends.

Rule (the guarantee), with ``s = conservative_rescaling = 0.9`` (default) and ``d₀`` the pair's
initial distance: at a returned fraction ``t < 1`` the pair is at least ``(1 − s) d₀ = 0.1 d₀``
apart, and at every fraction in ``[0, t]`` (``t = 1`` included) at least
``(1 − s)² d₀ = 0.01 d₀`` apart, so never touching. ``t = 1.0`` means the whole step is safe.
An initial distance of 0 returns 0. Works at any speed: a fast tangential sweep just takes more
(cheap) iterations; at most ``MAX_ITERATIONS``, after which the time reached so far (safe) is
returned.

Point–plane: the exact linear time to reach the plane, scaled the same way,
``t = s h₀ / (−Δh)`` when the point approaches the plane, ``h₀`` its initial signed height
(:func:`toolphys.kernels.distance.point_plane.point_plane_signed_distance`).
"""

import numpy as np
from numba import njit

from .distance.point_plane import point_plane_signed_distance
from .distance_type import edge_edge_type_and_distance, point_triangle_type_and_distance

__all__ = [
    "CONSERVATIVE_RESCALING",
    "MAX_ITERATIONS",
    "point_triangle_ccd",
    "edge_edge_ccd",
    "point_plane_ccd",
    "additive_ccd",
]

CONSERVATIVE_RESCALING = 0.9
MAX_ITERATIONS = 1_000_000


@njit(cache=True)
def _pair_distance(X, is_edge_edge):
    if is_edge_edge:
        return edge_edge_type_and_distance(X[0], X[1], X[2], X[3])[1]
    return point_triangle_type_and_distance(X[0], X[1], X[2], X[3])[1]


@njit(cache=True)
def _norm(v):
    return np.sqrt(v @ v)


@njit(cache=True)
def additive_ccd(X0, X1, is_edge_edge, tmax, conservative_rescaling):
    """Conservative time of impact of a point–triangle or edge–edge pair.

    Parameters
    ----------
    X0, X1 : (4, 3) float64
        Positions (m) at the start and end of the step: ``[p, t0, t1, t2]`` or
        ``[ea0, ea1, eb0, eb1]``.
    is_edge_edge : bool
        Which of the two pair kinds ``X0`` holds.
    tmax : float
        Only impacts before this step fraction matter; returns ``tmax``-or-later as 1.0.
    conservative_rescaling : float
        ``s`` in (0, 1): the returned time leaves at least ``(1 − s) d₀`` of the initial
        distance.

    Returns
    -------
    float
        Step fraction in [0, 1]; 1.0 when no impact before ``tmax``.
    """
    dX = X1 - X0
    mean = np.zeros(3)
    for i in range(4):
        mean += dX[i]
    mean /= 4.0
    for i in range(4):
        dX[i] -= mean
    if is_edge_edge:
        L = max(_norm(dX[0]), _norm(dX[1])) + max(_norm(dX[2]), _norm(dX[3]))
    else:
        L = _norm(dX[0]) + max(_norm(dX[1]), max(_norm(dX[2]), _norm(dX[3])))
    if L == 0.0:
        return 1.0
    d = np.sqrt(_pair_distance(X0, is_edge_edge))
    if d == 0.0:
        return 0.0
    gap = (1.0 - conservative_rescaling) * d
    X = X0.copy()
    toi = 0.0
    for _ in range(MAX_ITERATIONS):
        lower_bound = conservative_rescaling * d / L
        X = X0 + (toi + lower_bound) * dX
        d = np.sqrt(_pair_distance(X, is_edge_edge))
        if toi > 0.0 and d < gap:
            return toi
        toi += lower_bound
        if toi >= tmax:
            return 1.0
    return toi


@njit(cache=True)
def _stack(a, b, c, d):
    X = np.empty((4, 3))
    X[0] = a
    X[1] = b
    X[2] = c
    X[3] = d
    return X


@njit(cache=True)
def point_triangle_ccd(p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1):
    """Conservative time of impact in [0, 1] of point ``p`` and triangle ``t0 t1 t2`` moving
    linearly from the ``_t0`` to the ``_t1`` positions (m); 1.0 when there is none."""
    return additive_ccd(
        _stack(p_t0, t0_t0, t1_t0, t2_t0),
        _stack(p_t1, t0_t1, t1_t1, t2_t1),
        False,
        1.0,
        CONSERVATIVE_RESCALING,
    )


@njit(cache=True)
def edge_edge_ccd(ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1):
    """Conservative time of impact in [0, 1] of edges ``ea`` and ``eb`` moving linearly from
    the ``_t0`` to the ``_t1`` positions (m); 1.0 when there is none."""
    return additive_ccd(
        _stack(ea0_t0, ea1_t0, eb0_t0, eb1_t0),
        _stack(ea0_t1, ea1_t1, eb0_t1, eb1_t1),
        True,
        1.0,
        CONSERVATIVE_RESCALING,
    )


@njit(cache=True)
def point_plane_ccd(p_t0, p_t1, origin, normal):
    """Conservative time of impact in [0, 1] of a point moving ``p_t0 → p_t1`` (m) with the
    static plane through ``origin`` with normal ``normal`` (the side ``normal`` points to is
    free): ``s h₀ / (−Δh)`` capped at 1, ``h`` the signed height; 0 when ``h₀ ≤ 0``."""
    h0 = point_plane_signed_distance(p_t0, origin, normal)
    dh = ((p_t1 - p_t0) @ normal) / np.sqrt(normal @ normal)
    if h0 <= 0.0:
        return 0.0
    if dh >= 0.0:
        return 1.0
    t = CONSERVATIVE_RESCALING * h0 / (-dh)
    return min(t, 1.0)
