"""Executing strategies: plan → tool motion (FK, follow-through, contact time), trials, faults."""

import dataclasses

import numpy as np
import pytest

from toolphys import EvaluationError, load_robot, load_target, load_tool
from toolphys.evaluate.execution import Trial, execute, success_effect
from toolphys.evaluate.tool_motion import (
    follow_through_profile,
    strategy_motion,
)
from toolphys.goal import GoalSpec
from toolphys.plan import Planner
from toolphys.sim.effect import effect_rule
from toolphys.sim.joint_reference import joint_spline

#: walnut top above the task-frame origin (m): the shipped walnut meshes are 28.2 mm tall
WALNUT_TOP = 0.0282


@pytest.fixture(scope="module")
def ur5():
    return load_robot("ur5")


@pytest.fixture(scope="module")
def planned(ur5):
    """UR5 + hammer (handle p2, face p6) planned for 2.5 m/s and 0.3 m/s straight down on the walnut."""
    tool = load_tool("hammer")
    planner = Planner(ur5, knots=40)
    top = ur5.workspace.target_position + [0.0, 0.0, WALNUT_TOP]
    out = {}
    for speed in (2.5, 0.3):
        s = planner.solve(tool, "p2", "p6", GoalSpec(top, [0.0, 0.0, -speed], 0.0), goal_mode="in_ocp")
        assert s.ok, s.status
        out[speed] = s
    return out


def test_the_joint_spline_passes_the_knots_is_clamped_and_reproduces_a_cubic():
    """Through the knots' positions with the end velocities, a cubic is reproduced exactly (the
    clamped spline of a cubic is that cubic); the interior knot velocities are not read."""
    t = np.array([0.0, 0.3, 0.7, 1.0])
    a, b, c, d = 0.5, -1.0, 2.0, -0.7
    q = (a + b * t + c * t**2 + d * t**3)[:, None]
    qdot = (b + 2 * c * t + 3 * d * t**2)[:, None]
    qdot[1:-1] = 99.0  # interval means in a plan: not the velocity at the knot
    s = np.linspace(0.0, 1.0, 57)
    spline = joint_spline(t, q, qdot)
    assert np.allclose(spline(s)[:, 0], a + b * s + c * s**2 + d * s**3, atol=1e-12)
    assert np.allclose(spline(s, 1)[:, 0], b + 2 * c * s + 3 * d * s**2, atol=1e-11)


def test_follow_through_starts_at_speed_and_stops_after_its_distance():
    speed, distance = 2.0, 0.03
    t_f = 15 * distance / (8 * speed)
    t = np.linspace(0.0, 1.5 * t_f, 3001)
    s = follow_through_profile(t, speed, distance)
    v = np.gradient(s, t)
    assert s[0] == 0.0 and abs(v[0] - speed) < 1e-2 * speed
    assert np.all(np.diff(s) >= -1e-15) and np.allclose(s[t >= t_f], distance)
    with pytest.raises(EvaluationError, match="positive speed and distance"):
        follow_through_profile(t, 0.0, distance)


