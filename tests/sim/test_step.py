"""The incremental potential of one step: its gradient (target + affine tool + contact) against
finite differences, and the assembled Hessian is symmetric positive definite."""

import numpy as np

from toolphys.sim.scene import build_scene
from toolphys.sim.settings import SimSettings
from toolphys.sim.simulation import Simulation, _StepPotential


def test_step_potential_gradient_and_hessian(build):
    target = build.box_target(size=(0.02, 0.02, 0.02), cells=(1, 1, 2))
    # the tool's bottom (1 cm below its origin) hovers 0.2 mm above the block, inside d̂ = 1 mm
    demo = build.straight_demo([0.002, 0.001, 0.0305 + 0.0002], [0.3, 0.0, -1.0])
    settings = SimSettings(dt=1e-3, dhat=1e-3, start_time=0.0, friction=0.4)
    sim = Simulation(build_scene(target, build.BoxTool(), demo, settings))
    potential = _StepPotential(sim)
    rng = np.random.default_rng(0)
    y = sim._y()
    y[: sim.n_target_dof] += rng.normal(scale=2e-5, size=sim.n_target_dof)
    y[sim.n_target_dof :] += rng.normal(scale=2e-5, size=12)
    sim._init_kappa(potential, y)
    X, cs = potential.contact_state(y)
    assert cs.num_pairs > 0  # tool–block and block–table pairs are active
    potential.friction = cs.friction(X, sim.kappa, 0.4, settings.friction_eps_v * settings.dt)
    g, H = potential.gradient_hessian(y)
    assert np.allclose(potential.gradient(y), g)
    for block in (slice(0, sim.n_target_dof), slice(sim.n_target_dof, sim.n_dof)):
        d = np.zeros_like(y)
        d[block] = rng.normal(size=d[block].size)
        d *= 1e-7 / np.abs(d).max()
        fd = (potential.energy(y + d) - potential.energy(y - d)) / 2
        assert abs(fd - g @ d) < 1e-5 * abs(g @ d) + 1e-18
    dense = H.toarray()
    assert np.allclose(dense, dense.T, atol=1e-12 * np.abs(dense).max())
    assert np.linalg.eigvalsh(dense).min() > 0


def test_growing_the_pattern_keeps_the_matrix(build):
    target = build.box_target(size=(0.02, 0.02, 0.02), cells=(2, 1, 1))
    sim = Simulation(build_scene(target, None, None, SimSettings()))
    potential = _StepPotential(sim)
    y = sim._y()
    sim._init_kappa(potential, y)
    _, H = potential.gradient_hessian(y)
    old_nnz = sim.pattern["nnz"]
    # two vertices of different cells (no shared tet): entries outside the element pattern
    rows, cols = np.array([0, 3 * 11]), np.array([3 * 11, 0])
    missing = H.toarray()[rows, cols]
    assert np.all(missing == 0)
    data = sim.grow_pattern(rows, cols, H.data)
    assert sim.pattern["nnz"] == old_nnz + 2
    _, H2 = potential.gradient_hessian(y)
    assert np.allclose(H2.toarray(), H.toarray())
    assert np.allclose(np.sort(data), np.sort(np.concatenate([H.data, [0.0, 0.0]])))


def test_target_topology_can_be_swapped_mid_run(build):
    """What fracture does: duplicate vertices, rebuild surface, masses, contact and pattern."""
    target = build.box_target(size=(0.02, 0.02, 0.02), cells=(2, 1, 1))
    sim = Simulation(build_scene(target, None, None, SimSettings(dt=2e-3)))
    sim.step()
    body = sim.target
    n = body.n_vertices
    # split the block along x = 0: vertices on that plane get a copy used by the tets at x > 0
    on_plane = np.flatnonzero(np.isclose(body.rest[:, 0], 0.0))
    copy_of = {int(v): n + k for k, v in enumerate(on_plane)}
    right = body.rest[body.tets].mean(axis=1)[:, 0] > 0
    tets = body.tets.copy()
    for e in np.flatnonzero(right):
        tets[e] = [copy_of.get(int(v), int(v)) for v in tets[e]]
    source = np.concatenate([np.arange(n), on_plane])
    new_body = body.with_topology(tets, source)
    assert np.isclose(new_body.mass.sum(), body.mass.sum())
    assert new_body.surface.shape[0] > body.surface.shape[0]  # the two new inner faces
    x, v = sim.x[source].copy(), sim.v[source].copy()
    x[n:, 0] += 0.2 * sim.settings.dhat  # open the crack a little (no contact at zero distance)
    sim.set_target(new_body, x, v)
    sim.step()
    sim.step()
    trace = sim.trace
    assert trace.positions(1).shape[0] == n and trace.positions(3).shape[0] == n + on_plane.size
    assert not sim.contact.has_intersections(sim.full_positions(sim.x, sim.q))
    vertices, faces = trace.surface(3)
    assert faces.max() < vertices.shape[0]
