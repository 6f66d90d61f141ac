"""Physical laws the solver must reproduce: free fall, a block resting on the table, momentum, the
table's force on the tool."""

import numpy as np
import pytest

from toolphys.kernels.barrier import barrier
from toolphys.sim.affine_tool import AffineTool, pose_to_q
from toolphys.sim.scene import Scene, TargetBody, build_scene
from toolphys.sim.settings import SimSettings
from toolphys.sim.simulation import Simulation

G = 9.81


def _fall(build, dt, duration=0.05):
    target = build.box_target(cells=(1, 1, 1), origin=(0.0, 0.0, 0.5))
    settings = SimSettings(dt=dt, steps=int(round(duration / dt)), table=False, newton_tolerance=1e-6)
    trace = Simulation(build_scene(target, None, None, settings)).run()
    drop = trace.positions(-1)[:, 2].mean() - target.vertices[:, 2].mean()
    return drop, trace


def test_free_fall_matches_implicit_euler_and_converges_at_first_order(build):
    duration = 0.05
    errors = []
    for dt in (5e-3, 2.5e-3):
        drop, trace = _fall(build, dt, duration)
        n = int(round(duration / dt))
        # implicit Euler under constant gravity: z_N = −g h² N(N+1)/2 exactly
        assert drop == pytest.approx(-G * dt * dt * n * (n + 1) / 2, rel=1e-6)
        # a free body does not deform
        assert trace.table["simulation.energy.elastic"].max() < 1e-12
        errors.append(abs(drop - (-0.5 * G * duration**2)))
    rate = np.log2(errors[0] / errors[1])
    assert rate == pytest.approx(1.0, abs=0.05)
    assert errors[1] == pytest.approx(G * duration * 2.5e-3 / 2, rel=1e-3)


def test_block_on_table_settles_with_reaction_equal_to_weight(build):
    target = build.box_target(size=(0.02, 0.02, 0.02), cells=(2, 2, 2))
    settings = SimSettings(dt=5e-3, steps=80, dhat=1e-3, newton_tolerance=1e-5)
    scene = build_scene(target, None, None, settings)
    trace = Simulation(scene).run()
    weight = scene.target.mass.sum() * G
    last = trace.table.tail(10)
    # tolerance 0.1 % of the weight once settled (implicit Euler damps the bounce in ~0.2 s)
    assert np.allclose(last["table_force_z"].to_numpy(), weight, rtol=1e-3)
    assert last["simulation.energy.kinetic"].max() < 1e-9
    # it rests above the table, inside the barrier's activation distance
    z_min = trace.positions(-1)[:, 2].min()
    assert 0.0 < z_min < settings.dhat


def test_momentum_is_conserved_when_a_free_tool_hits_a_block(build):
    """No gravity, no table, no grip: the tool–block system's momentum is constant."""
    settings = SimSettings(dt=1e-3, steps=25, dhat=5e-4, table=False, gravity=(0.0, 0.0, 0.0),
                           newton_tolerance=1e-6, grip_stiffness=0.0, grip_damping=0.0)
    target = build.box_target(size=(0.02, 0.02, 0.02), cells=(2, 2, 2), origin=(-0.01, -0.01, 0.0))
    body = TargetBody.from_mesh("block", target.vertices, target.tets, target.surface, target.material)
    box = build.BoxTool(extents=(0.03, 0.03, 0.01), density=2000.0)
    tool = AffineTool.from_mesh("tool", box.mesh.vertices, box.mesh.faces, mass=box.mass, stiffness=1e8)
    q0 = pose_to_q(np.eye(3), [0.0, 0.0, 0.02 + 0.005 + 0.002])
    qdot0 = np.zeros(12)
    qdot0[2] = -2.0
    scene = Scene(target=body, x0=body.rest.copy(), v0=np.zeros_like(body.rest), settings=settings,
                  tool=tool, q0=q0, qdot0=qdot0)
    sim = Simulation(scene)
    p0 = tool.momentum(qdot0)
    momenta = []
    for _ in range(settings.steps):
        sim.step()
        momenta.append(body.mass @ sim.v + tool.momentum(sim.qdot))
    momenta = np.array(momenta)
    assert sim.trace.table["simulation.contact_force"].max() > 1.0  # they did collide
    block_momentum = body.mass @ sim.v
    assert block_momentum[2] < -0.2 * abs(p0[2])  # and momentum was transferred
    assert np.abs(momenta - p0).max() < 1e-4 * np.linalg.norm(p0)


def test_table_force_on_the_tool_is_minus_the_barrier_gradient_of_its_table_pairs(build):
    """A tilted tool box just above the table (two corners inside d̂, two beyond), the block
    resting on the table apart from it: the table's force on the tool is ``−∇(κ Σ b(z², d̂²))/h²``
    over the tool's vertices (central differences of the barrier), and the tool, touching only
    the table, puts no force on the block."""
    dhat, kappa, dt = 1e-3, 1e6, 1e-3
    settings = SimSettings(dt=dt, dhat=dhat, barrier_stiffness=kappa)
    target = build.box_target(size=(0.02, 0.02, 0.02), cells=(1, 1, 1), origin=(0.05, 0.05, 5e-4))
    body = TargetBody.from_mesh("block", target.vertices, target.tets, target.surface, target.material)
    box = build.BoxTool(extents=(0.03, 0.03, 0.01), density=2000.0)
    tool = AffineTool.from_mesh("tool", box.mesh.vertices, box.mesh.faces, mass=box.mass, stiffness=1e8)
    tilt = 0.04  # rad about x: the bottom corners at 0.8 mm ∓ 0.6 mm
    c, s = np.cos(tilt), np.sin(tilt)
    R = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    q0 = pose_to_q(R, [0.0, 0.0, 8e-4 + 0.005 * c])
    scene = Scene(target=body, x0=body.rest.copy(), v0=np.zeros_like(body.rest), settings=settings,
                  tool=tool, q0=q0, qdot0=np.zeros(12))
    sim = Simulation(scene)
    n = body.n_vertices
    X = sim.full_positions(sim.x, sim.q)
    z = X[n:, 2]
    assert ((z > 0.0) & (z < dhat)).sum() == 2 and (z < 1.5 * dhat).sum() == 4
    cs = sim.contact.build(X)

    def table_energy(z_tool):
        near = z_tool[z_tool < dhat]
        return kappa * sum(barrier(zi * zi, dhat * dhat) for zi in near) / (dt * dt)

    step = 1e-9
    expected = np.zeros(3)
    for i in range(z.size):
        up, down = z.copy(), z.copy()
        up[i] += step
        down[i] -= step
        expected[2] -= (table_energy(up) - table_energy(down)) / (2 * step)
    force = sim._plane_force_on_tool(X, cs)
    assert force[2] > 0.0
    assert force[:2].tolist() == [0.0, 0.0]
    assert force[2] == pytest.approx(expected[2], rel=1e-6)
    row = sim._row(0, 0, 0.0, cs.min_distance, 0.0, X, cs)
    assert row["simulation.contact_force"] <= 1e-12 * force[2]
    assert row["table_force_z"] > 0.0  # the table still pushes the block up
