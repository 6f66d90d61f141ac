"""Physical laws the solver must reproduce: free fall, a block resting on the table, momentum."""

import numpy as np
import pytest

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
