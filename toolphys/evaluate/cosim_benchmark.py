"""``bench cosim``: the cost of the robot in the loop, one co-simulated trial against the FEM trial alone.

The strategy is the UR5 holding the hammer by its handle (``p2``) and striking with its face
(``p6``) straight down at 2.5 m/s onto the walnut, planned once; it is then executed twice on the
same target, with the arm co-simulated (`toolphys.evaluate.cosimulation`) and replayed through
the task's grip (``robot_in_loop=False``). Reported: both wall times and their ratio (issue #20's
target ≤ 1.2), the effects, each trial's Newton iterations and the ratio of the wall time per
Newton iteration (the arm's own cost: a co-simulated strike is a different physical event, with
the arm's inertia behind the tool, and may need more iterations to resolve), and the arm's
strike-point and strike-velocity errors on the free-space swing alone.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

__all__ = ["run"]


def run(quick: bool, out: Path) -> dict:
    import pinocchio as pin

    from toolphys.assets import load_robot, load_tool
    from toolphys.assets.controllers import load_controller
    from toolphys.evaluate.cosimulation import joint_reference, tracking_controller
    from toolphys.evaluate.execution import execute
    from toolphys.evaluate.tool_motion import strategy_vkc
    from toolphys.goal import GoalSpec
    from toolphys.plan import Planner
    from toolphys.sim.arm_dynamics import ArmDynamics

    robot = load_robot("ur5")
    top = robot.workspace.target_position + [0.0, 0.0, 0.0282]
    strategy = Planner(robot, knots=40).solve(load_tool("hammer"), "p2", "p6", GoalSpec(top, [0.0, 0.0, -2.5], 0.0),
                                              goal_mode="in_ocp")
    target, steps = ("walnut_coarse", 60) if quick else ("walnut", None)
    figures = {"target": target, "steps": steps or "task's"}
    for label, in_loop in (("cosimulated", True), ("replayed", False)):
        start = time.perf_counter()
        trial = execute(strategy, "walnut", target=target, steps=steps, robot_in_loop=in_loop)
        figures[f"{label}_wall_s"] = round(time.perf_counter() - start, 2)
        figures[f"{label}_effect"] = trial.effect or trial.error
        figures[f"{label}_newton_iterations"] = int(trial.trace.table["newton_iterations"].sum())
    figures["ratio"] = round(figures["cosimulated_wall_s"] / figures["replayed_wall_s"], 3)
    per_iteration = [figures[f"{label}_wall_s"] / max(figures[f"{label}_newton_iterations"], 1)
                     for label in ("cosimulated", "replayed")]
    figures["ratio_per_newton_iteration"] = round(per_iteration[0] / per_iteration[1], 3)
    vkc = strategy_vkc(strategy)
    reference = joint_reference(strategy, vkc)
    arm = ArmDynamics(vkc.model, vkc.joint, vkc.joint_T_tool, reference.q[0], reference.qdot[0])
    arm.follow(tracking_controller(vkc, reference, load_controller("ur5")), 0.0, reference.end, 1e-4)
    data = vkc.model.createData()
    fid = vkc.model.getFrameId(vkc.functional_frame)
    points, velocities = [], []
    for q, v in ((arm.q, arm.v), (reference.q[-1], reference.qdot[-1])):
        pin.forwardKinematics(vkc.model, data, q, v)
        pin.updateFramePlacements(vkc.model, data)
        points.append(data.oMf[fid].translation.copy())
        velocities.append(pin.getFrameVelocity(vkc.model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear)
    figures["swing_strike_point_error_mm"] = round(1e3 * float(np.linalg.norm(points[0] - points[1])), 2)
    figures["swing_strike_velocity_error_pct"] = round(
        100 * float(np.linalg.norm(velocities[0] - velocities[1]) / np.linalg.norm(velocities[1])), 1)
    return figures
