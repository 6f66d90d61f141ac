"""Point–triangle and edge–edge distances on degenerate input (issue #23).

Seeded families of sliver triangles, points within 1e−12 of a triangle's edges, vertices and
plane, nearly parallel, exactly parallel and collinear edges. For each case the kernel's squared
distance (``distance_type.*_type_and_distance``) is compared with

* the exact minimum over the closed primitives, in rational arithmetic (:mod:`fractions`) on
  the very float64 inputs: the distance is a convex quadratic over a triangle or the square of
  segment parameters, so its minimum is the unconstrained stationary point when that is feasible
  and otherwise the minimum over the boundary (three point–segment or four end point–segment
  problems, each a clamped 1-D projection); all candidates are evaluated exactly;
* ipc-toolkit 1.6.1 (``ipctk``, automatic type).

Tolerance: ``|d − d*| ≤ TOL·D²`` with ``TOL = 1e−14`` and ``D`` the diameter of the four points
(m). It covers (i) rounding when the residual between the two closest points is formed from
coordinates of size ≤ 2D, ``|δd| ≲ 20 u D² ≈ 2e−15 D²`` (``u = 2⁻⁵³``), and (ii) the kernels'
degenerate and parallel fallbacks, which cost at most ``τ D²/4 = 2.5e−15 D²`` with
``τ = 1e−14`` (a sliver's squared inradius; ``sin²θ`` times the squared half length of the
shorter edge); the kernels measure ≤ 1.5e−15 D² (1000 cases per family). The original code
was off by up to 0.42 D² on slivers and 4.9e−12 D² on nearly parallel crossing edges here.

ipctk computes ``P_T`` as ``((p − t0)·n)²/(n·n)`` for any triangle (no degenerate fallback) and
``EA_EB`` as ``((eb0 − ea0)·n)²/(n·n)``; both errors are first order in the rounding of ``n``
(``≈ √d · D · u/sin θ``), so in the sliver and nearly-parallel-crossing families ipctk itself
misses the exact value by more than the tolerance on 5–9 % of the cases (by up to 3e−10 D²). There a disagreement is accepted only when the exact value shows ipctk is the one off;
everywhere else the kernel and ipctk must agree to ``TOL·D²``.

The typed distances of :mod:`toolphys.kernels.distance` for the kernel's type (those the barrier
differentiates) must equal the kernel's distance to ``TOL·D²`` in every family; for the interior
types of nearly degenerate pairs (``P_T`` of slivers, ``EA_EB`` of nearly parallel crossing
edges, sin² down to the classifiers' 1e−14) they must also match the exact minimum, and their
gradients and Hessians the exact ones to within the change a ``2⁻⁵³·D`` move of the points
makes. (They solved Gram normal equations until #23: up to 8e−5 D² off.)
"""

import zlib
from fractions import Fraction

import ipctk
import numpy as np
import pytest

from tests.kernels.contact_fd import fd_gradient, rel_err
from toolphys.kernels import distance as D
from toolphys.kernels import distance_type as DT

TOL = 1e-14
N_CASES = 80
G_TOL = 1e-6
#: sin² below which Gram normal equations lose TOL (the typed line–line and point–plane
#: distances solved them before #23, now cross products): the typed tests need cases below it
GRAM_RELIABLE = 1e-8
#: families where ipctk 1.6.1 itself is off by more than TOL on some cases (module docstring)
IPCTK_INEXACT = {"sliver_midpoint", "sliver_near_vertex", "sliver_interior",
                 "nearly_parallel_crossing"}


# ---------------------------------------------------------------------------------------------
# exact reference (rational arithmetic on the float64 inputs)

def _q(x):
    return [Fraction(float(c)) for c in x]


def _sub(a, b):
    return [x - y for x, y in zip(a, b, strict=True)]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b, strict=True))


def _clamp01(x):
    return min(max(x, Fraction(0)), Fraction(1))


