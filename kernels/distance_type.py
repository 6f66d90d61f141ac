"""Closest-feature types of the point–edge, point–triangle and edge–edge distances.

The integer codes are ipc-toolkit's (``ipctk.PointEdgeDistanceType`` etc.), so a type computed
here can be compared with one from ipctk directly:

* point–edge: ``P_E0 = 0, P_E1 = 1, P_E = 2``;
* point–triangle: ``P_T0, P_T1, P_T2 = 0, 1, 2`` (a vertex), ``P_E0, P_E1, P_E2 = 3, 4, 5``
  (edges ``(t0, t1), (t1, t2), (t2, t0)``), ``P_T = 6`` (the interior);
* edge–edge: ``EA0_EB0 … EA1_EB1 = 0 … 3`` (two end points), ``EA_EB0 = 4, EA_EB1 = 5``,
  ``EA0_EB = 6, EA1_EB = 7`` (an end point and the other edge's interior), ``EA_EB = 8``.

``AUTO`` (3, 7, 9) asks a distance function to choose the type itself.

Rules: the ``*_type_and_distance`` functions compute one closest point on each primitive; the
squared distance (m²) is the distance between these two actual points of the closed primitives
(so never below the true minimum beyond rounding), and the type names the features they lie
on, so that the typed distance of :mod:`toolphys.kernels.distance` (point–point, point–line,
line–line, point–plane) is the same quantity to rounding (both sides solve for the closest
point with cross products, :func:`toolphys.kernels.distance.affine_projection.plane_coordinates`).

* Point–triangle, with ``u = t1 − t0``, ``v = t2 − t0``, ``w = p − t0``, ``n = u × v``. If
  ``n·n > TRIANGLE_DEGENERATE_TOLERANCE (u·u)(v·v)`` (sin² of the angle at ``t0`` above 1e−14),
  the projection's barycentric coordinates come from cross products,
  ``b1 = ((w × v)·n)/(n·n)``, ``b2 = ((u × w)·n)/(n·n)`` (the Gram normal equations cancel for
  slivers), and when ``b1, b2 ≥ 0``, ``b1 + b2 ≤ 1`` the type is ``P_T`` with distance
  ``‖w − b1 u − b2 v‖²``. That equals the plane formula ``(w·n)²/(n·n)`` but is second order
  in the rounding of ``n`` where the plane formula is first order (7e−11 L² off above a
  sliver, against 4e−16 L²). Otherwise the nearest of the three edges (first on ties), typed
  by its clamped parameter: exact when the projection is outside, and for a degenerate
  triangle at most its squared inradius too large, ``≤ n·n/(4 ℓ²) < 2.5e−15 ℓ²`` (ℓ its
  longest edge).
* Edge–edge, with ``u = ea1 − ea0``, ``v = eb1 − eb0``, ``w = ea0 − eb0``, ``n = u × v``: the
  robust segment–segment algorithm. ``s`` of the lines' closest points from cross products,
  ``s = (n·(v × w))/(n·n)``, clamped to [0, 1]; ``t`` minimising the distance for that ``s``;
  if ``t`` leaves (0, 1) it is clamped and ``s`` solved again for it and clamped. If the edges
  are parallel, ``n·n ≤ EDGE_EDGE_PARALLEL_TOLERANCE (u·u)(v·v)`` (sin²θ ≤ 1e−14), or one has
  zero length, the nearest of the four end point–segment pairs instead (first on ties): exact
  for parallel edges, at most ``sin²θ`` times the shorter edge's squared half length too large
  otherwise. The type follows from where ``s`` and ``t`` land: both inside (0, 1) ``EA_EB``
  (never for parallel edges), one inside an end point–edge type, neither two end points.

Both tolerances, 1e−14, sit two orders above the rounding of ``n·n`` relative to
``(u·u)(v·v)`` (≈ 4e−16): below them a triangle is treated as degenerate and two edges as
parallel, and the exact fallbacks above take over.
"""

from numba import njit

__all__ = [
    "PE_P_E0", "PE_P_E1", "PE_P_E", "PE_AUTO",
    "PT_P_T0", "PT_P_T1", "PT_P_T2", "PT_P_E0", "PT_P_E1", "PT_P_E2", "PT_P_T", "PT_AUTO",
    "EE_EA0_EB0", "EE_EA0_EB1", "EE_EA1_EB0", "EE_EA1_EB1", "EE_EA_EB0", "EE_EA_EB1",
    "EE_EA0_EB", "EE_EA1_EB", "EE_EA_EB", "EE_AUTO",
    "EDGE_EDGE_PARALLEL_TOLERANCE",
    "TRIANGLE_DEGENERATE_TOLERANCE",
    "point_edge_distance_type",
    "point_triangle_distance_type",
    "point_triangle_type_and_distance",
    "edge_edge_distance_type",
    "edge_edge_type_and_distance",
]

