"""Co-simulated execution: the robot's arm, its controller and its grasp in the trial."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from toolphys import load_robot, load_target, load_tool
from toolphys.assets.controllers import load_controller
from toolphys.evaluate.cosimulation import arm_setup, joint_reference, tracking_controller
from toolphys.evaluate.execution import UNTRACKED_SHARE, execute
from toolphys.evaluate.tool_motion import strategy_motion, strategy_vkc
from toolphys.goal import GoalSpec
from toolphys.plan import Planner, effective_mass
from toolphys.sim.arm_dynamics import ArmDynamics
from toolphys.sim.scene import TargetBody
from toolphys.sim.simulation import simulate

#: the strike-point error a tracked swing must stay within (m): the bound the project sets for
#: re-simulated plans (issue #22: "reaching the contact point within 5 mm")
STRIKE_TOLERANCE = 0.005
#: walnut top above the task-frame origin (m)
WALNUT_TOP = 0.0282


@pytest.fixture(scope="module")
def strike():
    """UR5 + hammer (handle p2, face p6) planned for 2.5 m/s straight down onto the walnut."""
    ur5 = load_robot("ur5")
    planner = Planner(ur5, knots=40)
    top = ur5.workspace.target_position + [0.0, 0.0, WALNUT_TOP]
    s = planner.solve(load_tool("hammer"), "p2", "p6", GoalSpec(top, [0.0, 0.0, -2.5], 0.0), goal_mode="in_ocp")
    assert s.ok, s.status
    return s


def _functional(vkc, q, v):
    model, data = vkc.model, vkc.model.createData()
    fid = model.getFrameId(vkc.functional_frame)
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    velocity = pin.getFrameVelocity(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
    return data.oMf[fid].translation.copy(), np.array(velocity)


def test_a_planned_free_space_swing_is_tracked_to_the_strike_point(strike):
    """The UR5's controller (8 ms period, 8 ms latency, inverse-dynamics feed-forward + PD) brings
    the hammer's face to the planned contact point within `STRIKE_TOLERANCE`; the same swing open
    loop (no feedback) misses by more, which is what the feedback is for."""
    vkc = strategy_vkc(strike)
    reference = joint_reference(strike, vkc)
    planned_point, _ = _functional(vkc, reference.q[-1], reference.qdot[-1])
    errors = {}
    for feedback in (True, False):
        controller = tracking_controller(vkc, reference, load_controller("ur5"))
        if not feedback:
            controller.kp[:] = controller.kd[:] = 0.0
        arm = ArmDynamics(vkc.model, vkc.joint, vkc.joint_T_tool, reference.q[0], reference.qdot[0])
        arm.follow(controller, 0.0, reference.end, 1e-4)
        point, _ = _functional(vkc, arm.q, arm.v)
        errors[feedback] = np.linalg.norm(point - planned_point)
    assert errors[True] < STRIKE_TOLERANCE
    assert errors[False] > errors[True]


def test_a_co_simulated_strike_conserves_momentum_and_records_the_arm(strike, tmp_path):
    """Arm + tool + target: the change of vertical momentum equals the impulses of gravity, the
    table and the base (through the joints) within the integrator's order; the trace carries the
    arm's joints and the grasp wrench."""
    ur5 = load_robot("ur5")
    vkc = strategy_vkc(strike)
    setup = arm_setup(strike, vkc)
    samples = []

    def bookkeeping(sim, row):
        arm = sim.scene.arm.arm
        target = float(np.sum(sim.target.mass * sim.v[:, 2]))
        tool = float(sim.tool.momentum(sim.qdot)[2])
        samples.append((arm.momentum()[2] + tool + target, arm.base_impulse[2], row["table_force_z"]))

    demo = strategy_motion(strike, target=load_target("walnut_coarse"), vkc=vkc)
    trace = simulate("walnut", demo, steps=40, target="walnut_coarse", arm=setup, observers=[bookkeeping],
                     progress=False, fracture=False)
    h = 1e-3
    total, base, table = (np.array(x) for x in zip(*samples, strict=True))
    walnut = load_target("walnut_coarse")
    masses = (ArmDynamics(ur5.model, vkc.joint, vkc.joint_T_tool, ur5.q0, np.zeros(6)).mass() + vkc.tool.mass
              + float(np.sum(_target_mass(walnut))))
    gravity = -9.81 * masses * h * (len(total) - 1)
    predicted = total[0] + gravity + (base[-1] - base[0]) + h * table[1:].sum()
    assert trace.table["simulation.contact_force"].max() > 10.0  # the strike happened
    scale = abs(gravity) + abs(base[-1] - base[0]) + h * np.abs(table).sum() + abs(total[0])
    assert abs(total[-1] - predicted) < 0.02 * scale
    for column in ("arm.q.elbow_joint", "arm.qdot.elbow_joint", "arm.tau.elbow_joint", "grasp.force.z",
                   "arm.tracking_error", "grasp.deflection"):
        assert column in trace.table.columns
    assert trace.meta["arm"]["controller"]["robot"] == "ur5"
    last = trace.table.row(-1, named=True)  # the mass behind the face is the chain's at the arm's joints
    q = np.array([last[f"arm.q.{name}"] for name in ur5.model.names[1:]])
    velocity = np.array([last[f"action.velocity.{axis}"] for axis in "xyz"])
    assert last["action.effective_mass"] == pytest.approx(effective_mass(vkc, q, velocity), rel=1e-9)
    assert last["action.kinetic_energy"] == pytest.approx(0.5 * last["action.effective_mass"] * last["action.velocity"]**2)