def _exact_point_segment(p, e0, e1):
    a, e = _sub(p, e0), _sub(e1, e0)
    ee = _dot(e, e)
    alpha = _clamp01(_dot(a, e) / ee) if ee else Fraction(0)
    r = [x - alpha * y for x, y in zip(a, e, strict=True)]
    return _dot(r, r)


def exact_point_triangle(p, t0, t1, t2):
    """Exact ``min_{q ∈ triangle} ‖p − q‖²`` (m²), as a float."""
    p, t0, t1, t2 = map(_q, (p, t0, t1, t2))
    best = min(_exact_point_segment(p, t0, t1), _exact_point_segment(p, t1, t2),
               _exact_point_segment(p, t2, t0))
    u, v, w = _sub(t1, t0), _sub(t2, t0), _sub(p, t0)
    uu, uv, vv, wu, wv = _dot(u, u), _dot(u, v), _dot(v, v), _dot(w, u), _dot(w, v)
    det = uu * vv - uv * uv
    if det:
        b1 = (vv * wu - uv * wv) / det
        b2 = (uu * wv - uv * wu) / det
        if b1 >= 0 and b2 >= 0 and b1 + b2 <= 1:
            r = [wi - b1 * ui - b2 * vi for wi, ui, vi in zip(w, u, v, strict=True)]
            best = min(best, _dot(r, r))
    return float(best)


def exact_edge_edge(ea0, ea1, eb0, eb1):
    """Exact ``min_{s,t ∈ [0,1]} ‖ea0 + s(ea1 − ea0) − eb0 − t(eb1 − eb0)‖²`` (m²), as a float."""
    ea0, ea1, eb0, eb1 = map(_q, (ea0, ea1, eb0, eb1))
    best = min(_exact_point_segment(ea0, eb0, eb1), _exact_point_segment(ea1, eb0, eb1),
               _exact_point_segment(eb0, ea0, ea1), _exact_point_segment(eb1, ea0, ea1))
    u, v, w = _sub(ea1, ea0), _sub(eb1, eb0), _sub(ea0, eb0)
    a, b, c, d, e = _dot(u, u), _dot(u, v), _dot(v, v), _dot(u, w), _dot(v, w)
    det = a * c - b * b
    if det:
        s = (b * e - c * d) / det
        t = (a * e - b * d) / det
        if 0 <= s <= 1 and 0 <= t <= 1:
            r = [wi + s * ui - t * vi for wi, ui, vi in zip(w, u, v, strict=True)]
            best = min(best, _dot(r, r))
    return float(best)


def _diameter2(pts):
    P = np.asarray(pts)
    return float(((P[:, None] - P[None]) ** 2).sum(-1).max())


def _sin2(a0, a1, b0, b1):
    """sin² of the angle between ``a1 − a0`` and ``b1 − b0``."""
    u, v = a1 - a0, b1 - b0
    n = np.cross(u, v)
    return (n @ n) / ((u @ u) * (v @ v))


# ---------------------------------------------------------------------------------------------
# seeded families: each returns [p, t0, t1, t2] or [ea0, ea1, eb0, eb1] in m

def _logu(rng, lo, hi):
    return 10.0 ** rng.uniform(lo, hi)


