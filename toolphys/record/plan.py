"""The rerun recording of a planned strategy: the robot's visual meshes swinging the tool onto the
target, the tool velocity at the functional part as an arrow, joint torques and speeds as plots.

Entities (world frame, m): ``/robot/<geometry>`` (Mesh3D static in the link frame + a Transform3D
per knot), ``/tool`` (Mesh3D + Transform3D), ``/tool_velocity`` (Arrows3D, world frame: not a child of the moving ``/tool``: ``ṗ_f = J q̇`` in m/s,
drawn 0.1 s long), ``/goal/velocity`` (the goal's ``v_tool``, static), ``/workspace/table`` and
``/workspace/target``, and the series ``/plot/u/<joint>`` (N m) and ``/plot/qdot/<joint>``
(rad/s) on the ``time`` timeline (s, from the strategy's start), the name a trial's recording
(`toolphys.record.trace`) gives its simulated time, so that the two line up in one viewer.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from toolphys.errors import PlanningError
from toolphys.record.robot_meshes import RobotMeshes
from toolphys.record.stream import open_recording

__all__ = ["record_strategy"]

ARROW_SECONDS = 0.1


def _blueprint(title: str):
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="/", contents=["/robot/**", "/tool/**", "/tool_velocity", "/goal/**", "/workspace/**"], name=title),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/plot/u", name="joint torques (N m)"),
                rrb.TimeSeriesView(origin="/plot/qdot", name="joint speeds (rad/s)"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def record_strategy(strategy, path, *, vkc=None) -> Path:
    """Write the recording of ``strategy`` (with its VKC, or ``vkc=`` after `Strategy.load`) to ``path``."""
    import pinocchio as pin

    vkc = vkc or strategy.vkc
    if vkc is None:
        raise PlanningError("record_strategy needs the strategy's VKC: pass vkc=build_vkc(robot, tool, ...)")
    tr = strategy.trajectory
    if len(tr["t"]) == 0:
        raise PlanningError(f"strategy {strategy.affordance}/{strategy.functional} has no trajectory ({strategy.status})")
    robot, tool, model = vkc.robot, vkc.tool, vkc.model
    title = f"{robot.name} + {tool.name}: grasp {strategy.affordance}, strike {strategy.functional}"
    rec = open_recording(path, "toolphys-plan", _blueprint(title))
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    ws = robot.workspace
    rec.log("/workspace/target", rr.Points3D([ws.target_position], radii=0.015, colors=[200, 60, 40]), static=True)
    rec.log("/workspace/table", rr.Boxes3D(centers=[[ws.target_position[0], ws.target_position[1], ws.table_height - 0.01]],
                                           half_sizes=[[0.4, 0.4, 0.01]], colors=[120, 100, 80]), static=True)
    if strategy.goal is not None:
        goal = strategy.goal
        rec.log("/goal/velocity", rr.Arrows3D(origins=[goal.contact_point], vectors=[ARROW_SECONDS * goal.v_tool],
                                              colors=[60, 200, 60], labels=["goal v_tool"]), static=True)
    meshes = RobotMeshes(robot, "/robot")
    meshes.log_static(rec)
    rec.log("/tool", rr.Mesh3D(vertex_positions=np.asarray(tool.mesh.vertices), triangle_indices=np.asarray(tool.mesh.faces),
                               albedo_factor=[170, 120, 70, 255]), static=True)
    data = model.createData()
    tool_id, f_id = model.getFrameId(vkc.tool_frame), model.getFrameId(vkc.functional_frame)
    for k, t in enumerate(tr["t"]):
        rec.set_time("time", duration=float(t))
        q, v = tr["q"][k], tr["qdot"][k]
        pin.forwardKinematics(model, data, q, v)
        pin.updateFramePlacements(model, data)
        meshes.log_pose(rec, q)
        M = data.oMf[tool_id]
        rec.log("/tool", rr.Transform3D(translation=M.translation, mat3x3=M.rotation))
        velocity = pin.getFrameVelocity(model, data, f_id, pin.LOCAL_WORLD_ALIGNED).linear
        rec.log("/tool_velocity", rr.Arrows3D(origins=[data.oMf[f_id].translation], vectors=[ARROW_SECONDS * velocity],
                                              colors=[230, 200, 40]))
        for j in range(robot.dof):
            rec.log(f"/plot/qdot/{j}", rr.Scalars(float(v[j])))
            if k < len(tr["u"]):
                rec.log(f"/plot/u/{j}", rr.Scalars(float(tr["u"][k][j])))
    rec.flush()
    return Path(path)
