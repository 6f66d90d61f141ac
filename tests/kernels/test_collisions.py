"""Point–table (plane–vertex) collisions: the collision set measures a vertex against the table
with the finite-difference-tested point–plane kernels of :mod:`toolphys.kernels.distance`.

FD: central differences, h = 1e−6 on O(1) coordinates; gradient 1e−6 and Hessian 1e−5
relative tolerance (as the distance tests).
"""

import numpy as np
import pytest

from tests.kernels.contact_fd import fd_gradient, fd_jacobian, rel_err
from toolphys.kernels import candidates, ccd, collisions, proximity
from toolphys.kernels import distance as D
from toolphys.kernels.collisions import (
    KIND_PV,
    collision_distance,
    collision_distance_gradient,
    collision_distance_hessian,
)

G_TOL = 1e-6
H_TOL = 1e-5


def _points(seed):
    """Four points and a table height, the third point below the table."""
    rng = np.random.default_rng(seed)
    plane_z = rng.uniform(-1.0, 1.0)
    x = rng.normal(size=(4, 3))
    x[:, 2] = plane_z + rng.uniform(0.1, 1.0, size=4)
    x[2, 2] = plane_z - 0.3
    return x, plane_z


def _check_plane_vertex(x, plane_z, i):
    origin, normal = np.array([0.0, 0.0, plane_z]), np.array([0.0, 0.0, 1.0])
    v = np.array([i, -1, -1, -1])

    def moved(p):
        y = x.copy()
        y[i] = p
        return y

    d2 = collision_distance(x, KIND_PV, v, -1, plane_z)
    assert d2 == D.point_plane_distance(x[i], origin, normal)
    assert d2 == pytest.approx((x[i, 2] - plane_z) ** 2, rel=1e-14)
    g = collision_distance_gradient(x, KIND_PV, v, -1, plane_z)
    H = collision_distance_hessian(x, KIND_PV, v, -1, plane_z)
    np.testing.assert_array_equal(g, D.point_plane_distance_gradient(x[i], origin, normal))
    np.testing.assert_array_equal(H, D.point_plane_distance_hessian(x[i], origin, normal))
    value = lambda p: collision_distance(moved(p), KIND_PV, v, -1, plane_z)  # noqa: E731
    grad = lambda p: collision_distance_gradient(moved(p), KIND_PV, v, -1, plane_z)  # noqa: E731
    assert rel_err(g, fd_gradient(value, x[i].copy())) < G_TOL
    assert rel_err(H, fd_jacobian(grad, x[i].copy())) < H_TOL


@pytest.mark.parametrize("seed", range(5))
def test_a_plane_vertex_collision_is_the_point_plane_distance_to_the_table(seed):
    """Above and below the table: the distance, gradient and Hessian are the point–plane
    kernels' with origin (0, 0, plane_z) and normal +z, ``(p_z − plane_z)²``, and FD-consistent."""
    x, plane_z = _points(seed)
    for i in range(4):
        _check_plane_vertex(x, plane_z, i)


def test_plane_vertex_candidates_are_the_plane_vertices_below_a_height():
    x, plane_z = _points(7)
    vertices = np.arange(4, dtype=np.int64)
    plane_vertex = np.array([True, True, True, False])
    for distance in (0.0, 0.5, 2.0):
        expected = [v for v in vertices if plane_vertex[v] and x[v, 2] - plane_z < distance]
        found = candidates.plane_vertex_candidates(x, vertices, plane_vertex, plane_z, distance)
        assert found.tolist() == expected


def test_every_point_plane_computation_calls_the_distance_kernels():
    """The table's former inline copies (``h = p_z − plane_z``, ``h²``, ``2h``) agree with the
    kernels bit for bit, so only the wiring tells them apart: every kernel that measures a point
    against the table calls the point–plane kernels tested above and in ``test_distance.py``."""
    calls = {
        collisions.collision_distance: "point_plane_distance",
        collisions.collision_distance_gradient: "point_plane_distance_gradient",
        collisions.collision_distance_hessian: "point_plane_distance_hessian",
        candidates.plane_vertex_candidates: "point_plane_signed_distance",
        proximity.minimum_distance: "point_plane_distance",
        ccd.point_plane_ccd: "point_plane_signed_distance",
    }
    for kernel, name in calls.items():
        assert name in kernel.py_func.__code__.co_names, (kernel.__name__, name)
