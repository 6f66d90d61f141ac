"""Fracture inside a simulation: strike speed against effect, mass, and no intersection ever."""

import numpy as np
import pytest

import toolphys
from toolphys.assets import list_demos

#: a material soft and brittle enough that the coarse walnut breaks within a few dozen steps
BRITTLE = {"E": 5e6, "fracture_stretch": 1.03}
STEPS = 45  # contact starts at step 20 (the task's 0.02 s lead time)


def _speed_ordered_demos():
    demos = sorted((toolphys.load_demo(n) for n in list_demos("walnut")), key=lambda d: d.meta["strike_speed"])
    return [demos[0], demos[12], demos[26]]  # about 0.6, 1.5 and 3.3 m/s


class Checks:
    """Observer: exact intersection test and total target mass at every frame."""

    def __init__(self):
        self.intersections = []
        self.masses = []

    def __call__(self, sim, row):
        self.intersections.append(sim.contact.has_intersections(sim.full_positions(sim.x, sim.q)))
        self.masses.append(float(sim.target.mass.sum()))


@pytest.fixture(scope="module")
def sweep():
    runs = []
    for demo in _speed_ordered_demos():
        checks = Checks()
        trace = toolphys.simulate("walnut", demo, steps=STEPS, target="walnut_coarse", material=BRITTLE,
                                  progress=False, observers=[checks])
        runs.append((demo, trace, checks))
    return runs


def test_a_slow_tap_leaves_one_piece_and_a_hard_strike_breaks_it(sweep):
    (_, slow, _), _, (_, hard, _) = sweep
    assert slow.effect.pieces == 1 and slow.effect.status == "uncracked"
    assert hard.effect.pieces >= 2 and hard.effect.status != "uncracked"


def test_damage_does_not_decrease_with_strike_speed(sweep):
    # noise allowance: none needed at these well separated speeds (0.6, 1.5, 3.3 m/s)
    speeds = [demo.meta["strike_speed"] for demo, _, _ in sweep]
    broken = [trace.effect.broken_fraction for _, trace, _ in sweep]
    pieces = [trace.effect.pieces for _, trace, _ in sweep]
    order = ["uncracked", "cracked", "smashed"]
    statuses = [order.index(trace.effect.status) for _, trace, _ in sweep]
    assert speeds == sorted(speeds)
    assert broken == sorted(broken) and pieces == sorted(pieces) and statuses == sorted(statuses)


def test_mass_is_conserved_and_nothing_intersects_through_fracture(sweep):
    for _, _, checks in sweep:
        assert len(checks.intersections) == STEPS + 1 and not any(checks.intersections)
        assert np.allclose(checks.masses, checks.masses[0], rtol=1e-12)
    _, hard, _ = sweep[-1]
    assert any(e.get("new_vertices", 0) > 0 for e in hard.events)  # the topology did change
    assert len(hard.positions(-1)) > len(hard.positions(0))


def test_effect_columns_follow_the_fragments(sweep):
    _, hard, _ = sweep[-1]
    table = hard.table
    assert table["effect.pieces"][-1] == hard.effect.pieces
    assert table["effect.largest_fragment"][-1] == pytest.approx(hard.effect.largest_fragment)
    assert np.all(np.diff(table["simulation.broken_faces"].to_numpy()) >= 0)
    assert table["effect.broken_fraction"][-1] == pytest.approx(hard.effect.broken_fraction)
    assert 0.0 < table["effect.broken_fraction"][-1] < 1.0
