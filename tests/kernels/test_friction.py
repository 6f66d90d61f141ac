"""Lagged smoothed friction: f₀/f₁ identities, FD of D(x), PSD Hessian, Coulomb's law on the
table, and μ = 0 giving no pairs.

FD: central differences, h = 1e−9 m on mm-scale scenes; gradient 1e−6 and Hessian 1e−5
relative tolerance.
"""

import numpy as np
import pytest
import scipy.sparse as sp

from tests.kernels.contact_fd import fd_gradient, fd_jacobian, rel_err
from toolphys.kernels.friction import (
    smooth_friction_f0,
    smooth_friction_f1,
    smooth_friction_f1_over_x,
    tangent_basis,
)
from toolphys.sim.collision_mesh import CollisionMesh
from toolphys.sim.normal_collisions import BarrierContact

DHAT = 1e-3  # m
KAPPA = 1e8  # J/m⁴


def test_f0_f1_are_antiderivative_and_c1():
    eps = 1e-4
    for y in np.linspace(1e-6, 2e-4, 37):
        h = 1e-10
        fd = (smooth_friction_f0(y + h, eps) - smooth_friction_f0(y - h, eps)) / (2 * h)
        assert np.isclose(smooth_friction_f1(y, eps), fd, rtol=1e-6, atol=1e-9)
        assert np.isclose(smooth_friction_f1_over_x(y, eps), smooth_friction_f1(y, eps) / y, rtol=1e-12)
    # C¹ at eps: f₀(ε) = ε, f₁(ε) = 1 on both sides; f₁(0) = 0
    assert np.isclose(smooth_friction_f0(eps * (1 - 1e-12), eps), eps)
    assert np.isclose(smooth_friction_f1(eps * (1 - 1e-9), eps), 1.0)
    assert smooth_friction_f1(0.0, eps) == 0.0
    assert smooth_friction_f1_over_x(0.0, eps) == 2.0 / eps


def test_tangent_basis_is_orthonormal_and_orthogonal_to_the_normal():
    rng = np.random.default_rng(0)
    for _ in range(20):
        n = rng.normal(size=3)
        T = tangent_basis(n)
        assert np.allclose(T.T @ T, np.eye(2))
        assert np.allclose(n @ T, 0.0, atol=1e-12)


def _two_triangles():
    """A fixed triangle on the table (body 0) and a rotated one 0.4 mm above it (body 1)."""
    a = np.array([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0], [0.0, 0.01, 0.0]])
    c = a.mean(0)
    R = np.array([[np.cos(0.7), -np.sin(0.7), 0.0], [np.sin(0.7), np.cos(0.7), 0.0], [0.0, 0.0, 1.0]])
    b = (a - c) @ R.T + c + [0.001, 0.0005, 0.0]
    b[:, 2] += 4e-4
    b[0, 2] += 1e-4
    a[:, 2] += 5e-4
    x = np.vstack([a, b])
    f = np.array([[0, 1, 2]])
    mesh = CollisionMesh.from_bodies([(0, 3, f, False, True), (3, 3, f, False, False)], rest_positions=x)
    return mesh, x


@pytest.mark.parametrize("scale", [1e-6, 1e-3])
def test_friction_fd(scale):
    """scale = 1e−6 m: displacements below ε (static branch); 1e−3 m: beyond (kinetic)."""
    mesh, x = _two_triangles()
    cs = BarrierContact(mesh, DHAT).build(x)
    assert cs.num_pairs > 3
    fr = cs.friction(x, KAPPA, 0.5, 1e-5)
    assert fr.num_pairs == cs.num_pairs
    rng = np.random.default_rng(1)
    y = (x + scale * rng.normal(size=x.shape)).ravel()
    E = lambda z: fr.energy(z.reshape(-1, 3))  # noqa: E731
    G = lambda z: fr.gradient(z.reshape(-1, 3))  # noqa: E731
    h = 1e-3 * scale
    assert rel_err(G(y), fd_gradient(E, y, h)) < 1e-6
    r, c, v = fr.hessian(y.reshape(-1, 3))
    H = sp.coo_matrix((v, (r, c)), shape=(y.size, y.size)).toarray()
    assert rel_err(H, fd_jacobian(G, y, h)) < 1e-5
    assert np.linalg.eigvalsh(H).min() > -1e-9 * np.abs(H).max()


def test_coulomb_law_on_the_table_and_mu_zero():
    """A triangle resting 0.3 mm above the table slides 1 mm (≫ ε): the friction force is
    μ times the normal force, opposing the slide."""
    tri = np.array([[0.0, 0.0, 3e-4], [0.01, 0.0, 3e-4], [0.0, 0.01, 3e-4]])
    mesh = CollisionMesh.from_bodies([(0, 3, np.array([[0, 1, 2]]), False, True)])
    cs = BarrierContact(mesh, DHAT).build(tri)
    assert cs.num_pairs == 3
    normal = cs.vertex_forces(tri, KAPPA)
    assert np.all(normal[:, 2] > 0) and np.allclose(normal[:, :2], 0.0)
    mu = 0.4
    fr = cs.friction(tri, KAPPA, mu, 1e-6)
    slide = np.array([1e-3, 5e-4, 0.0])
    force = -fr.gradient(tri + slide).reshape(-1, 3)
    expected = -mu * normal[:, 2:3] * slide / np.linalg.norm(slide)
    assert np.allclose(force, expected, rtol=1e-9)
    assert np.isclose(fr.energy(tri + slide), mu * normal[:, 2].sum() * np.linalg.norm(slide), rtol=1e-3)
    # sliding straight up or down has no tangential component: no friction force
    assert np.allclose(fr.gradient(tri + [0.0, 0.0, 1e-4]), 0.0)
    assert cs.friction(tri, KAPPA, 0.0, 1e-6).num_pairs == 0
    assert cs.friction(tri, KAPPA, 0.0, 1e-6).energy(tri + slide) == 0.0
