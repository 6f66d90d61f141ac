"""A knife cuts the carrot in two when its blade lies in the cut plane, and not when it is rolled.

All trials start from one demonstration (carrot-011, a 1.61 m/s chop 51 mm on the crown side of
the middle) on the coarse carrot with its shipped (calibrated) material. The demonstration's blade
is rolled 6.4° about its edge; the upright trial rolls it back to 0° (blade plane = cut plane up
to the heading's jitter), the others roll it about the edge through the strike point, which keeps
the path: 60° (the flat leans far out of the cut plane, the edge still meets the carrot first)
and 90° (the flat of the blade meets the carrot).

What the simulation shows: cracks opened under the upright edge grow through the section while
the knife presses (peak contact force about 70 N) until the carrot falls apart in two under the
blade (0.53 + 0.44 of its volume, by step 40). Rolled 60°, the knife presses its flat on the
carrot's round top, meets half the force and leaves it whole (also through 120 steps). Rolled 90°,
the flat touches about four times the carrot the edge does; with the calibrated brittleness
(fracture stretch 1.01) that press cracks the carrot through too, about 15 mm beside the edge's
line, so this test claims the larger contact only (see the report of issue #4: the coarse mesh
cannot concentrate the stress at the edge, and the calibrated stretch that lets an edge cut also
lets a flat break the carrot).
"""

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from toolphys.assets import load_demo, load_target, load_tool
from toolphys.sim.simulation import simulate

DEMO = "carrot-011"
STEPS = 60  # contact at step 20 (the task's 20 ms lead time); the upright split is complete at step 40


def _edge_axis():
    """The knife's edge direction at its strike point, tool frame: the long axis ⟂ the edge's normal
    (the axis the demonstrations roll the blade about)."""
    knife = load_tool("knife")
    n = np.asarray(knife.part(knife.human_strike).normal, dtype=float)
    a = np.array([1.0, 0.0, 0.0]) - n[0] * n
    return a / np.linalg.norm(a)


def _rolled(demo, angle):
    """The demonstration with the blade rolled by ``angle`` (rad) more about its edge through the
    strike point, which keeps its path."""
    s = np.asarray(demo.meta["strike_point_tool"])
    rotation = Rotation.from_quat(demo.quaternion, scalar_first=True)
    rolled = rotation * Rotation.from_rotvec(angle * _edge_axis())
    return dataclasses.replace(demo, name=f"{demo.name}-rolled", position=demo.position + rotation.apply(s) - rolled.apply(s),
                               quaternion=rolled.as_quat(scalar_first=True),
                               meta={**demo.meta, "roll": demo.meta["roll"] + angle})


@pytest.fixture(scope="module")
def trials():
    demo = load_demo(DEMO)
    upright = _rolled(demo, -demo.meta["roll"])
    chops = {"upright": upright, "rolled 60°": _rolled(upright, np.radians(60.0)),
             "rolled 90°": _rolled(upright, np.radians(90.0))}
    return {name: simulate("carrot", d, steps=STEPS, target="carrot_coarse", progress=False) for name, d in chops.items()}


def _at_contact(trace, name):
    table = trace.table
    first = int(np.argmax(table["simulation.contact_pairs"].to_numpy() > 0))
    return float(table[name][first])


def test_the_blade_angles_are_what_the_trials_claim(trials):
    assert _at_contact(trials["upright"], "action.orientation.blade") < np.radians(4.0)  # heading jitter ≤ 3°
    assert _at_contact(trials["rolled 60°"], "action.orientation.blade") == pytest.approx(np.radians(60.0), abs=np.radians(4.0))
    assert _at_contact(trials["rolled 90°"], "action.orientation.blade") > np.radians(75.0)


def test_an_upright_knife_splits_the_carrot_in_two(trials):
    effect = trials["upright"].effect
    assert effect.pieces >= 2
    assert effect.status == "cut"
    rule = effect.rule
    pieces = sorted((f for f in effect.fractions if f >= rule.min_fragment), reverse=True)
    assert pieces[1] >= rule.min_piece and sum(pieces[:2]) >= rule.min_two_largest * sum(pieces)
    # the split is under the blade: the pieces are the carrot on either side of the plane x = x_cut
    # through the contact point (crumbs and the blade's lean move a few % of the volume)
    carrot = load_target("carrot_coarse")
    corners = carrot.vertices[carrot.tets]
    volume = np.abs(np.einsum("ij,ij->i", corners[:, 1] - corners[:, 0],
                              np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 0])))
    crown_side = volume[corners.mean(axis=1)[:, 0] < load_demo(DEMO).meta["contact_point"][0]].sum() / volume.sum()
    assert min(abs(pieces[0] - crown_side), abs(pieces[1] - crown_side)) < 0.05


def test_a_knife_rolled_far_about_its_edge_does_not_cut_and_meets_less_force(trials):
    effect = trials["rolled 60°"].effect
    assert effect.status == "uncut"
    force = {name: float(t.table["simulation.contact_force"].max()) for name, t in trials.items()}
    assert force["rolled 60°"] < force["upright"]


def test_the_flat_of_the_blade_touches_more_carrot(trials):
    area = {name: float(t.table["simulation.contact_area"].max()) for name, t in trials.items()}
    assert area["rolled 90°"] > 2.0 * area["upright"]