PE_P_E0, PE_P_E1, PE_P_E, PE_AUTO = 0, 1, 2, 3
PT_P_T0, PT_P_T1, PT_P_T2, PT_P_E0, PT_P_E1, PT_P_E2, PT_P_T, PT_AUTO = 0, 1, 2, 3, 4, 5, 6, 7
EE_EA0_EB0, EE_EA0_EB1, EE_EA1_EB0, EE_EA1_EB1 = 0, 1, 2, 3
EE_EA_EB0, EE_EA_EB1, EE_EA0_EB, EE_EA1_EB, EE_EA_EB, EE_AUTO = 4, 5, 6, 7, 8, 9
EDGE_EDGE_PARALLEL_TOLERANCE = 1e-14
TRIANGLE_DEGENERATE_TOLERANCE = 1e-14


@njit(cache=True)
def _dot_sub(a, b, c, d):
    """``(a − b)·(c − d)`` without temporaries."""
    return ((a[0] - b[0]) * (c[0] - d[0]) + (a[1] - b[1]) * (c[1] - d[1])
            + (a[2] - b[2]) * (c[2] - d[2]))


@njit(cache=True)
def _sub(a, b):
    """``a − b`` as a 3-tuple (no allocation)."""
    return a[0] - b[0], a[1] - b[1], a[2] - b[2]


@njit(cache=True)
def _dot(x, y):
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]


@njit(cache=True)
def _cross(x, y):
    """``x × y`` as a 3-tuple."""
    return x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]


@njit(cache=True)
def _segment_parameter(p, e0, e1):
    """``(p − e0)·(e1 − e0) / ‖e1 − e0‖²``, the line parameter of ``p``'s projection (0 for a
    zero-length edge)."""
    ee = _dot_sub(e1, e0, e1, e0)
    if ee <= 0.0:
        return 0.0
    return _dot_sub(p, e0, e1, e0) / ee


@njit(cache=True)
def _clamp01(x):
    return min(max(x, 0.0), 1.0)


@njit(cache=True)
def point_edge_distance_type(p, e0, e1):
    """Type (``P_E0``, ``P_E1`` or ``P_E``) of the closest point of segment ``e0 e1`` to ``p``."""
    alpha = _segment_parameter(p, e0, e1)
    if alpha <= 0.0:
        return PE_P_E0
    if alpha >= 1.0:
        return PE_P_E1
    return PE_P_E


@njit(cache=True)
def _clamped_segment_distance(p, e0, e1):
    """Squared distance (m²) from ``p`` to its closest point ``e0 + α(e1 − e0)``, α ∈ [0, 1]."""
    alpha = _clamp01(_segment_parameter(p, e0, e1))
    r0 = p[0] - e0[0] - alpha * (e1[0] - e0[0])
    r1 = p[1] - e0[1] - alpha * (e1[1] - e0[1])
    r2 = p[2] - e0[2] - alpha * (e1[2] - e0[2])
    return r0 * r0 + r1 * r1 + r2 * r2


@njit(cache=True)
def _point_triangle_edges(p, t0, t1, t2):
    """``(type, d²)`` of the nearest of the triangle's three edges (first one on ties)."""
    d0 = _clamped_segment_distance(p, t0, t1)
    d1 = _clamped_segment_distance(p, t1, t2)
    d2 = _clamped_segment_distance(p, t2, t0)
    if d0 <= d1 and d0 <= d2:
        pe = point_edge_distance_type(p, t0, t1)
        return (PT_P_E0 if pe == PE_P_E else (PT_P_T0 if pe == PE_P_E0 else PT_P_T1)), d0
    if d1 <= d2:
        pe = point_edge_distance_type(p, t1, t2)
        return (PT_P_E1 if pe == PE_P_E else (PT_P_T1 if pe == PE_P_E0 else PT_P_T2)), d1
    pe = point_edge_distance_type(p, t2, t0)
    return (PT_P_E2 if pe == PE_P_E else (PT_P_T2 if pe == PE_P_E0 else PT_P_T0)), d2


