"""The human arm with the hammer (paper Fig. 4): the person's strike on the walnut.

Given the part a person holds (the handle's −y side, p3, in the right hand's power grip, see
test_human_grip.py), the cheapest strike of the whole hammer is with the head's face at the power
grip's roll: the other striking parts and rolls either cannot reach the walnut or cost more. The
strategy is then checked independently of the planner with pinocchio.

Over every grasp part the person's strategy is *not* among the cheapest in this model (Fig. 4 at
full size, 40 knots, every handle band held from both sides: the cheapest strike of the handle
with the face, p2_back → p6, is 11th of 61 valid strategies at 0.330, this grip p3 → p6 25th at
0.367, against 0.277 for holding the handle under the head, p4, and striking with the butt, p1):
strikes along the handle's axis (the butt, the head's end p5) cost less, because at the walnut,
which lies below the resting hand, the face strike needs the arm nearly straight (elbow at 30°),
where shoulder and elbow barely move the face downwards, so the face's speed comes from the wrist
at its 12 rad/s limits. The ranking asserted here is therefore the one among the person's own
grip.
"""

import math

import numpy as np
import pinocchio as pin
import pytest

from tests.plan.rollout import aba_rollout
from toolphys.assets import load_robot, load_target, load_tool
from toolphys.evaluate.experiments.settings import strike_goal
from toolphys.plan.planner import limit_violations
from toolphys.plan.strategy_search import search

KNOTS = 12


@pytest.fixture(scope="module")
def arm():
    return load_robot("human_arm")


@pytest.fixture(scope="module")
def hammer():
    return load_tool("hammer")


@pytest.fixture(scope="module")
def goal(arm):
    return strike_goal(arm, load_target("walnut"))


@pytest.fixture(scope="module")
def persons_grip(arm, hammer, goal):
    # the person's side of the handle only (its other side, p3_back, is the left hand's power grip)
    return search(arm, hammer, goal, affordances=[hammer.human_grasp], band_backs=False, knots=KNOTS, compile=True)


def test_with_the_persons_grip_the_cheapest_strike_is_the_face_in_the_power_grip(persons_grip, hammer):
    best = persons_grip.best
    assert (best.affordance, best.functional) == (hammer.human_grasp, hammer.human_strike)
    assert best.grasp_roll == pytest.approx(1.5 * math.pi)
    valid = [s for s in persons_grip.strategies if s.ok]
    assert len(valid) >= 2  # a ranking, not a lone survivor
    assert all(s.total > best.total for s in valid[1:])


def test_the_persons_strike_brings_the_face_down_onto_the_walnut(persons_grip, arm, hammer, goal):
    from toolphys.plan.vkc import build_vkc

    s = persons_grip.best
    tr = s.trajectory
    assert not limit_violations(arm, tr["q"], tr["qdot"], tr["u"])
    vkc = build_vkc(arm, hammer, s.affordance, s.functional, s.grasp_roll)
    q, v = aba_rollout(vkc, arm.q0, tr["t"], tr["u"])
    data = vkc.model.createData()
    fid = vkc.model.getFrameId(vkc.functional_frame)
    pin.computeJointJacobians(vkc.model, data, q)
    pin.framesForwardKinematics(vkc.model, data, q)
    face = data.oMf[fid]
    J = pin.getFrameJacobian(vkc.model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
    # tolerance: IPOPT's constraint tolerance (1e-8) amplified over the rollout
    np.testing.assert_allclose(face.translation, goal.contact_point, atol=1e-5)
    np.testing.assert_allclose(J @ v, goal.v_tool, atol=1e-4)
    assert np.arccos(np.clip(face.rotation[:, 2] @ goal.v_tool / goal.speed, -1, 1)) == pytest.approx(goal.d_tool, abs=2e-3)
