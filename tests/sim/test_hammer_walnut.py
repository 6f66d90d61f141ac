"""A hammer swung at the walnut at 5 m/s never intersects it nor the table (exact test, every step)."""

import numpy as np

import toolphys
from toolphys.sim.scene import build_scene
from toolphys.sim.settings import SimSettings
from toolphys.sim.simulation import Simulation


def test_hammer_strike_at_5_m_s_stays_intersection_free(build):
    walnut = toolphys.load_target("walnut_coarse")
    hammer = toolphys.load_tool("hammer")
    strike = np.array([0.285, 0.0, -0.045])  # centre of the hammer's striking face, tool frame
    top = walnut.vertices[:, 2].max()
    start = np.array([0.0, 0.0, top + 0.003]) - strike  # face 3 mm above the walnut
    demo = build.straight_demo(start, [0.0, 0.0, -5.0], duration=0.1)
    settings = SimSettings.from_dict(toolphys.load_task("walnut").sim).replace(steps=8, start_time=0.0)
    checks = []

    def no_intersection(sim, row):
        X = sim.full_positions(sim.x, sim.q)
        checks.append(sim.contact.has_intersections(X))
        row["checked_intersection"] = True

    sim = Simulation(build_scene(walnut, hammer, demo, settings), observers=[no_intersection])
    trace = sim.run()
    assert len(checks) == settings.steps + 1 and not any(checks)  # the initial frame and every step
    table = trace.table
    assert table["simulation.contact_force"].max() > 100.0  # it did strike (N)
    assert (table["min_distance"].to_numpy()[1:] > 0).all()
    # the hammer was slowed by the walnut: the grip alone would keep it at 5 m/s
    assert table["tool_velocity_z"].to_numpy()[-1] > -4.5
