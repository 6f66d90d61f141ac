"""Agreement with ipc-toolkit 1.6.1 (``ipctk``), the reference implementation of IPC.

Conventions compared like with like: ipctk distances are squared, as ours; its
``BarrierPotential(dhat, stiffness=1)`` is ``Σ_k w_k m_k b(d_k², d̂²)`` with the same barrier
and no extra scaling (factor 1; ``use_physical_barrier`` left False); its collision set merges
candidates by closest feature with multiplicity weights, as ours.
"""

import ipctk
import numpy as np
import pytest
import scipy.sparse as sp
import trimesh

from toolphys.kernels import distance as D
from toolphys.kernels import distance_type as DT
from toolphys.sim.collision_mesh import CollisionMesh
from toolphys.sim.normal_collisions import BarrierContact

REL = 1e-9


def _close(a, b, tol=REL):
    a, b = np.asarray(a), np.asarray(b)
    return np.abs(a - b).max() <= tol * max(np.abs(b).max(), 1e-300)


def test_distances_per_type():
    rng = np.random.default_rng(0)
    seen_pt, seen_ee = set(), set()
    for _ in range(400):
        P = rng.normal(size=(4, 3))
        tp = DT.point_triangle_distance_type(*P)
        assert tp == int(ipctk.point_triangle_distance_type(*P))
        seen_pt.add(tp)
        assert _close(D.point_triangle_distance(*P), ipctk.point_triangle_distance(*P))
        assert _close(D.point_triangle_distance_gradient(*P), ipctk.point_triangle_distance_gradient(*P))
        assert _close(D.point_triangle_distance_hessian(*P), ipctk.point_triangle_distance_hessian(*P))
        te = DT.edge_edge_distance_type(*P)
        assert te == int(ipctk.edge_edge_distance_type(*P))
        seen_ee.add(te)
        assert _close(D.edge_edge_distance(*P), ipctk.edge_edge_distance(*P))
        assert _close(D.edge_edge_distance_gradient(*P), ipctk.edge_edge_distance_gradient(*P))
        assert _close(D.edge_edge_distance_hessian(*P), ipctk.edge_edge_distance_hessian(*P))
        q = P[:3]
        assert DT.point_edge_distance_type(*q) == int(ipctk.point_edge_distance_type(*q))
        assert _close(D.point_edge_distance(*q), ipctk.point_edge_distance(*q))
        assert _close(D.point_edge_distance_gradient(*q), ipctk.point_edge_distance_gradient(*q))
        assert _close(D.point_edge_distance_hessian(*q), ipctk.point_edge_distance_hessian(*q))
    assert seen_pt == set(range(7))
    assert seen_ee == set(range(9))


def test_point_plane_and_mollifier():
    rng = np.random.default_rng(1)
    for _ in range(50):
        p, o, n, a1, b0, b1 = rng.normal(size=(6, 3))
        assert _close(D.point_plane_distance(p, o, n), ipctk.point_plane_distance(p, o, n))
        assert _close(D.point_plane_distance_gradient(p, o, n), ipctk.point_plane_distance_gradient(p, o, n))
        assert _close(D.point_plane_distance_hessian(p, o, n), ipctk.point_plane_distance_hessian(p, o, n))
        E = (p, a1, b0, b1)
        eps = D.edge_edge_mollifier_threshold(*E) * rng.uniform(1, 2000)
        assert _close(D.edge_edge_mollifier_threshold(*E), ipctk.edge_edge_mollifier_threshold(*E))
        assert _close(D.edge_edge_mollifier(*E, eps), ipctk.edge_edge_mollifier(*E, eps))
        g = ipctk.edge_edge_mollifier_gradient(*E, eps)
        assert np.abs(D.edge_edge_mollifier_gradient(*E, eps) - g).max() <= REL * max(np.abs(g).max(), 1.0)
        H = ipctk.edge_edge_mollifier_hessian(*E, eps)
        assert np.abs(D.edge_edge_mollifier_hessian(*E, eps) - H).max() <= REL * max(np.abs(H).max(), 1.0)