def _target_mass(target):
    body = TargetBody.from_mesh(target.name, target.vertices, target.tets, target.surface, target.material)
    return body.mass


def test_a_grasp_that_cannot_hold_the_strike_fails_the_trial_saying_it_slipped(strike, monkeypatch):
    from toolphys.assets import controllers

    weak = dataclasses.replace(load_controller("ur5"), slip_force=5.0)
    monkeypatch.setattr(controllers, "load_controller", lambda robot, path=None: weak)
    trial = execute(strike, "walnut", target="walnut_coarse", steps=40)
    assert (trial.status, trial.fault) == ("failed", "grasp_slipped")
    assert "grasp slipped" in trial.error and "5.0 N" in trial.error


def test_a_varied_trial_records_its_draw_and_meets_the_scene_the_draw_describes(strike):
    """Trial i of any planner gets draw (seed = i): the same seed gives the same draw; the target is
    where the draw puts it and the material the draw's scaling of the task's."""
    from toolphys.evaluate.execution import trial_draw
    from toolphys.evaluate.variation import load_variation

    variation = load_variation("default")
    draw = trial_draw("default", 3)
    assert draw == variation.draw(3, 0) and trial_draw(variation, 3) == draw and trial_draw(None, 3) is None
    trial = execute(strike, "walnut", target="walnut_coarse", steps=2, variation="default", seed=3)
    assert trial.status == "ok", trial.error
    assert trial.variation == draw.to_dict()
    nominal = execute(strike, "walnut", target="walnut_coarse", steps=2, seed=3)
    assert nominal.variation is None
    assert trial.material["E"] == pytest.approx(nominal.material["E"] * draw.material_scale["E"])
    placed = trial.trace.positions(0)
    home = nominal.trace.positions(0)
    footprint = (placed[:, :2].max(0) + placed[:, :2].min(0)) / 2 - (home[:, :2].max(0) + home[:, :2].min(0)) / 2
    assert np.linalg.norm(footprint - np.asarray(draw.target_position)) < 0.1 * draw.target_scale * np.ptp(home[:, 0])
    height = np.ptp(placed[:, 2]) / np.ptp(home[:, 2])
    assert height == pytest.approx(draw.target_scale, rel=1e-6)


def test_a_co_simulated_trial_records_the_arm_moving_with_the_tool(strike, tmp_path):
    from toolphys.record import read_recording
    from toolphys.record.trace import robot_motion

    trial = execute(strike, "walnut", target="walnut_coarse", steps=4, record=tmp_path / "trial.rrd")
    robot, q, origin = robot_motion(trial.trace)
    assert robot.name == "ur5" and q.shape == (5, 6)
    np.testing.assert_allclose(origin, robot.workspace.target_position)
    assert np.linalg.norm(q[-1] - q[0]) > 0  # the arm moved
    entities = read_recording(trial.recording)
    links = [e for name, e in entities.items() if name.startswith("/scene/robot/")]
    assert len(links) >= 5
    for link in links:
        assert any("Mesh3D" in c for c in link.components) and any("Transform3D" in c for c in link.components)
        assert "time" in link.timelines
    replayed = execute(strike, "walnut", target="walnut_coarse", steps=2, robot_in_loop=False)
    assert robot_motion(replayed.trace) is None
    assert (replayed.fault, replayed.saturated_share, replayed.tracking_error) == (None, None, None)
    share = float(trial.trace.table["arm.saturated"][1:].mean())
    assert trial.saturated_share == share and trial.tracking_error == trial.trace.table["arm.tracking_error"].max()
    assert trial.fault == ("saturated" if share > UNTRACKED_SHARE else None)