def _place(rng, pts, L):
    """A random rotation and a translation by up to L of the whole configuration."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    R = q * np.sign(np.diag(r))
    c = rng.uniform(-L, L, 3)
    return [R @ x + c for x in pts]


def _sliver(rng, near_vertex, log_h=(-12, -7)):
    """t2 within h = 1e−12…1e−7 L (``10**log_h``) of edge (t0, t1), near its midpoint or near
    t0/t1; the point projects into the sliver, next to it or anywhere near, at 0…L from its
    plane."""
    L = _logu(rng, -3, 1)
    h = L * _logu(rng, *log_h) * rng.choice([-1.0, 1.0])
    if near_vertex:
        x2 = L * (0.5 - _logu(rng, -6, -1)) * rng.choice([-1.0, 1.0])
    else:
        x2 = L * rng.uniform(-0.05, 0.05)
    t0, t1, t2 = np.array([-L / 2, 0, 0]), np.array([L / 2, 0, 0]), np.array([x2, h, 0])
    kind = rng.integers(3)
    if kind == 0:
        b = rng.dirichlet([1, 1, 1])
        q = b[0] * t0 + b[1] * t1 + b[2] * t2
    elif kind == 1:
        q = np.array([rng.uniform(-0.6, 0.6) * L, rng.uniform(-3, 3) * abs(h), 0])
    else:
        q = np.array([rng.uniform(-1, 1) * L, rng.uniform(-1, 1) * L, 0])
    z = L * rng.choice([0, 1e-12, 1e-9, 1e-6, 1e-3, 1.0]) * rng.choice([-1.0, 1.0])
    return _place(rng, [q + [0, 0, z], t0, t1, t2], L)


def _triangle(rng):
    L = _logu(rng, -3, 1)
    t2 = np.array([rng.uniform(-0.3, 1.3) * L, rng.uniform(0.3, 1.0) * L, 0])
    return L, [np.zeros(3), np.array([L, 0, 0]), t2]


def _near_edge(rng):
    """A point within 1e−12 L of an edge (its interior, its end points or its extension)."""
    L, T = _triangle(rng)
    k = rng.integers(3)
    a, b = T[k], T[(k + 1) % 3]
    alpha = rng.choice([rng.uniform(0, 1), 0.0, 1.0, 1e-12, 1 - 1e-12, rng.uniform(-0.1, 1.1)])
    p = a + alpha * (b - a) + L * rng.uniform(0, 1e-12) * rng.normal(size=3)
    return _place(rng, [p, *T], L)


def _near_vertex(rng):
    L, T = _triangle(rng)
    p = T[rng.integers(3)] + L * rng.choice([0.0, rng.uniform(0, 1e-12)]) * rng.normal(size=3)
    return _place(rng, [p, *T], L)


def _near_plane(rng):
    """A point within 1e−12 L of the plane, its projection inside or outside the triangle."""
    L, T = _triangle(rng)
    b = rng.uniform(-0.3, 1.3, 2)
    p = T[0] + b[0] * (T[1] - T[0]) + b[1] * (T[2] - T[0]) + [0, 0, L * rng.uniform(-1e-12, 1e-12)]
    return _place(rng, [p, *T], L)


def _nearly_parallel(rng, crossing):
    """Edges at 1e−9…1e−3 rad, 0…0.1 L apart; crossing (in projection) in both interiors, or
    with b's crossing parameter outside [0, 1]."""
    L = _logu(rng, -3, 1)
    theta = _logu(rng, -9, -3)
    la, lb = L, L * rng.uniform(0.5, 1.5)
    h = L * rng.choice([0, 1e-12, 1e-9, 1e-6, 1e-3, 1e-1])
    sa = rng.uniform(0.05, 0.95)
    sb = rng.uniform(0.05, 0.95) if crossing else rng.choice([rng.uniform(-3, -0.05),
                                                              rng.uniform(1.05, 4)])
    da, db = np.array([1.0, 0, 0]), np.array([np.cos(theta), np.sin(theta), 0])
    ea0 = -sa * la * da
    eb0 = -sb * lb * db + [0, 0, h]
    return _place(rng, [ea0, ea0 + la * da, eb0, eb0 + lb * db], L)


def _parallel(rng, overlap, collinear):
    """Parallel edges along x (exactly parallel), or the same rotated (parallel up to rounding)."""
    L = _logu(rng, -3, 1)
    la, lb = L, L * rng.uniform(0.3, 1.5)
    off = rng.uniform(0.1, 0.9) * la if overlap else la + rng.uniform(0.0, 0.5) * L
    if rng.random() < 0.5:
        off = -off - (0.0 if overlap else lb)
    side = np.zeros(3) if collinear else (
        L * rng.choice([1e-12, 1e-6, 1e-3, 1.0]) * np.array([0, 1.0, rng.normal()]))
    eb0 = np.array([off, 0, 0]) + side
    pts = [np.zeros(3), np.array([la, 0, 0]), eb0, eb0 + [lb, 0, 0]]
    if rng.random() < 0.5:
        pts[2], pts[3] = pts[3], pts[2]
    return pts if rng.random() < 0.5 else _place(rng, pts, L)


