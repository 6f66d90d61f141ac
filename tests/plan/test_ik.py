"""The paper's goal pose by IK: the functional part at the contact, its normal at d_tool to v_tool."""

import numpy as np
import pinocchio as pin
import pytest

from toolphys.assets.robots import load_robot
from toolphys.goal import GoalSpec
from toolphys.plan.chain import Chain, functional_values
from toolphys.plan.ik import GoalIK, normal_plane
from toolphys.plan.vkc import build_vkc


@pytest.fixture(scope="module")
def ur5():
    return load_robot("ur5")


@pytest.fixture(scope="module")
def ik(ur5):
    return GoalIK(Chain(ur5))


@pytest.mark.parametrize("v_tool", [(0.0, 0.0, -1.5), (0.6, -0.3, -1.0), (1.0, 0.0, 0.0)])
def test_the_normal_plane_is_an_orthonormal_basis_completed_by_the_velocity(v_tool):
    e1, e2 = normal_plane(v_tool)
    v_hat = np.asarray(v_tool) / np.linalg.norm(v_tool)
    np.testing.assert_allclose(np.array([e1, e2, v_hat]) @ np.array([e1, e2, v_hat]).T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(np.cross(e1, e2), v_hat, atol=1e-12)


@pytest.mark.parametrize("d_tool", [0.0, 0.4, 0.5 * np.pi])
def test_the_goal_pose_puts_the_face_on_the_contact_at_the_angle_d_tool(ur5, ik, hammer, d_tool):
    goal = GoalSpec(ur5.workspace.target_position + [0.0, 0.0, 0.03], [0.0, 0.0, -1.0], d_tool)
    vkc = build_vkc(ur5, hammer, "handle_side", "face", 0.5 * np.pi)
    result = ik.solve(functional_values(vkc), vkc.box_values(), goal, n_seeds=6, seed=0)
    assert np.isfinite(result.position_error), result.message
    data = vkc.model.createData()
    pin.framesForwardKinematics(vkc.model, data, result.q)
    face = data.oMf[vkc.model.getFrameId(vkc.functional_frame)]
    np.testing.assert_allclose(face.translation, goal.contact_point, atol=1e-6)
    angle = np.arccos(np.clip(face.rotation[:, 2] @ goal.v_tool / goal.speed, -1.0, 1.0))
    assert angle == pytest.approx(d_tool, abs=1e-4)
    assert np.all(result.q >= ur5.q_min) and np.all(result.q <= ur5.q_max)