def _sphere_pair(offset, rotate, seed):
    s = trimesh.creation.icosphere(subdivisions=1, radius=0.01)
    V1, F1 = np.array(s.vertices), np.array(s.faces)
    V2 = V1.copy()
    if rotate:
        R = trimesh.transformations.random_rotation_matrix(np.random.default_rng(seed).random(3))[:3, :3]
        V2 = V2 @ R.T
    V2 = V2 + offset
    n1 = len(V1)
    x = np.vstack([V1, V2])
    # both bodies self-collide, so that ipctk (which has no body filter here) tests the same pairs
    mesh = CollisionMesh.from_bodies([(0, n1, F1, True, False), (n1, n1, F1, True, False)], rest_positions=x)
    F = np.vstack([F1, F1 + n1]).astype(np.int32)
    E = ipctk.edges(F).astype(np.int32)
    cm = ipctk.CollisionMesh(np.asfortranarray(x), np.asfortranarray(E), np.asfortranarray(F))
    return mesh, cm, x


@pytest.mark.parametrize("seed,rotate", [(0, False), (1, True), (2, True), (3, True)])
def test_barrier_potential_of_a_collision_set(seed, rotate):
    dhat = 1.5e-3
    mesh, cm, x = _sphere_pair(np.array([0.0205, 0.0008, 0.0003]), rotate, seed)
    cs = BarrierContact(mesh, dhat).build(x)
    X = np.asfortranarray(x)
    nc = ipctk.NormalCollisions()
    nc.build(cm, X, dhat)
    assert cs.num_pairs == len(nc) > 0
    assert len(nc.ee_collisions) == int((cs.kinds == 3).sum())
    B = ipctk.BarrierPotential(dhat, 1.0)
    assert np.isclose(cs.energy(x), B(nc, cm, X), rtol=1e-9)
    assert _close(cs.gradient(x), B.gradient(nc, cm, X))
    n = 3 * len(x)
    for project, method in ((False, ipctk.PSDProjectionMethod.NONE), (True, ipctk.PSDProjectionMethod.CLAMP)):
        r, c, v = cs.hessian(x, project=project)
        ours = sp.coo_matrix((v, (r, c)), shape=(n, n)).toarray()
        ref = B.hessian(nc, cm, X, method).toarray()
        assert _close(ours, ref, 1e-8)
    assert np.isclose(cs.min_distance, np.sqrt(nc.compute_minimum_distance(cm, X)), rtol=1e-9)


def test_ccd_never_disagrees_with_ipctk():
    """Random sweeps of one sphere against another, including fast tangential ones: the step
    fraction we return is intersection-free and collision-free for ipctk, and never beyond
    ipctk's own collision-free step."""
    mesh, cm, x = _sphere_pair(np.array([0.025, 0.0, 0.0]), False, 0)
    n1 = len(x) // 2
    bc = BarrierContact(mesh, 1e-3)
    rng = np.random.default_rng(4)
    hits = 0
    for trial in range(60):
        x1 = x.copy()
        c = x[n1:].mean(0)
        if trial % 2:
            R = trimesh.transformations.random_rotation_matrix(rng.random(3))[:3, :3]
            x1[n1:] = (x[n1:] - c) @ R.T + c
        # fast tangential: up to 3 cm sideways while approaching by 1 cm
        x1[n1:] += [-0.01, 0.0, 0.0] + rng.normal(scale=0.01, size=3) * [0.3, 1.0, 1.0]
        t = bc.collision_free_stepsize(x, x1)
        xt = x + t * (x1 - x)
        X0, Xt = np.asfortranarray(x), np.asfortranarray(xt)
        assert not ipctk.has_intersections(cm, Xt)
        assert not bc.has_intersections(xt)
        assert ipctk.is_step_collision_free(cm, X0, Xt)
        assert t <= ipctk.compute_collision_free_stepsize(cm, X0, np.asfortranarray(x1)) + 1e-12
        hits += t < 1.0
    assert hits >= 10


def test_intersections_agree_with_ipctk():
    mesh, cm, x = _sphere_pair(np.array([0.0, 0.0, 0.0]), True, 5)
    bc = BarrierContact(mesh, 1e-3)
    n1 = len(x) // 2
    seen = set()
    for shift in np.linspace(0.0, 0.03, 13):
        y = x.copy()
        y[n1:] += [shift, 0.3 * shift, 0.0]
        ours = bc.has_intersections(y)
        assert ours == ipctk.has_intersections(cm, np.asfortranarray(y))
        seen.add(ours)
    assert seen == {True, False}