PT_FAMILIES = {
    "sliver_midpoint": lambda rng: _sliver(rng, False),
    "sliver_near_vertex": lambda rng: _sliver(rng, True),
    # h = 5e−8…5e−5 L off the midpoint: sin² of the angle at t0 ≈ (2h/L)² = 1e−14…1e−8, still a
    # triangle to the classifier (type P_T when the point projects inside)
    "sliver_interior": lambda rng: _sliver(rng, False, (np.log10(5e-8), np.log10(5e-5))),
    "point_near_edge": _near_edge,
    "point_near_vertex": _near_vertex,
    "point_near_plane": _near_plane,
}
EE_FAMILIES = {
    "nearly_parallel_crossing": lambda rng: _nearly_parallel(rng, True),
    "nearly_parallel_not_crossing": lambda rng: _nearly_parallel(rng, False),
    "parallel_overlapping": lambda rng: _parallel(rng, True, False),
    "parallel_disjoint": lambda rng: _parallel(rng, False, False),
    "collinear": lambda rng: _parallel(rng, rng.random() < 0.5, True),
}


def _cases(family):
    make = {**PT_FAMILIES, **EE_FAMILIES}[family]
    rng = np.random.default_rng(zlib.crc32(family.encode()))
    return [make(rng) for _ in range(N_CASES)]


def _report(bad, total, what):
    return f"{len(bad)} of {total} cases: {what}; worst {max(bad):.2e} D² (tolerance {TOL:.0e} D²)"


# ---------------------------------------------------------------------------------------------
# the reference itself