@njit(cache=True)
def point_triangle_type_and_distance(p, t0, t1, t2):
    """Closest-feature type and squared distance of a point and a triangle.

    Parameters
    ----------
    p, t0, t1, t2 : (3,) float64
        The point and the triangle's vertices, in m.

    Returns
    -------
    dtype : int
        ``P_T0 … P_T`` (see the module docstring).
    d2 : float
        ``‖p − q‖²`` in m² for the computed closest point ``q`` of the closed triangle.

    Notes
    -----
    With ``u = t1 − t0``, ``v = t2 − t0``, ``w = p − t0``, ``n = u × v``: if
    ``n·n > TRIANGLE_DEGENERATE_TOLERANCE (u·u)(v·v)``, ``b1 = ((w × v)·n)/(n·n)``,
    ``b2 = ((u × w)·n)/(n·n)`` and, when both are ≥ 0 with ``b1 + b2 ≤ 1``,
    ``q = t0 + b1 u + b2 v`` (type ``P_T``); else ``q`` is on the nearest edge.
    """
    u = _sub(t1, t0)
    v = _sub(t2, t0)
    w = _sub(p, t0)
    n = _cross(u, v)
    nn = _dot(n, n)
    if nn > TRIANGLE_DEGENERATE_TOLERANCE * _dot(u, u) * _dot(v, v):
        b1 = _dot(_cross(w, v), n) / nn
        b2 = _dot(_cross(u, w), n) / nn
        if b1 >= 0.0 and b2 >= 0.0 and b1 + b2 <= 1.0:
            r = (w[0] - b1 * u[0] - b2 * v[0], w[1] - b1 * u[1] - b2 * v[1],
                 w[2] - b1 * u[2] - b2 * v[2])
            return PT_P_T, _dot(r, r)
    return _point_triangle_edges(p, t0, t1, t2)


@njit(cache=True)
def point_triangle_distance_type(p, t0, t1, t2):
    """Type (``P_T0 … P_T``) of the closest point of triangle ``t0 t1 t2`` to ``p``."""
    return point_triangle_type_and_distance(p, t0, t1, t2)[0]


@njit(cache=True)
def _edge_edge_parameters(ea0, ea1, eb0, eb1):
    """Parameters ``(s, t)`` ∈ [0, 1]² of the computed closest points ``ea0 + s(ea1 − ea0)``
    and ``eb0 + t(eb1 − eb0)`` (algorithm in the module docstring)."""
    u = _sub(ea1, ea0)
    v = _sub(eb1, eb0)
    w = _sub(ea0, eb0)
    a, b, c, d, e = _dot(u, u), _dot(u, v), _dot(v, v), _dot(u, w), _dot(v, w)
    if a > 0.0 and c > 0.0:
        n = _cross(u, v)
        nn = _dot(n, n)
        if nn > EDGE_EDGE_PARALLEL_TOLERANCE * a * c:
            s = _clamp01(_dot(n, _cross(v, w)) / nn)
            t = (e + s * b) / c  # argmin over t of ‖w + s u − t v‖²
            if t <= 0.0:
                return _clamp01(-d / a), 0.0
            if t >= 1.0:
                return _clamp01((b - d) / a), 1.0
            return s, t
    # parallel (or a zero-length edge): the nearest of the four end point–segment pairs
    s, t = 0.0, _clamp01(_segment_parameter(ea0, eb0, eb1))
    best = _clamped_segment_distance(ea0, eb0, eb1)
    d1 = _clamped_segment_distance(ea1, eb0, eb1)
    if d1 < best:
        s, t, best = 1.0, _clamp01(_segment_parameter(ea1, eb0, eb1)), d1
    d2 = _clamped_segment_distance(eb0, ea0, ea1)
    if d2 < best:
        s, t, best = _clamp01(_segment_parameter(eb0, ea0, ea1)), 0.0, d2
    if _clamped_segment_distance(eb1, ea0, ea1) < best:
        s, t = _clamp01(_segment_parameter(eb1, ea0, ea1)), 1.0
    return s, t


@njit(cache=True)
def edge_edge_type_and_distance(ea0, ea1, eb0, eb1):
    """Closest-feature type and squared distance of two segments.

    Parameters
    ----------
    ea0, ea1, eb0, eb1 : (3,) float64
        End points of edges a and b, in m.

    Returns
    -------
    dtype : int
        ``EA0_EB0 … EA_EB`` (see the module docstring).
    d2 : float
        ``‖ea0 + s(ea1 − ea0) − eb0 − t(eb1 − eb0)‖²`` in m² for the computed closest
        parameters ``s, t ∈ [0, 1]``.
    """
    s, t = _edge_edge_parameters(ea0, ea1, eb0, eb1)
    u, v, w = _sub(ea1, ea0), _sub(eb1, eb0), _sub(ea0, eb0)
    r = (w[0] + s * u[0] - t * v[0], w[1] + s * u[1] - t * v[1], w[2] + s * u[2] - t * v[2])
    d2 = _dot(r, r)
    s_inside = 0.0 < s < 1.0
    t_inside = 0.0 < t < 1.0
    if s_inside and t_inside:
        return EE_EA_EB, d2
    if s_inside:
        return (EE_EA_EB0 if t == 0.0 else EE_EA_EB1), d2
    sa = 0 if s == 0.0 else 1
    if t_inside:
        return EE_EA0_EB + sa, d2
    return 2 * sa + (0 if t == 0.0 else 1), d2


@njit(cache=True)
def edge_edge_distance_type(ea0, ea1, eb0, eb1):
    """Type (``EA0_EB0 … EA_EB``) of the closest points of segments ``ea0 ea1`` and ``eb0 eb1``."""
    return edge_edge_type_and_distance(ea0, ea1, eb0, eb1)[0]
