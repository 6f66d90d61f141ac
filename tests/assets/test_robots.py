import numpy as np
import pinocchio as pin
import pytest

from toolphys.assets.robots import list_robots, load_robot
from toolphys.errors import AssetError
from toolphys.goal import GoalSpec

DOF = {"ur5": 6, "baxter_right": 7, "human_arm": 7, "panda": 7}


@pytest.fixture(scope="module", params=sorted(DOF))
def robot(request):
    return load_robot(request.param)


def test_list_robots_names_the_shipped_ones():
    assert list_robots() == sorted(DOF)


def test_dof(robot):
    assert robot.dof == DOF[robot.name] == robot.model.nq


def test_limits_have_shape_and_are_plausible(robot):
    n = robot.dof
    for values in (robot.q_min, robot.q_max, robot.v_max, robot.tau_max, robot.q0):
        assert values.shape == (n,)
    assert np.all(robot.q_min < robot.q_max)
    assert np.all((robot.q0 >= robot.q_min) & (robot.q0 <= robot.q_max))
    # joint speeds of arms: 0.5..30 rad/s; torques 1..500 N m
    assert np.all((robot.v_max > 0.5) & (robot.v_max < 30.0))
    assert np.all((robot.tau_max >= 1.0) & (robot.tau_max < 500.0))
    assert robot.visual_model is not None and robot.visual_model.ngeoms > 0


def test_casadi_fk_equals_pinocchio(robot):
    from toolphys.plan.dynamics import Dynamics

    dyn = Dynamics(robot.model)
    fk = dyn.frame_placement(robot.ee_frame)
    data = robot.model.createData()
    fid = robot.model.getFrameId(robot.ee_frame)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(np.maximum(robot.q_min, -np.pi), np.minimum(robot.q_max, np.pi))
        pin.framesForwardKinematics(robot.model, data, q)
        p, R = fk(q)
        np.testing.assert_allclose(np.array(p).ravel(), data.oMf[fid].translation, atol=1e-12)
        np.testing.assert_allclose(np.array(R), data.oMf[fid].rotation, atol=1e-12)


def test_base_placement_is_baked_into_the_model(robot):
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, robot.q0)
    first = [j for j in range(1, robot.model.njoints) if robot.model.parents[j] == 0][0]
    # the first joint sits above the floor by about the base height
    assert data.oMi[first].translation[2] > robot.base_placement[2, 3] - 0.05


def test_a_pickled_robot_leaves_its_visual_meshes_behind_and_keeps_its_dynamics(robot):
    import pickle

    blob = pickle.dumps(robot)
    assert robot.visual_model is not None  # the caller's robot keeps its meshes
    assert len(blob) < 1_000_000  # the meshes alone pickle to 177–758 MB
    copy = pickle.loads(blob)
    assert copy.visual_model is None
    np.testing.assert_array_equal(copy.q0, robot.q0)
    np.testing.assert_array_equal(copy.tau_max, robot.tau_max)
    np.testing.assert_array_equal(copy.workspace.target_position, robot.workspace.target_position)
    q, v, a = (np.random.default_rng(k).uniform(-1, 1, robot.dof) for k in range(3))
    datas = [r.model.createData() for r in (robot, copy)]
    taus = [pin.rnea(r.model, d, q, v, a) for r, d in zip((robot, copy), datas, strict=True)]
    np.testing.assert_array_equal(taus[0], taus[1])
    ee = robot.model.getFrameId(robot.ee_frame)
    poses = [pin.updateFramePlacement(r.model, d, ee).homogeneous for r, d in zip((robot, copy), datas, strict=True)]
    np.testing.assert_array_equal(poses[0], poses[1])


def test_workspace_target_reachable_by_ik(robot):
    """A 'tool' of zero length: the gripper itself must reach 0.15 m above the target."""
    from toolphys.plan.chain import Chain
    from toolphys.plan.ik import GoalIK

    chain = Chain(robot)
    ik = GoalIK(chain)
    above = robot.workspace.target_position + np.array([0.0, 0.0, 0.15])
    goal = GoalSpec(above, [0.0, 0.0, -0.5], 0.0)
    # functional frame = the ee frame, rotated so that z is the approach axis
    _, R, p = chain.dynamics.frame_offset(robot.ee_frame)
    result = ik.solve(np.concatenate([R.reshape(-1, order="F"), p]), np.tile(p, 8), goal, n_seeds=8, seed=0)
    assert result.success, result.message
    assert robot.workspace.table_height < robot.workspace.target_position[2] + 1e-12


def test_human_arm_segment_masses_follow_de_leva():
    robot = load_robot("human_arm")
    m = robot.model
    masses = {n: m.inertias[m.getJointId(n)].mass for n in ("right_shoulder_Y", "right_elbow_Y", "right_wrist_X")}
    np.testing.assert_allclose(masses["right_shoulder_Y"], 0.0271 * 75, rtol=1e-12)
    np.testing.assert_allclose(masses["right_elbow_Y"], 0.0162 * 75, rtol=1e-12)
    np.testing.assert_allclose(masses["right_wrist_X"], 0.0061 * 75, rtol=1e-12)
    assert [m.names[j] for j in range(1, m.njoints)][:3] == ["right_shoulder_Z", "right_shoulder_X", "right_shoulder_Y"]


def test_unknown_name_lists_valid_ones():
    with pytest.raises(AssetError) as err:
        load_robot("r2d2")
    for name in DOF:
        assert name in str(err.value)


def test_urdf_with_and_without_named_frame(tmp_path):
    import example_robot_data as erd

    urdf = erd.getModelPath("ur_description/urdf/ur5_robot.urdf") + "/ur_description/urdf/ur5_robot.urdf"
    robot = load_robot(urdf, ee_frame="tool0")
    assert robot.dof == 6 and robot.name == "ur5_robot"
    with pytest.raises(AssetError) as err:
        load_robot(urdf, ee_frame="no_such_frame")
    assert "no_such_frame" in str(err.value) and "tool0" in str(err.value)
    with pytest.raises(AssetError, match="ee_frame"):
        load_robot(urdf)


def test_the_person_stands_on_the_floor():
    """The locked legs of the human model: the lowest point of its foot meshes is at z = 0."""
    import trimesh

    robot = load_robot("human_arm")
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, robot.q0)
    geometry = pin.GeometryData(robot.visual_model)
    pin.updateGeometryPlacements(robot.model, data, robot.visual_model, geometry)
    lowest = []
    for i, obj in enumerate(robot.visual_model.geometryObjects):
        if "foot" in obj.name:
            vertices = trimesh.load(obj.meshPath, force="mesh").vertices * obj.meshScale
            placed = (geometry.oMg[i].rotation @ vertices.T).T + geometry.oMg[i].translation
            lowest.append(placed[:, 2].min())
    assert len(lowest) == 2
    np.testing.assert_allclose(lowest, 0.0, atol=0.005)