def _refined_min(f, lo, hi, n=41, levels=6):
    """Minimum of ``f`` over the box ``[lo, hi]`` (arrays of 1 or 2 parameters) by a dense grid,
    zoomed in five times around the best sample (f must accept broadcast arrays)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    best = np.inf
    for _ in range(levels):
        axes = [np.linspace(a, b, n) for a, b in zip(lo, hi, strict=True)]
        grid = np.meshgrid(*axes, indexing="ij")
        vals = f(*grid)
        k = np.unravel_index(np.argmin(vals), vals.shape)
        best = min(best, vals[k])
        x = np.array([g[k] for g in grid])
        half = (hi - lo) / (n - 1) * 2
        lo, hi = np.maximum(lo, x - half), np.minimum(hi, x + half)
    return best


def _sampled_point_triangle(p, t0, t1, t2):
    """Sampled min over the triangle, the unit square folded onto it: ``(b1, b2 (1 − b1))``."""
    def f(b1, b2):
        q = t0[:, None, None] + b1 * (t1 - t0)[:, None, None] + (b2 * (1 - b1)) * (t2 - t0)[:, None, None]
        return ((q - p[:, None, None]) ** 2).sum(0)
    return _refined_min(f, [0, 0], [1, 1])


def _sampled_edge_edge(ea0, ea1, eb0, eb1):
    def f(s, t):
        r = (ea0 - eb0)[:, None, None] + s * (ea1 - ea0)[:, None, None] - t * (eb1 - eb0)[:, None, None]
        return (r ** 2).sum(0)
    return _refined_min(f, [0, 0], [1, 1])


def test_exact_reference_matches_dense_sampling():
    rng = np.random.default_rng(2300)
    for _ in range(15):
        for sampled, exact in ((_sampled_point_triangle, exact_point_triangle),
                               (_sampled_edge_edge, exact_edge_edge)):
            pts = rng.normal(size=(4, 3))
            d_sampled, d_exact = sampled(*pts), exact(*pts)
            assert d_exact <= d_sampled + 1e-15
            assert d_sampled - d_exact <= 1e-9 * (1 + d_exact)


# ---------------------------------------------------------------------------------------------
# the kernels against the exact minimum and ipctk

def _check_family(family, kernel, exact, ipctk_distance):
    off, ipctk_off = [], []
    for pts in _cases(family):
        D2 = _diameter2(pts)
        _, d = kernel(*pts)
        d_exact = exact(*pts)
        d_ipctk = ipctk_distance(*pts)
        err = abs(d - d_exact) / D2
        if err > TOL:
            off.append(err)
        if abs(d - d_ipctk) > TOL * D2:
            ipctk_err = abs(d_ipctk - d_exact) / D2
            # counted against the kernel unless ipctk is the one off, in a family where it is known to be
            if family not in IPCTK_INEXACT or ipctk_err <= TOL or ipctk_err <= err:
                ipctk_off.append(abs(d - d_ipctk) / D2)
    assert not off, _report(off, N_CASES, "|d − d*| > tolerance")
    assert not ipctk_off, _report(ipctk_off, N_CASES, "disagrees with ipctk where ipctk is exact")


@pytest.mark.parametrize("family", sorted(PT_FAMILIES))
def test_point_triangle_families(family):
    _check_family(family, DT.point_triangle_type_and_distance, exact_point_triangle,
                  ipctk.point_triangle_distance)


@pytest.mark.parametrize("family", sorted(EE_FAMILIES))
def test_edge_edge_families(family):
    _check_family(family, DT.edge_edge_type_and_distance, exact_edge_edge,
                  ipctk.edge_edge_distance)


def _interior_sin2(dtype, pts, interior):
    """sin² measuring the conditioning of the typed interior distance, or 1 for other types."""
    if dtype != interior:
        return 1.0
    if interior == DT.PT_P_T:
        return _sin2(pts[1], pts[2], pts[1], pts[3])
    return _sin2(*pts)


@pytest.mark.parametrize("kind", ["point_triangle", "edge_edge"])
def test_type_matches_the_typed_distance(kind):
    """The type's own distance (kernels/distance, the one the barrier uses) is the kernel's."""
    if kind == "point_triangle":
        families, kernel, typed = PT_FAMILIES, DT.point_triangle_type_and_distance, D.point_triangle_distance
    else:
        families, kernel, typed = EE_FAMILIES, DT.edge_edge_type_and_distance, D.edge_edge_distance
    errs = []
    for family in families:
        for pts in _cases(family):
            dtype, d = kernel(*pts)
            errs.append(abs(typed(*pts, dtype) - d) / _diameter2(pts))
    bad = [e for e in errs if e > TOL]
    assert not bad, _report(bad, len(errs), "typed distance ≠ kernel distance")


# ---------------------------------------------------------------------------------------------
# the typed interior distances (point–plane P_T, line–line EA_EB) of nearly degenerate pairs,
# with their gradients and Hessians, against the exact ones

#: kind: (families, classifier, typed distance, its gradient, its Hessian, interior type, exact
#: minimum, r = Σ_i (c0_i + Σ_k D_ik α_k) x_i of the typed distance as (c0, D))
INTERIOR = {
    "P_T": (["sliver_midpoint", "sliver_near_vertex", "sliver_interior"],
            DT.point_triangle_type_and_distance, D.point_triangle_distance,
            D.point_triangle_distance_gradient, D.point_triangle_distance_hessian, DT.PT_P_T,
            exact_point_triangle, ([1, -1, 0, 0], [[0, 0], [1, 1], [-1, 0], [0, -1]])),
    "EA_EB": (["nearly_parallel_crossing"], DT.edge_edge_type_and_distance,
              D.edge_edge_distance, D.edge_edge_distance_gradient, D.edge_edge_distance_hessian,
              DT.EE_EA_EB, exact_edge_edge, ([1, 0, -1, 0], [[-1, 0], [1, 0], [0, 1], [0, -1]])),
}
#: derivative cases per kind (the exact Hessians are slow)
N_DERIVATIVE_CASES = 12


def _interior_cases(kind):
    """The families' cases the classifier gives the interior type: ``(points, sin²)``."""
    families, kernel, *_, interior, _, _ = INTERIOR[kind]
    out = []
    for family in families:
        for pts in _cases(family):
            dtype, _ = kernel(*pts)
            if dtype == interior:
                out.append((pts, _interior_sin2(dtype, pts, interior)))
    return out


