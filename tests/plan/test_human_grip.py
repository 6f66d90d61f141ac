"""The person's hammer grip on the right human arm (issue 7, paper Fig. 4).

A right hand holds a hammer in a power grip: the handle across the palm, the head beyond the
thumb, the striking face pointing the way the fingers point (the face is brought down by ulnar
deviation and elbow extension). In the anatomical posture (q = 0) of the right arm the fingers
point down (−z), the palm faces forward (+x) and the thumb is lateral (−y, away from the midline).
"""

import numpy as np
import pinocchio as pin
import pytest

from toolphys.assets import load_tool
from toolphys.assets.robots import load_robot
from toolphys.plan.strategy_search import DEFAULT_ROLLS
from toolphys.plan.vkc import build_vkc

FINGERS, PALM, THUMB = np.array([0.0, 0.0, -1.0]), np.array([1.0, 0.0, 0.0]), np.array([0.0, -1.0, 0.0])


@pytest.fixture(scope="module")
def arm():
    return load_robot("human_arm")


@pytest.fixture(scope="module")
def shipped_hammer():
    return load_tool("hammer")


def _grip(arm, tool, affordance, roll):
    """World directions at q = 0 of the tool's handle axis (butt → head) and of the face normal."""
    vkc = build_vkc(arm, tool, affordance, tool.human_strike, roll)
    data = vkc.model.createData()
    pin.framesForwardKinematics(vkc.model, data, np.zeros(arm.dof))
    R_tool = data.oMf[vkc.model.getFrameId(vkc.tool_frame)].rotation
    R_palm = data.oMf[vkc.model.getFrameId(arm.ee_frame)].rotation
    face = data.oMf[vkc.model.getFrameId(vkc.functional_frame)].rotation[:, 2]
    return R_tool[:, 0], face, R_palm


def test_the_palm_frame_is_anatomical(arm, shipped_hammer):
    _, _, R_palm = _grip(arm, shipped_hammer, "p3", 0.0)
    np.testing.assert_allclose(R_palm[:, 2], PALM, atol=1e-9)  # approach axis: out of the palm
    np.testing.assert_allclose(R_palm[:, 0], FINGERS, atol=1e-9)


def test_the_right_hand_power_grip_holds_the_handle_side_facing_minus_y(arm, shipped_hammer):
    handle, face, _ = _grip(arm, shipped_hammer, "p3", 1.5 * np.pi)
    np.testing.assert_allclose(handle, THUMB, atol=0.02)
    np.testing.assert_allclose(face, FINGERS, atol=1e-9)


def test_the_plus_y_handle_side_is_not_a_right_hand_power_grip(arm, shipped_hammer):
    """p2 (normal +y, the hammer's ``human_grasp`` in December 2026) puts the palm on the left of
    the handle: at every roll either the head is on the little-finger side or the face points
    back at the wrist — a left hand's grip."""
    for roll in DEFAULT_ROLLS:
        handle, face, _ = _grip(arm, shipped_hammer, "p2", roll)
        assert not (handle @ THUMB > 0.9 and face @ FINGERS > 0.9), roll


def test_the_shipped_hammer_is_held_in_a_right_hand_power_grip(arm, shipped_hammer):
    grips = [_grip(arm, shipped_hammer, shipped_hammer.human_grasp, roll)[:2] for roll in DEFAULT_ROLLS]
    assert any(handle @ THUMB > 0.9 and face @ FINGERS > 0.9 for handle, face in grips)


@pytest.mark.parametrize("band", ["p0", "p2", "p4"])
def test_the_other_side_of_a_plus_y_handle_band_is_the_right_hand_power_grip(arm, shipped_hammer, band):
    """Held from their other side (``_back``, `toolphys.assets.tool_parts.back_side`) the +y
    handle bands take the person's grip: the head beyond the thumb, the face along the fingers."""
    handle, face, _ = _grip(arm, shipped_hammer, band + "_back", 1.5 * np.pi)
    np.testing.assert_allclose(handle, THUMB, atol=0.02)
    np.testing.assert_allclose(face, FINGERS, atol=0.02)
