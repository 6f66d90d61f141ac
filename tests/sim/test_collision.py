"""The collision API (`toolphys.sim.collision_mesh`, `toolphys.sim.normal_collisions`): the
contract the solver codes against.

FD: central differences (h = 1e−8 m on mm-scale scenes) of B(x) and ∂B/∂x; gradient 1e−5 and
Hessian 1e−4 relative tolerance (the barrier varies fast near contact, hence looser than the
kernel tests).
"""

import numpy as np
import pytest
import scipy.sparse as sp
import trimesh

from tests.kernels.contact_fd import fd_gradient, fd_jacobian, rel_err
from toolphys.errors import SimulationError
from toolphys.sim.collision_mesh import CollisionMesh
from toolphys.sim.normal_collisions import BarrierContact

DHAT = 1e-3


def _box(size, center):
    b = trimesh.creation.box(extents=size)
    return np.array(b.vertices) + center, np.array(b.faces)


def _scene(gap=4e-4, tool_self=False):
    """A 2 cm target box resting ``gap`` above the table and a 1 cm tool box ``gap`` above it,
    shifted so its corners and edges face the target's top face."""
    Vt, Ft = _box([0.02, 0.02, 0.02], [0.0, 0.0, 0.01 + gap])
    Vh, Fh = _box([0.01, 0.01, 0.01], [0.004, 0.003, 0.025 + 2 * gap])
    x = np.vstack([Vt, Vh])
    mesh = CollisionMesh.from_bodies(
        [(0, len(Vt), Ft, True, True), (len(Vt), len(Vh), Fh, tool_self, False)], rest_positions=x
    )
    return mesh, x


def test_from_bodies_layout():
    mesh, x = _scene()
    assert mesh.faces.dtype == np.int32 and mesh.edges.dtype == np.int32
    assert mesh.faces.shape == (24, 3) and mesh.edges.shape == (36, 2)
    assert mesh.vertex_body.tolist() == [0] * 8 + [1] * 8
    assert mesh.self_contact.tolist() == [True, False]
    assert mesh.plane_bodies.tolist() == [True, False]
    assert mesh.faces[12:].min() == 8


def test_active_set_energy_gradient_hessian():
    mesh, x = _scene()
    bc = BarrierContact(mesh, DHAT)
    cs = bc.build(x)
    kinds = np.bincount(cs.kinds, minlength=5)
    assert kinds[4] == 4  # the target's four bottom corners above the table
    assert cs.num_pairs > 4
    assert np.isclose(cs.min_distance, 4e-4, rtol=1e-9)
    assert np.isclose(bc.minimum_distance(x), 4e-4, rtol=1e-9)
    y = x.ravel()
    E = lambda z: cs.energy(z.reshape(-1, 3))  # noqa: E731
    G = lambda z: cs.gradient(z.reshape(-1, 3))  # noqa: E731
    g = G(y)
    assert g.shape == (y.size,)
    assert rel_err(g, fd_gradient(E, y, 1e-8)) < 1e-5
    r, c, v = cs.hessian(x, project=False)
    H = sp.coo_matrix((v, (r, c)), shape=(y.size, y.size)).toarray()
    assert rel_err(H, fd_jacobian(G, y, 1e-8)) < 1e-4
    r, c, v = cs.hessian(x)
    Hp = sp.coo_matrix((v, (r, c)), shape=(y.size, y.size)).toarray()
    assert np.linalg.eigvalsh(Hp).min() > -1e-9 * np.abs(Hp).max()
    # forces: −κ∂B/∂x; the table pushes the target up, the target pushes the tool up
    f = cs.vertex_forces(x, 1e6)
    assert f.shape == x.shape
    assert f[:8, 2][x[:8, 2] < 1e-3].min() > 0
    assert f[8:, 2].sum() > 0
    # internal contact forces cancel: only the table's push remains
    table = f[:8, 2][x[:8, 2] < 1e-3].sum()
    assert np.isclose(f[:, 2].sum(), table, rtol=1e-9)
    assert np.allclose(f[:, :2].sum(0), 0.0, atol=1e-9 * np.abs(f).max())


def test_pairs_beyond_dhat_are_inactive_and_energy_is_zero():
    mesh, x = _scene(gap=2e-3)
    bc = BarrierContact(mesh, DHAT)
    cs = bc.build(x)
    assert cs.num_pairs == 0 and cs.energy(x) == 0.0 and not cs.gradient(x).any()
    assert cs.min_distance == np.inf
    assert bc.minimum_distance(x) == np.inf
    assert np.isclose(bc.minimum_distance(x, bound=1e-2), 2e-3, rtol=1e-9)