def test_motion_is_the_vkc_forward_kinematics_in_the_task_frame(planned, ur5):
    import pinocchio as pin

    strategy = planned[2.5]
    demo = strategy_motion(strategy)
    model = strategy.vkc.model
    data = model.createData()
    frame = model.getFrameId("tool")
    offset = ur5.workspace.target_position
    knots = strategy.trajectory["t"]
    for k in (0, len(knots) // 2, len(knots) - 1):
        pin.framesForwardKinematics(model, data, strategy.trajectory["q"][k])
        i = int(np.argmin(np.abs(demo.t - (knots[k] - knots[0]))))
        assert abs(demo.t[i] - (knots[k] - knots[0])) < 1e-12
        assert np.allclose(demo.position[i], data.oMf[frame].translation - offset, atol=1e-9)
        w, x, y, z = demo.quaternion[i]
        R = pin.Quaternion(w, x, y, z).toRotationMatrix()
        assert np.allclose(R, data.oMf[frame].rotation, atol=1e-9)


def _functional_points(demo, tool):
    from scipy.spatial.transform import Rotation

    R = Rotation.from_quat(demo.quaternion[:, [1, 2, 3, 0]]).as_matrix()
    return demo.position + R @ tool.part(demo.functional_part).center


def test_follow_through_continues_at_the_planned_velocity_to_the_table(planned):
    strategy = planned[2.5]
    demo = strategy_motion(strategy, rate=2000.0)
    tool = strategy.vkc.tool
    p = _functional_points(demo, tool)
    T = demo.meta["t_goal"]
    i = int(np.searchsorted(demo.t, T))
    assert np.allclose(p[i], [0.0, 0.0, WALNUT_TOP], atol=1e-6)  # the goal's contact point, task frame
    assert np.allclose(demo.meta["v_tool"], [0.0, 0.0, -2.5], atol=1e-6)
    v_after = (p[i + 1] - p[i]) / (demo.t[i + 1] - demo.t[i])
    assert np.allclose(v_after, [0.0, 0.0, -2.5], atol=0.01)  # leaves the contact at the planned velocity
    assert abs(p[-1, 2]) < 1e-9  # stops with the face centre on the table plane
    assert np.allclose(p[-1, :2], 0.0, atol=1e-6)


def test_contact_time_is_when_the_tool_reaches_the_target_box(planned):
    target = load_target("walnut_coarse")
    demo = strategy_motion(planned[0.3], target=target, contact_margin=0.002)
    assert demo.meta["reaches_target"]
    t_c = demo.meta["t_contact"]
    assert t_c <= demo.meta["t_goal"]
    from scipy.spatial.transform import Rotation

    R = Rotation.from_quat(demo.quaternion[:, [1, 2, 3, 0]]).as_matrix()
    vertices = np.asarray(planned[0.3].vkc.tool.mesh.vertices, float)
    lowest = np.array([(vertices @ R[k].T + demo.position[k])[:, 2].min() for k in range(len(demo.t))])
    i = int(np.searchsorted(demo.t, t_c))
    assert lowest[i] <= WALNUT_TOP + 0.002 + 1e-9  # at first touch the tool is within the margin of the top
    assert lowest[i - 1] > WALNUT_TOP + 0.002  # just before, all of it was above the margin
    far = dataclasses.replace(target, vertices=target.vertices + [1.0, 0.0, 0.0])
    assert not strategy_motion(planned[0.3], target=far).meta["reaches_target"]


def test_invalid_strategy_is_not_executable_and_not_simulated(planned):
    bad = dataclasses.replace(planned[2.5], status="infeasible: torque above tau_max at knot 3 joint 1")
    with pytest.raises(EvaluationError, match="not executable: status 'infeasible"):
        strategy_motion(bad)
    trial = execute(bad, "walnut", target="walnut_coarse", steps=5)
    assert trial.status == "not_executable" and not trial.success and trial.trace is None
    assert "torque above tau_max" in trial.error and trial.material is None


def test_failing_simulation_is_a_recorded_failure(planned):
    trial = execute(planned[2.5], "walnut", target="walnut_coarse", steps=5, material={"E": -1.0})
    assert trial.status == "failed" and not trial.success
    assert "SimulationError" in trial.error and "E must be > 0" in trial.error
    assert Trial.from_dict(trial.to_dict()) == dataclasses.replace(trial, trace=None)


def test_success_effect_follows_the_task_rule():
    from toolphys.assets.task import load_task

    assert success_effect(effect_rule(load_task("walnut"))) == "cracked"
    assert success_effect(effect_rule(load_task("carrot"))) == "cut"


def test_known_good_strike_cracks_the_walnut_and_a_too_slow_one_does_not(planned, tmp_path):
    # the task's own (calibrated) walnut: the fracture rule's threshold depends on the mesh
    good = execute(planned[2.5], "walnut", steps=45, out=tmp_path / "good")
    slow = execute(planned[0.3], "walnut", steps=45)
    assert good.status == "ok" and slow.status == "ok", (good.error, slow.error)
    assert good.effect == "cracked" and good.success, (good.pieces, good.largest_fragment)
    assert slow.effect == "uncracked" and not slow.success and slow.pieces == 1
    assert (tmp_path / "good" / "table.parquet").is_file() and good.trace_path == str(tmp_path / "good")
    assert good.features["effect.pieces"] == good.pieces