@pytest.mark.parametrize("kind", sorted(INTERIOR))
def test_typed_interior_distance_of_nearly_degenerate_pairs(kind):
    """The typed point–plane and line–line distances solve for the closest point by cross
    products (kernels/distance/affine_projection.py): exact to TOL·D² down to the classifier's
    sin² = 1e−14, where the Gram normal equations they used to solve were off by up to
    5e−6 D² here (8e−5 D² over 1000 cases per family); now ≤ 6e−16 D²."""
    _, _, typed, _, _, interior, exact, _ = INTERIOR[kind]
    cases = _interior_cases(kind)
    assert sum(s2 < GRAM_RELIABLE for _, s2 in cases) >= 20
    errs = [abs(typed(*pts, interior) - exact(*pts)) / _diameter2(pts) for pts, _ in cases]
    bad = [e for e in errs if e > TOL]
    assert not bad, _report(bad, len(errs), "typed interior distance ≠ exact minimum")


def _exact_interior_derivatives(X, c0, Dm):
    """Exact gradient (12,) and Hessian (12, 12) of ``min_α ‖Σ_i c_i(α) x_i‖²`` at the
    rational points ``X`` (4 × 3 Fractions), as floats: ``α*`` from the normal equations,
    ``∂d/∂x_i = 2 c_i r``, ``H = 2 c cᵀ ⊗ I − F (2G)⁻¹ Fᵀ`` with
    ``F[(i,a),k] = 2 (c_i t_k[a] + D_ik r[a])`` (the formulas of affine_projection.py, which
    tests/kernels/test_distance.py checks by finite differences)."""
    r0 = [sum(c0[i] * X[i][a] for i in range(4)) for a in range(3)]
    t = [[sum(Dm[i][k] * X[i][a] for i in range(4)) for a in range(3)] for k in range(2)]
    g00, g01, g11 = _dot(t[0], t[0]), _dot(t[0], t[1]), _dot(t[1], t[1])
    det = g00 * g11 - g01 * g01
    b0, b1 = -_dot(t[0], r0), -_dot(t[1], r0)
    al = ((g11 * b0 - g01 * b1) / det, (g00 * b1 - g01 * b0) / det)
    c = [c0[i] + Dm[i][0] * al[0] + Dm[i][1] * al[1] for i in range(4)]
    r = [r0[a] + al[0] * t[0][a] + al[1] * t[1][a] for a in range(3)]
    grad = np.array([float(2 * c[i] * r[a]) for i in range(4) for a in range(3)])
    F = [[2 * (c[i] * t[k][a] + Dm[i][k] * r[a]) for k in range(2)]
         for i in range(4) for a in range(3)]
    FA = [(f0 * g11 - f1 * g01, f1 * g00 - f0 * g01) for f0, f1 in F]  # F adj(G)
    H = np.empty((12, 12))
    for p in range(12):
        for q in range(p, 12):
            v = -(FA[p][0] * F[q][0] + FA[p][1] * F[q][1]) / (2 * det)
            if p % 3 == q % 3:
                v += 2 * c[p // 3] * c[q // 3]
            H[p, q] = H[q, p] = float(v)
    return grad, H


@pytest.mark.parametrize("kind", sorted(INTERIOR))
def test_typed_interior_derivatives_of_nearly_degenerate_pairs(kind):
    """The typed gradient and Hessian (the barrier's) are as accurate as float64 points allow:
    within 10× of how much the exact ones change when the points move by ``u·D`` (u = 2⁻⁵³;
    the largest change over two random moves). On these families' cases below sin² = 1e−8
    the Gram solve was off by up to 4e13 times that change in the gradient and 3e17 times in
    the Hessian (1e9 times the Hessian's size); the cross-product solve measures ≤ 1.3 times
    (≤ 5e−7 of the Hessian's size)."""
    _, _, _, typed_grad, typed_hess, interior, _, (c0, Dm) = INTERIOR[kind]
    rng = np.random.default_rng(23)
    u = 2.0 ** -53
    cases = [pts for pts, s2 in _interior_cases(kind) if s2 < GRAM_RELIABLE][:N_DERIVATIVE_CASES]
    assert len(cases) == N_DERIVATIVE_CASES
    for pts in cases:
        X = [_q(x) for x in pts]
        g_exact, H_exact = _exact_interior_derivatives(X, c0, Dm)
        g_floor = H_floor = 0.0
        for _ in range(2):
            step = np.sqrt(_diameter2(pts)) * u * rng.uniform(-1, 1, (4, 3))
            Xp = [[x + Fraction(float(e)) for x, e in zip(row, dx, strict=True)]
                  for row, dx in zip(X, step, strict=True)]
            g_p, H_p = _exact_interior_derivatives(Xp, c0, Dm)
            g_floor = max(g_floor, np.abs(g_p - g_exact).max())
            H_floor = max(H_floor, np.abs(H_p - H_exact).max())
        g_err = np.abs(typed_grad(*pts, interior) - g_exact).max()
        H_err = np.abs(typed_hess(*pts, interior) - H_exact).max()
        assert g_err <= 10 * g_floor + 8 * u * np.abs(g_exact).max(), (g_err, g_floor)
        assert H_err <= 10 * H_floor + 8 * u * np.abs(H_exact).max(), (H_err, H_floor)


# ---------------------------------------------------------------------------------------------
# exactly degenerate primitives

@pytest.mark.parametrize("t2", [
    np.array([0.5, 0.0, 0.0]),    # on the edge (t0, t1): n = 0 exactly
    np.array([2.0, 0.0, 0.0]),    # collinear beyond t1
    np.array([1.0, 0.0, 0.0]),    # coincident with t1
    np.array([0.0, 0.0, 0.0]),    # coincident with t0
])
def test_collapsed_triangle_is_its_edges(t2):
    rng = np.random.default_rng(5)
    t0, t1 = np.zeros(3), np.array([1.0, 0.0, 0.0])
    for p in rng.normal(size=(20, 3)):
        dtype, d = DT.point_triangle_type_and_distance(p, t0, t1, t2)
        assert dtype != DT.PT_P_T
        exact = exact_point_triangle(p, t0, t1, t2)
        assert abs(d - exact) <= TOL * _diameter2([p, t0, t1, t2])
        assert abs(D.point_triangle_distance(p, t0, t1, t2) - exact) <= TOL * _diameter2([p, t0, t1, t2])


def test_zero_length_edges():
    rng = np.random.default_rng(6)
    for ea0, ea1, eb0 in rng.normal(size=(20, 3, 3)):
        for pts in ([ea0, ea0.copy(), eb0, ea1], [ea0, ea1, eb0, eb0.copy()],
                    [ea0, ea0.copy(), eb0, eb0.copy()]):
            dtype, d = DT.edge_edge_type_and_distance(*pts)
            assert dtype != DT.EE_EA_EB
            exact = exact_edge_edge(*pts)
            assert abs(d - exact) <= TOL * _diameter2(pts)
            assert abs(D.edge_edge_distance(*pts) - exact) <= TOL * _diameter2(pts)


# ---------------------------------------------------------------------------------------------
# gradients of the typed distance within 1e−12 of a region boundary (as ipc-toolkit's tests):
# the type found at the point is held fixed over the FD stencil (a 1e−6 step would cross the
# boundary), and the typed gradient across the boundary must be the same there (C¹ switch)

T0, T1, T2 = np.array([-1.0, 0.0, 1.0]), np.array([1.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])
NORMAL = np.array([0.0, 1.0, 0.0])


def _pt_boundary_cases():
    """``(p, type on this side, type across)`` for the triangle T0 T1 T2 (normal ±y)."""
    out_e0 = np.array([0.0, 0.0, 1.0])          # in-plane outward normal of edge (T0, T1)
    along = (T1 - T0) / np.linalg.norm(T1 - T0)
    cases = []
    # off the plane by O(1): at d ≈ 1e−24 a 1e−6 step would be all truncation error
    for py in (-1.0, 0.5):
        for a in (0.3, 0.7):
            q = T0 + a * (T1 - T0)
            # P_T | P_E0: 1e−12 inside or outside edge (T0, T1)
            cases.append((q - 1e-12 * out_e0 + py * NORMAL, DT.PT_P_T, DT.PT_P_E0))
            cases.append((q + 1e-12 * out_e0 + py * NORMAL, DT.PT_P_E0, DT.PT_P_T))
        # P_E0 | P_T1: 1e−12 before or beyond the end T1 of the edge, 0.4 outside it
        for sign, here, there in ((-1, DT.PT_P_E0, DT.PT_P_T1), (1, DT.PT_P_T1, DT.PT_P_E0)):
            p = T1 + sign * 1e-12 * along + 0.4 * out_e0 + py * NORMAL
            cases.append((p, here, there))
    # near the plane, projection well inside: P_T on both sides of the plane
    for py in (-1e-12, 1e-12):
        cases.append((np.array([0.1, py, 0.2]), DT.PT_P_T, DT.PT_P_T))
    return cases


def _ee_boundary_cases():
    """``(points, type on this side, type across)``: b crosses a's line 0.5 away, with the
    crossing 1e−12 inside or outside an end of a, of b, or both."""
    cases = []
    for phi in (np.pi / 3, 1e-2):
        db = np.array([np.cos(phi), np.sin(phi), 0.0])
        for sa, sb, here, there in (
            (1e-12, 0.5, DT.EE_EA_EB, DT.EE_EA0_EB),
            (-1e-12, 0.5, DT.EE_EA0_EB, DT.EE_EA_EB),
            (0.5, 1 - 1e-12, DT.EE_EA_EB, DT.EE_EA_EB1),
            (0.5, 1 + 1e-12, DT.EE_EA_EB1, DT.EE_EA_EB),
            (1 + 1e-12, -1e-12, DT.EE_EA1_EB0, DT.EE_EA_EB),
        ):
            ea0, ea1 = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
            c = ea0 + sa * (ea1 - ea0) + [0, 0, 0.5]
            eb0 = c - sb * 2.0 * db
            cases.append(([ea0, ea1, eb0, eb0 + 2.0 * db], here, there))
    return cases


def _fd_check(typed, typed_grad, pts, dtype):
    x = np.concatenate(pts)

    def f(y):
        return typed(*np.split(y, 4), dtype)

    assert rel_err(typed_grad(*pts, dtype), fd_gradient(f, x)) < G_TOL


@pytest.mark.parametrize("case", range(len(_pt_boundary_cases())))
def test_point_triangle_gradient_near_region_boundaries(case):
    p, here, there = _pt_boundary_cases()[case]
    pts = [p, T0, T1, T2]
    assert DT.point_triangle_distance_type(*pts) == here
    _fd_check(D.point_triangle_distance, D.point_triangle_distance_gradient, pts, here)
    # C¹ across the boundary: the other side's typed gradient is the same here
    g = D.point_triangle_distance_gradient(*pts, here)
    assert np.abs(D.point_triangle_distance_gradient(*pts, there) - g).max() <= 1e-10 * np.abs(g).max()


@pytest.mark.parametrize("case", range(len(_ee_boundary_cases())))
def test_edge_edge_gradient_near_region_boundaries(case):
    pts, here, there = _ee_boundary_cases()[case]
    assert DT.edge_edge_distance_type(*pts) == here
    _fd_check(D.edge_edge_distance, D.edge_edge_distance_gradient, pts, here)
    g = D.edge_edge_distance_gradient(*pts, here)
    assert np.abs(D.edge_edge_distance_gradient(*pts, there) - g).max() <= 1e-10 * np.abs(g).max()
