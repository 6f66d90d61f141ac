import numpy as np
import pinocchio as pin
import pytest

from toolphys.assets.robots import load_robot
from toolphys.errors import PlanningError
from toolphys.plan.vkc import build_vkc


@pytest.fixture(scope="module")
def ur5():
    return load_robot("ur5")


def _world(model, q, frame):
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return data.oMf[model.getFrameId(frame)]


@pytest.mark.parametrize("roll", [0.0, 1.1, -2.5])
def test_gripper_approaches_the_affordance_part_along_its_normal(ur5, hammer, roll):
    vkc = build_vkc(ur5, hammer, "handle_side", "face", roll)
    q = np.array([0.3, -1.2, 1.4, -0.5, 0.7, 0.2])
    ee = _world(vkc.model, q, ur5.ee_frame)
    tool = _world(vkc.model, q, vkc.tool_frame)
    aff = hammer.part("handle_side")
    center_world = tool.rotation @ aff.center + tool.translation
    normal_world = tool.rotation @ aff.normal
    np.testing.assert_allclose(center_world, ee.translation, atol=1e-12)
    np.testing.assert_allclose(normal_world, -ee.rotation[:, 2], atol=1e-12)
    # ee_T_part = Rz(roll) Rx(pi): the part x axis is (cos roll, sin roll, 0) in the ee frame
    part_x = tool.rotation @ aff.frame[:3, 0]
    cos = part_x @ ee.rotation[:, 0]
    sin = part_x @ ee.rotation[:, 1]
    np.testing.assert_allclose(np.arctan2(sin, cos), roll, atol=1e-12)


def test_functional_frame_is_the_part_centre_with_outward_normal(ur5, hammer):
    vkc = build_vkc(ur5, hammer, "handle_side", "face", 0.4)
    q = np.array([0.1, -1.0, 1.0, -1.0, 0.5, 0.0])
    tool = _world(vkc.model, q, vkc.tool_frame)
    f = _world(vkc.model, q, vkc.functional_frame)
    face = hammer.part("face")
    np.testing.assert_allclose(f.translation, tool.rotation @ face.center + tool.translation, atol=1e-12)
    np.testing.assert_allclose(f.rotation[:, 2], tool.rotation @ face.normal, atol=1e-12)


def test_tool_mass_and_inertia_are_appended(ur5, hammer):
    vkc = build_vkc(ur5, hammer, "handle_side", "face", 0.0)
    before, after = ur5.model.inertias[vkc.joint], vkc.model.inertias[vkc.joint]
    np.testing.assert_allclose(after.mass - before.mass, hammer.mass, rtol=1e-12)
    # gravity torque of the loaded arm grows by the tool's weight times its lever arm
    q = np.array([0.0, -1.2, 1.2, -1.0, 0.3, 0.0])
    g0 = pin.computeGeneralizedGravity(ur5.model, ur5.model.createData(), q)
    g1 = pin.computeGeneralizedGravity(vkc.model, vkc.model.createData(), q)
    data = vkc.model.createData()
    pin.framesForwardKinematics(vkc.model, data, q)
    tool = data.oMf[vkc.model.getFrameId(vkc.tool_frame)]
    com = tool.rotation @ hammer.center_of_mass + tool.translation
    base = data.oMi[1]
    axis = base.rotation[:, 2]
    lever = np.cross(axis, com - base.translation)
    np.testing.assert_allclose(g1[0] - g0[0], hammer.mass * 9.81 * lever[2], atol=1e-9)


def test_unknown_or_repeated_part_is_a_planning_error(ur5, hammer):
    with pytest.raises(PlanningError, match=r"no part 'blade'; valid: handle_top, handle_bottom"):
        build_vkc(ur5, hammer, "blade", "face", 0.0)
    with pytest.raises(PlanningError, match="must differ"):
        build_vkc(ur5, hammer, "face", "face", 0.0)


def test_a_handle_band_is_held_from_its_other_side_by_name(ur5):
    from toolphys.assets import load_tool
    from toolphys.assets.tool_parts import back_side

    hammer = load_tool("hammer")
    vkc = build_vkc(ur5, hammer, "p0_back", "p6", 0.0)
    assert vkc.affordance.name == "p0_back"
    back = back_side(hammer.mesh, hammer.part("p0"))
    q = np.array([0.3, -1.2, 1.4, -0.5, 0.7, 0.2])
    ee, tool = _world(vkc.model, q, ur5.ee_frame), _world(vkc.model, q, vkc.tool_frame)
    np.testing.assert_allclose(tool.rotation @ back.center + tool.translation, ee.translation, atol=1e-12)
    np.testing.assert_allclose(tool.rotation @ back.normal, -ee.rotation[:, 2], atol=1e-12)
    # the hand is on the other side of the handle from the band's own grasp
    front = build_vkc(ur5, hammer, "p0", "p6", 0.0)
    ee_front = _world(front.model, q, ur5.ee_frame)
    tool_front = _world(front.model, q, front.tool_frame)
    assert (tool.rotation.T @ ee.rotation[:, 2]) @ (tool_front.rotation.T @ ee_front.rotation[:, 2]) < -0.95


def test_a_bands_back_is_the_same_part_and_sideless_parts_have_none(ur5):
    from toolphys.assets import load_tool

    hammer = load_tool("hammer")
    with pytest.raises(PlanningError, match="must differ, 'p0_back' and 'p0' are the same part"):
        build_vkc(ur5, hammer, "p0_back", "p0", 0.0)
    with pytest.raises(PlanningError, match=r"no part 'p6_back'.*other sides: .*\(p0_back\), .*\(p2_back\)"):
        build_vkc(ur5, hammer, "p6_back", "p0", 0.0)


def test_a_part_by_its_label_is_the_part_by_its_index_name(ur5):
    from toolphys.assets import load_tool

    hammer = load_tool("hammer")
    face, handle = hammer.part(hammer.human_strike), hammer.part(hammer.human_grasp)
    by_label = build_vkc(ur5, hammer, handle.label + "_back", face.label, 0.5)
    by_name = build_vkc(ur5, hammer, handle.name + "_back", face.name, 0.5)
    assert (by_label.affordance.name, by_label.functional.name) == (by_name.affordance.name, by_name.functional.name)
    np.testing.assert_array_equal(by_label.joint_T_functional, by_name.joint_T_functional)
    np.testing.assert_array_equal(by_label.joint_T_tool, by_name.joint_T_tool)
    with pytest.raises(PlanningError, match="are the same part"):
        build_vkc(ur5, hammer, handle.label + "_back", handle.name, 0.0)
