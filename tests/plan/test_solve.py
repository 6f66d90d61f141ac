"""A solved strategy checked independently of the planner (pinocchio, limits, costs)."""

import numpy as np
import pinocchio as pin
import pytest

from tests.plan.rollout import aba_rollout, functional_state
from toolphys.assets.robots import load_robot
from toolphys.goal import GoalSpec
from toolphys.plan import Planner, Strategy
from toolphys.plan.planner import limit_violations

KNOTS = 12


@pytest.fixture(scope="module")
def planners(ur5):
    return {t: Planner(ur5, knots=KNOTS, transcription=t) for t in ("inverse", "forward")}


@pytest.fixture(scope="module")
def solved(planners, hammer, goal):
    return {
        (t, mode): planners[t].solve(hammer, "handle_side", "face", goal, grasp_roll=np.pi / 2, goal_mode=mode)
        for t in planners for mode in ("two_step", "in_ocp")
    }


@pytest.mark.parametrize("transcription", ["inverse", "forward"])
@pytest.mark.parametrize("mode", ["two_step", "in_ocp"])
def test_torques_integrated_by_pinocchio_reach_the_goal(solved, ur5, goal, transcription, mode):
    s = solved[(transcription, mode)]
    assert s.ok, s.status
    tr = s.trajectory
    position, velocity, normal = functional_state(s.vkc, *aba_rollout(s.vkc, ur5.q0, tr["t"], tr["u"]))
    # tolerance: IPOPT's constraint tolerance (1e-8) amplified over the rollout
    np.testing.assert_allclose(position, goal.contact_point, atol=1e-5)
    np.testing.assert_allclose(velocity, goal.v_tool, atol=1e-4)
    assert np.arccos(np.clip(normal @ goal.v_tool / goal.speed, -1, 1)) == pytest.approx(goal.d_tool, abs=2e-3)


@pytest.mark.parametrize("key", [("inverse", "two_step"), ("forward", "in_ocp")])
def test_every_limit_holds_at_every_knot(solved, ur5, key):
    s = solved[key]
    tr = s.trajectory
    assert limit_violations(ur5, tr["q"], tr["qdot"], tr["u"]) == []
    assert np.all(tr["q"] >= ur5.q_min) and np.all(tr["q"] <= ur5.q_max)
    assert np.all(np.abs(tr["qdot"]) <= ur5.v_max * (1 + 1e-6))
    assert np.all(np.abs(tr["u"]) <= ur5.tau_max * (1 + 1e-6))
    np.testing.assert_allclose(tr["q"][0], ur5.q0)
    np.testing.assert_allclose(tr["qdot"][0], 0.0)


def test_cost_recomputed_from_the_trajectory_with_rnea(solved, ur5):
    s = solved[("forward", "two_step")]
    tr, model = s.trajectory, s.vkc.model
    data = model.createData()
    h = np.diff(tr["t"])
    a = np.diff(tr["qdot"], axis=0) / h[:, None]
    tau = np.array([pin.rnea(model, data, tr["q"][k], tr["qdot"][k], a[k]) for k in range(len(h))])
    np.testing.assert_allclose(tau, tr["u"], atol=1e-6 * ur5.tau_max.max())
    C_u = np.sum(h * np.sum(tau**2 / ur5.tau_max**2, axis=1))
    C_qdot = np.sum(h * np.sum(tr["qdot"][1:] ** 2 / ur5.v_max**2, axis=1))
    assert s.cost["C_u"] == pytest.approx(C_u, rel=1e-5)
    assert s.cost["C_qdot"] == pytest.approx(C_qdot, rel=1e-9)
    assert s.cost["total"] == pytest.approx(C_u + C_qdot + tr["t"][-1], rel=1e-5)


def test_transcriptions_agree(solved):
    a, b = solved[("inverse", "two_step")], solved[("forward", "two_step")]
    assert a.cost["total"] == pytest.approx(b.cost["total"], rel=1e-3)


def test_in_ocp_goal_never_costs_more_than_two_step(planners, hammer, goal, solved):
    for t in planners:
        assert solved[(t, "in_ocp")].cost["total"] <= solved[(t, "two_step")].cost["total"] + 1e-9
    lower = 0
    for aff, fun, roll in [("handle_top", "peen", 0.0), ("handle_bottom", "face", -np.pi / 2)]:
        two = planners["inverse"].solve(hammer, aff, fun, goal, grasp_roll=roll, goal_mode="two_step")
        inside = planners["inverse"].solve(hammer, aff, fun, goal, grasp_roll=roll, goal_mode="in_ocp")
        if two.ok:
            assert inside.ok and inside.cost["total"] <= two.cost["total"] + 1e-9
            lower += inside.cost["total"] < two.cost["total"] - 1e-6
    assert lower >= 1, "the free goal pose should lower the cost in at least one case"


def test_unreachable_goal_gives_a_status_not_an_exception(planners, hammer, ur5):
    far = GoalSpec(ur5.workspace.target_position + [3.0, 0.0, 0.0], [0.0, 0.0, -1.0], 0.0)
    for mode in ("two_step", "in_ocp"):
        s = planners["inverse"].solve(hammer, "handle_side", "face", far, goal_mode=mode)
        assert not s.ok and s.status.startswith("unreachable")
        assert np.isinf(s.total)


