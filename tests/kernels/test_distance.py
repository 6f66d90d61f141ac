"""Squared distances: finite-difference checks of every gradient and Hessian, including
degenerate configurations, and the closest-feature types.

FD: central differences with step h = 1e−6 on O(1) coordinates (truncation O(h²) ≈ 1e−12,
round-off ≈ 1e−10 relative); gradients must match to 1e−6 and Hessians to 1e−5 relative.
"""

import numpy as np
import pytest

from tests.kernels.contact_fd import fd_gradient, fd_jacobian, rel_err
from toolphys.kernels import distance as D
from toolphys.kernels import distance_type as DT

G_TOL = 1e-6
H_TOL = 1e-5


def _check(f, g, H, pts):
    x = np.concatenate(pts)
    n = len(pts)

    def split(y):
        return [y[3 * i:3 * i + 3] for i in range(n)]

    val = lambda y: f(*split(y))  # noqa: E731
    grad = lambda y: g(*split(y))  # noqa: E731
    assert rel_err(g(*pts), fd_gradient(val, x)) < G_TOL
    Hx = H(*pts)
    assert np.allclose(Hx, Hx.T, atol=1e-12 * np.abs(Hx).max())
    assert rel_err(Hx, fd_jacobian(grad, x)) < H_TOL


def _rand(rng, n):
    return [rng.normal(size=3) for _ in range(n)]


@pytest.mark.parametrize("seed", range(20))
def test_point_triangle_fd_random(seed):
    pts = _rand(np.random.default_rng(seed), 4)
    _check(D.point_triangle_distance, D.point_triangle_distance_gradient,
           D.point_triangle_distance_hessian, pts)


@pytest.mark.parametrize("seed", range(20))
def test_edge_edge_fd_random(seed):
    pts = _rand(np.random.default_rng(100 + seed), 4)
    _check(D.edge_edge_distance, D.edge_edge_distance_gradient, D.edge_edge_distance_hessian, pts)


@pytest.mark.parametrize("seed", range(10))
def test_point_edge_and_point_point_fd(seed):
    rng = np.random.default_rng(200 + seed)
    _check(D.point_edge_distance, D.point_edge_distance_gradient, D.point_edge_distance_hessian,
           _rand(rng, 3))
    _check(D.point_point_distance, D.point_point_distance_gradient,
           D.point_point_distance_hessian, _rand(rng, 2))
    _check(D.line_line_distance, D.line_line_distance_gradient, D.line_line_distance_hessian,
           _rand(rng, 4))


def _tri():
    return np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])


DEGENERATE_PT = {
    # a point in the triangle's plane, outside it, nearest to the edge (t1, t2)
    "in_plane_outside_edge": (np.array([0.8, 0.8, 0.0]), DT.PT_P_E1),
    # a point in the plane beyond the vertex t1
    "in_plane_beyond_vertex": (np.array([1.5, -0.3, 0.0]), DT.PT_P_T1),
    # straight above an edge's interior (on the boundary of P_T and P_E0 regions)
    "above_edge": (np.array([0.4, -1e-3, 0.3]), DT.PT_P_E0),
    # straight above a vertex
    "above_vertex": (np.array([-0.2, -0.3, 0.5]), DT.PT_P_T0),
    "interior": (np.array([0.2, 0.3, 0.4]), DT.PT_P_T),
}


@pytest.mark.parametrize("name", sorted(DEGENERATE_PT))
def test_point_triangle_degenerate(name):
    p, expected = DEGENERATE_PT[name]
    t0, t1, t2 = _tri()
    assert DT.point_triangle_distance_type(p, t0, t1, t2) == expected
    _check(D.point_triangle_distance, D.point_triangle_distance_gradient,
           D.point_triangle_distance_hessian, [p, t0, t1, t2])


def test_point_on_edge_and_at_vertex_are_zero_distance():
    t0, t1, t2 = _tri()
    assert D.point_triangle_distance(np.array([0.5, 0.0, 0.0]), t0, t1, t2) == 0.0
    assert D.point_triangle_distance(t1.copy(), t0, t1, t2) == 0.0
    assert D.point_edge_distance(np.array([0.25, 0.0, 0.0]), t0, t1) == 0.0
    # a point on the edge: the point–line Hessian is still exact (projector form, PSD)
    p = np.array([0.25, 0.0, 0.0])
    _check(D.point_line_distance, D.point_line_distance_gradient, D.point_line_distance_hessian,
           [p + [0, 0, 1e-3], t0, t1])


def test_crossing_edges():
    ea0, ea1 = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    eb0, eb1 = np.array([0.0, -1.0, 0.2]), np.array([0.0, 1.0, 0.2])
    assert DT.edge_edge_distance_type(ea0, ea1, eb0, eb1) == DT.EE_EA_EB
    assert np.isclose(D.edge_edge_distance(ea0, ea1, eb0, eb1), 0.04)
    _check(D.edge_edge_distance, D.edge_edge_distance_gradient, D.edge_edge_distance_hessian,
           [ea0, ea1, eb0, eb1])
    # touching crossing edges: distance exactly 0
    assert D.edge_edge_distance(ea0, ea1, eb0 - [0, 0, 0.2], eb1 - [0, 0, 0.2]) == 0.0