def test_the_table_pairs_and_the_others_partition_energy_and_forces():
    mesh, x = _scene()
    cs = BarrierContact(mesh, DHAT).build(x)
    pv = cs.plane_vertex_pairs
    assert pv.sum() == 4 and cs.verts[pv, 0].max() < 8  # the target's four bottom corners
    table, others = cs.subset(pv, x), cs.subset(~pv, x)
    assert table.num_pairs + others.num_pairs == cs.num_pairs
    assert table.energy(x) + others.energy(x) == pytest.approx(cs.energy(x), rel=1e-12)
    f, f_table = cs.vertex_forces(x, 1e6), table.vertex_forces(x, 1e6)
    np.testing.assert_allclose(f_table + others.vertex_forces(x, 1e6), f, rtol=0, atol=1e-12 * np.abs(f).max())
    # the table pushes the target's bottom corners straight up and nothing else
    assert not f_table[8:].any() and not f_table[:, :2].any()
    assert np.all(f_table[cs.verts[pv, 0], 2] > 0)


def test_a_vertex_below_the_table_intersects_at_zero_distance():
    mesh, x = _scene()
    bc = BarrierContact(mesh, DHAT)
    assert not bc.has_intersections(x)
    y = x.copy()
    y[np.argmin(x[:8, 2]), 2] = -1e-4  # one bottom corner of the target through the table
    assert bc.has_intersections(y)
    assert bc.minimum_distance(y) == 0.0


def test_tool_without_self_contact_ignores_its_own_pairs():
    """Two tool boxes that overlap each other form no pairs when self_contact is False."""
    V, F = _box([0.01, 0.01, 0.01], [0.0, 0.0, 0.02])
    W = V + [0.0, 0.0, 0.0105]
    bodies_v = np.vstack([V, W])
    faces = np.vstack([F, F + 8])
    for self_contact, expect_pairs in ((False, False), (True, True)):
        mesh = CollisionMesh.from_bodies([(0, 16, faces, self_contact, False)])
        assert (BarrierContact(mesh, DHAT).build(bodies_v).num_pairs > 0) == expect_pairs


def test_ccd_stops_a_fast_tool_before_the_target_and_the_table():
    mesh, x = _scene(gap=2e-3)
    bc = BarrierContact(mesh, DHAT)
    x1 = x.copy()
    x1[8:, 2] -= 0.01  # 10 mm down in one step: through the target
    t = bc.collision_free_stepsize(x, x1)
    assert 0.0 < t < 0.2  # first contact at 2 mm of 10 mm
    xt = x + t * (x1 - x)
    assert not bc.has_intersections(xt)
    assert bc.minimum_distance(xt, bound=1.0) >= 0.1 * 2e-3 * (1 - 1e-9)
    assert bc.has_intersections(x1)
    # the target falling through the table
    x2 = x.copy()
    x2[:8, 2] -= 0.01
    t2 = bc.collision_free_stepsize(x, x2)
    assert np.isclose(t2, 0.9 * 2e-3 / 0.01)
    assert bc.has_intersections(x2)
    # a tangential sweep far from everything is free
    x3 = x.copy()
    x3[8:, 2] += 0.01
    x4 = x3.copy()
    x4[8:, 0] += 0.005
    assert bc.collision_free_stepsize(x3, x4) == 1.0


def test_rest_lengths_default_to_the_first_build():
    mesh, x = _scene()
    mesh_no_rest = CollisionMesh.from_bodies(
        [(0, 8, mesh.faces[:12], True, True), (8, 8, mesh.faces[12:] - 8, False, False)]
    )
    a = BarrierContact(mesh, DHAT).build(x)
    b = BarrierContact(mesh_no_rest, DHAT).build(x)
    assert np.array_equal(a.eps_x, b.eps_x)


def test_bad_input_errors():
    mesh, x = _scene()
    bc = BarrierContact(mesh, DHAT)
    with pytest.raises(SimulationError, match=r"shape \(16, 3\)"):
        bc.build(x[:5])
    y = x.copy()
    y[3, 1] = np.nan
    with pytest.raises(SimulationError, match="non-finite positions at vertices \\[3\\]"):
        bc.collision_free_stepsize(x, y)
    with pytest.raises(SimulationError, match="dhat must be a positive length"):
        BarrierContact(mesh, 0.0)
    with pytest.raises(SimulationError, match="faces index"):
        CollisionMesh.from_bodies([(0, 3, np.array([[0, 1, 3]]), False, False)])
    with pytest.raises(SimulationError, match="overlap"):
        CollisionMesh.from_bodies([(0, 3, np.array([[0, 1, 2]]), False, False),
                                   (2, 3, np.array([[0, 1, 2]]), False, False)])
    with pytest.raises(SimulationError, match=r"faces: expected an integer array of shape \(k, 3\)"):
        CollisionMesh(faces=np.zeros((2, 4), dtype=np.int32), edges=np.zeros((0, 2)),
                      vertex_body=np.zeros(4), self_contact=[False], plane_bodies=[False])
    with pytest.raises(SimulationError, match="mu must be ≥ 0"):
        bc.build(x).friction(x, 1.0, -0.1, 1e-6)


def test_touching_pair_is_an_error():
    mesh, x = _scene()
    y = x.copy()
    y[:8, 2] -= y[:8, 2].min()  # the target's bottom exactly on the table
    with pytest.raises(SimulationError, match="point–table pair .* is at zero distance"):
        BarrierContact(mesh, DHAT).build(y)