def test_unknown_part_gives_an_invalid_status(planners, hammer, goal):
    s = planners["inverse"].solve(hammer, "blade", "face", goal)
    assert s.status.startswith("invalid: tool 'box_hammer' has no part 'blade'; valid: handle_top")


def test_strategy_round_trips(solved, tmp_path):
    s = solved[("inverse", "in_ocp")]
    s.save(tmp_path / "best")
    back = Strategy.load(tmp_path / "best.json")
    for key in ("t", "q", "qdot", "u"):
        np.testing.assert_array_equal(back.trajectory[key], s.trajectory[key])
    assert back.cost == s.cost and back.status == s.status and back.goal.to_dict() == s.goal.to_dict()
    assert (back.affordance, back.functional, back.grasp_roll) == (s.affordance, s.functional, s.grasp_roll)


def test_an_infeasible_strategy_without_a_trajectory_round_trips(tmp_path):
    """The kinematic baseline's strategy when no IK pose exists has an empty trajectory."""
    empty = np.zeros((0, 6))
    s = Strategy(robot="ur5", tool="hammer", affordance="p3", functional="p6", grasp_roll=0.0, goal_mode="kinematic",
                 trajectory={"t": np.zeros(0), "q": empty, "qdot": empty, "u": empty},
                 cost={"C_u": np.nan, "C_qdot": np.nan, "T": np.nan, "total": np.nan}, status="no IK pose")
    s.save(tmp_path / "none")
    back = Strategy.load(tmp_path / "none")
    assert back.status == "no IK pose" and not back.ok
    assert back.trajectory["t"].shape == (0,)


def test_loading_with_robot_and_tool_rebuilds_the_vkc(solved, ur5, hammer, tmp_path):
    s = solved[("inverse", "two_step")]
    s.save(tmp_path / "best")
    back = Strategy.load(tmp_path / "best", robot=ur5, tool=hammer)
    np.testing.assert_allclose(back.vkc.joint_T_functional, s.vkc.joint_T_functional, atol=1e-15)
    q = back.trajectory["q"][-1]
    data = back.vkc.model.createData()
    pin.framesForwardKinematics(back.vkc.model, data, q)
    np.testing.assert_allclose(data.oMf[back.vkc.model.getFrameId(back.vkc.functional_frame)].translation,
                               s.goal.contact_point, atol=1e-5)
    assert Strategy.load(tmp_path / "best").vkc is None
    from toolphys.errors import PlanningError

    with pytest.raises(PlanningError, match="planned for robot 'ur5', not 'panda'"):
        Strategy.load(tmp_path / "best", robot=load_robot("panda"), tool=hammer)


def test_loading_a_missing_strategy_names_the_file(tmp_path):
    from toolphys.errors import PlanningError

    with pytest.raises(PlanningError, match="nothing.json"):
        Strategy.load(tmp_path / "nothing")


def _lowest_tool_point(vkc, q):
    """Lowest world height (m) of any tool mesh vertex at each knot, by pinocchio's kinematics."""
    model, data = vkc.model, vkc.model.createData()
    fid = model.getFrameId(vkc.tool_frame)
    vertices = np.asarray(vkc.tool.mesh.vertices)
    lowest = []
    for qk in q:
        pin.framesForwardKinematics(model, data, qk)
        pose = data.oMf[fid]
        lowest.append(float((vertices @ pose.rotation.T + pose.translation)[:, 2].min()))
    return np.array(lowest)


def test_the_tool_box_keeps_the_whole_tool_above_the_table(monkeypatch):
    """Baxter holding the hammer by its face (p6) and striking with the handle (p3): kept clear by
    the gripper and the striking point alone, the handle's end swings into the table (the plan
    Table I once executed); the box corners keep every vertex of the hammer above it."""
    from toolphys import load_tool
    from toolphys.plan.vkc import VKC

    baxter, hammer = load_robot("baxter_right"), load_tool("hammer")
    table = baxter.workspace.table_height
    strike = GoalSpec(baxter.workspace.target_position + [0.0, 0.0, 0.028], [0.0, 0.0, -2.5], 0.0)
    planner = Planner(baxter, knots=KNOTS)
    boxed = planner.solve(hammer, "p6", "p3", strike, grasp_roll=1.5 * np.pi)
    assert boxed.ok, boxed.status
    lowest_boxed = _lowest_tool_point(boxed.vkc, boxed.trajectory["q"])
    assert lowest_boxed.min() >= table - 1e-7
    monkeypatch.setattr(VKC, "box_values", lambda self: np.tile(self.joint_T_tool[:3, 3], 8))
    unboxed = planner.solve(hammer, "p6", "p3", strike, grasp_roll=1.5 * np.pi)
    assert unboxed.ok, unboxed.status
    assert _lowest_tool_point(unboxed.vkc, unboxed.trajectory["q"]).min() < table
    assert boxed.cost["total"] >= unboxed.cost["total"] - 1e-9