@pytest.mark.parametrize("offset,expected,d_true", [
    # overlapping parallel edges: every point of the overlap is nearest, eb0–ea and ea1–eb tie
    (np.array([0.5, 0.3, 0.0]), {DT.EE_EA_EB0, DT.EE_EA1_EB}, 0.09),
    # parallel, no overlap: the end points ea1, eb0 are nearest
    (np.array([1.5, 0.3, 0.0]), {DT.EE_EA1_EB0}, 0.5 ** 2 + 0.09),
])
def test_parallel_edges(offset, expected, d_true):
    ea0, ea1 = np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    eb0 = ea0 + offset
    eb1 = eb0 + [1.0, 0.0, 0.0]
    dtype = DT.edge_edge_distance_type(ea0, ea1, eb0, eb1)
    assert dtype in expected
    assert np.isclose(D.edge_edge_distance(ea0, ea1, eb0, eb1), d_true)
    # exactly parallel overlapping edges are a kink of the automatic distance (the mollifier's
    # job), so the derivatives are checked for the chosen type held fixed
    _check(lambda *q: D.edge_edge_distance(*q, dtype),
           lambda *q: D.edge_edge_distance_gradient(*q, dtype),
           lambda *q: D.edge_edge_distance_hessian(*q, dtype), [ea0, ea1, eb0, eb1])


def test_edge_edge_distance_is_the_segment_minimum():
    rng = np.random.default_rng(7)
    s = np.linspace(0, 1, 201)
    for _ in range(20):
        ea0, ea1, eb0, eb1 = _rand(rng, 4)
        A = ea0 + s[:, None] * (ea1 - ea0)
        B = eb0 + s[:, None] * (eb1 - eb0)
        brute = ((A[:, None] - B[None]) ** 2).sum(-1).min()
        d = D.edge_edge_distance(ea0, ea1, eb0, eb1)
        assert d <= brute + 1e-12
        assert d > brute - 1e-3 * (1 + brute)


def test_point_triangle_distance_is_the_triangle_minimum():
    rng = np.random.default_rng(8)
    u, v = np.meshgrid(np.linspace(0, 1, 101), np.linspace(0, 1, 101))
    m = u + v <= 1
    u, v = u[m], v[m]
    for _ in range(20):
        p, t0, t1, t2 = _rand(rng, 4)
        P = t0 + u[:, None] * (t1 - t0) + v[:, None] * (t2 - t0)
        brute = ((P - p) ** 2).sum(-1).min()
        d = D.point_triangle_distance(p, t0, t1, t2)
        assert brute - 1e-3 * (1 + brute) < d <= brute + 1e-12


def test_point_plane_fd_and_value():
    p = np.array([0.3, -0.2, 0.7])
    origin = np.array([0.0, 0.0, 0.1])
    normal = np.array([0.0, 0.0, 2.0])
    assert np.isclose(D.point_plane_distance(p, origin, normal), 0.36)
    assert rel_err(D.point_plane_distance_gradient(p, origin, normal),
                   fd_gradient(lambda y: D.point_plane_distance(y, origin, normal), p)) < G_TOL
    assert rel_err(D.point_plane_distance_hessian(p, origin, normal),
                   fd_jacobian(lambda y: D.point_plane_distance_gradient(y, origin, normal), p)) < H_TOL
    # the signed distance: positive on the side the (non-unit) normal points to, its square the distance
    assert np.isclose(D.point_plane_signed_distance(p, origin, normal), 0.6)
    assert np.isclose(D.point_plane_signed_distance(p, origin, -normal), -0.6)
    below = np.array([0.3, -0.2, -0.4])
    assert np.isclose(D.point_plane_signed_distance(below, origin, normal), -0.5)
    assert np.isclose(D.point_plane_signed_distance(below, origin, normal) ** 2,
                      D.point_plane_distance(below, origin, normal))


@pytest.mark.parametrize("seed", range(5))
def test_mollifier_fd(seed):
    rng = np.random.default_rng(300 + seed)
    ea0, ea1, eb0 = _rand(rng, 3)
    # nearly parallel: eb is ea's direction plus a small tilt, so x < eps_x
    eb1 = eb0 + (ea1 - ea0) + 0.05 * rng.normal(size=3)
    eps_x = D.edge_edge_mollifier_threshold(ea0, ea1, eb0, eb1) * 10.0
    assert D.edge_edge_cross_squarednorm(ea0, ea1, eb0, eb1) < eps_x
    pts = [ea0, ea1, eb0, eb1]
    _check(D.edge_edge_cross_squarednorm, D.edge_edge_cross_squarednorm_gradient,
           D.edge_edge_cross_squarednorm_hessian, pts)
    _check(lambda *q: D.edge_edge_mollifier(*q, eps_x),
           lambda *q: D.edge_edge_mollifier_gradient(*q, eps_x),
           lambda *q: D.edge_edge_mollifier_hessian(*q, eps_x), pts)


def test_mollifier_values():
    e = 2.0
    ea0, ea1 = np.zeros(3), np.array([1.0, 0.0, 0.0])
    eb0 = np.array([0.0, 1.0, 0.0])
    # parallel edges: m = 0; perpendicular unit edges: x = 1, m(1) = (2 − 1/2)/2 = 0.75
    assert D.edge_edge_mollifier(ea0, ea1, eb0, eb0 + [1.0, 0, 0], e) == 0.0
    assert np.isclose(D.edge_edge_mollifier(ea0, ea1, eb0, eb0 + [0, 0, 1.0], e), 0.75)
    assert D.edge_edge_mollifier(ea0, ea1, eb0, eb0 + [0, 0, 1.0], 0.5) == 1.0
    # threshold from rest lengths: 1e−3 · 1 · 4
    assert np.isclose(D.edge_edge_mollifier_threshold(ea0, ea1, eb0, eb0 + [0, 0, 2.0]), 4e-3)
