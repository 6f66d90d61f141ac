import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from toolphys.assets.types import Demonstration
from toolphys.goal import GoalSpec
from toolphys.plan import Planner, search
from toolphys.plan.baselines import kinematic_planner, mimic_human, retime
from toolphys.plan.planner import limit_violations
from toolphys.plan.vkc import build_vkc

KNOTS = 10


@pytest.fixture(scope="module")
def planner(ur5):
    return Planner(ur5, knots=KNOTS)


def _search(ur5, hammer, goal, **batch):
    return search(ur5, hammer, goal, affordances=["handle_side", "face"], functionals=["face", "peen"],
                  rolls=(0.0, np.pi / 2), knots=KNOTS, goal_mode="two_step", **batch)


def test_search_is_ranked_and_deterministic(ur5, hammer, goal):
    first = _search(ur5, hammer, goal)
    table = first.table
    assert table.height == 6  # (handle_side: face, peen; face: peen) x 2 rolls
    ok = table.filter(table["status"] == "ok")
    assert ok.height >= 1
    assert ok["total"].to_list() == sorted(ok["total"].to_list())
    assert table["rank"].to_list() == list(range(6))
    # valid strategies come first, then the invalid ones with their reason
    statuses = table["status"].to_list()
    assert statuses == sorted(statuses, key=lambda s: s != "ok")
    again = _search(ur5, hammer, goal, executor="local", workers=2)  # one trial per strategy, in two processes
    cols = ["affordance", "functional", "grasp_roll", "status"]
    assert again.table.select(cols).equals(table.select(cols))
    np.testing.assert_allclose(again.table["total"].to_numpy(), table["total"].to_numpy(), rtol=1e-9)
    assert first.best.total == ok["total"][0]


def test_search_of_an_unreachable_goal_returns_statuses(ur5, hammer):
    far = GoalSpec([5.0, 0.0, 0.8], [0.0, 0.0, -1.0], 0.0)
    result = search(ur5, hammer, far, affordances=["handle_side"], functionals=["face"], rolls=(0.0,), knots=KNOTS)
    assert result.table["status"][0].startswith("unreachable")
    from toolphys.errors import PlanningError

    with pytest.raises(PlanningError, match="no valid strategy"):
        _ = result.best


def test_retime_respects_limits_and_is_minimal(ur5, hammer):
    vkc = build_vkc(ur5, hammer, "handle_side", "face", 0.0)
    s = np.linspace(0, 1, 21)[:, None]
    q = ur5.q0 + np.array([1.0, -0.5, 0.5, 0.2, 0.3, 0.1]) * (3 * s**2 - 2 * s**3)
    t, qdot, u, alpha = retime(vkc, q, np.linspace(0.0, 0.2, 21))
    assert alpha > 1.0 and not limit_violations(ur5, q, qdot, u)
    np.testing.assert_allclose(t[-1], 0.2 * alpha)
    # 1 % faster than the found factor breaks a limit
    t_fast = np.linspace(0.0, 0.2 * alpha * 0.99, 21)
    qd = np.vstack([np.zeros(6), np.diff(q, axis=0) / np.diff(t_fast)[:, None]])
    a = np.diff(qd, axis=0) / np.diff(t_fast)[:, None]
    data = vkc.model.createData()
    tau = np.array([pin.rnea(vkc.model, data, q[k], qd[k], a[k]) for k in range(20)])
    assert limit_violations(ur5, q, qd, tau)


def test_kinematic_planner_strikes_down_and_arrives_at_rest(ur5, hammer, planner, goal):
    s = kinematic_planner(ur5, hammer, goal.contact_point, affordance="handle_side", functional="face", planner=planner)
    assert s.ok and s.goal_mode == "kinematic"
    tr = s.trajectory
    data = s.vkc.model.createData()
    pin.framesForwardKinematics(s.vkc.model, data, tr["q"][-1])
    f = data.oMf[s.vkc.model.getFrameId(s.vkc.functional_frame)]
    np.testing.assert_allclose(f.translation, goal.contact_point, atol=1e-5)
    np.testing.assert_allclose(f.rotation[:, 2], [0.0, 0.0, -1.0], atol=1e-4)
    assert np.linalg.norm(tr["qdot"][-1]) < np.linalg.norm(tr["qdot"]).max()
    assert not limit_violations(ur5, tr["q"], tr["qdot"], tr["u"])


def test_mimic_tracks_a_demonstration_within_limits(ur5, hammer, planner, goal):
    """A synthetic demonstration: the tool swung about a horizontal axis onto the contact."""
    vkc = build_vkc(ur5, hammer, "handle_side", "face", 0.0)
    data = vkc.model.createData()
    tool_id = vkc.model.getFrameId(vkc.tool_frame)
    # the demonstration is the tool pose of the robot itself moving between two poses: trackable
    q_a, q_b = ur5.q0, ur5.q0 + np.array([0.2, 0.3, -0.2, 0.1, 0.0, 0.1])
    t = np.linspace(0.0, 0.5, 31)
    positions, quats = [], []
    task_from_world = np.linalg.inv(ur5.workspace.task_to_world)
    for s in (3 * (t / t[-1]) ** 2 - 2 * (t / t[-1]) ** 3):
        pin.framesForwardKinematics(vkc.model, data, q_a + s * (q_b - q_a))
        T = task_from_world @ data.oMf[tool_id].homogeneous
        positions.append(T[:3, 3])
        quat = pin.Quaternion(T[:3, :3])
        quats.append([quat.w, quat.x, quat.y, quat.z])
    demo = Demonstration(name="synthetic", tool=hammer.name, target="walnut", t=t, position=np.array(positions),
                         quaternion=np.array(quats), affordance_part="handle_side", functional_part="face")
    s = mimic_human(ur5, hammer, demo, knots=KNOTS, planner=planner)
    assert s.ok, s.status
    assert s.meta["tracking_error"] < 1e-3
    assert (s.affordance, s.functional, s.goal_mode) == ("handle_side", "face", "mimic")
    tr = s.trajectory
    assert not limit_violations(ur5, tr["q"], tr["qdot"], tr["u"])
    assert s.cost["T"] >= 0.5 - 1e-9
    # the same path over a table raised 5 cm above its lowest box corner: infeasible, saying by how much
    lowest = min(float(np.min(np.array(planner.chain.box_heights(q, s.vkc.box_values())))) for q in tr["q"])
    raised = dataclasses.replace(ur5, workspace=dataclasses.replace(ur5.workspace, table_height=lowest + 0.05))
    blocked = mimic_human(raised, hammer, demo, knots=KNOTS, planner=planner)
    assert blocked.status == "infeasible: the mimicked tool path passes 0.050 m below the table (the tool's box)"


def test_the_search_grasps_every_handle_band_from_both_sides():
    from toolphys.assets import load_tool
    from toolphys.plan.strategy_search import grasp_candidates, strategy_combinations

    hammer = load_tool("hammer")
    assert grasp_candidates(hammer, ["p0", "p6", "p3"]) == ["p0", "p0_back", "p6", "p3", "p3_back"]
    assert grasp_candidates(hammer, ["p0", "p0_back"]) == ["p0", "p0_back"]
    combos = strategy_combinations(hammer)
    # 8 parts and 4 handle bands' other sides to hold, 7 other parts to strike with, 4 rolls
    assert len(combos) == (8 + 4) * 7 * 4 and len(set(combos)) == len(combos)
    assert not [c for c in combos if c[0].removesuffix("_back") == c[1]]
    assert len(strategy_combinations(hammer, band_backs=False)) == 8 * 7 * 4
