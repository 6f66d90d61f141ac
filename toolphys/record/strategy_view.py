"""A still 3-D view of a strategy at one configuration, in matplotlib (for notebooks and reports).

The robot's visual links are drawn as their convex hulls (a few hundred triangles each instead of
the ~10⁵ of the visual meshes, so that the view redraws in a fraction of a second), the tool as
its own mesh at the VKC's tool frame, the table as a square at the workspace's table height, the
goal's contact point and ``v_tool`` as an arrow (drawn ``ARROW_SECONDS`` long) and the functional
frame's velocity ``ṗ_f = J q̇`` (m/s) as another arrow. World frame, metres.
"""

from __future__ import annotations

import numpy as np

__all__ = ["link_hulls", "scene_figure", "ARROW_SECONDS"]

ARROW_SECONDS = 0.1


def link_hulls(robot) -> list[tuple[int, str, np.ndarray, np.ndarray]]:
    """``(geometry index, name, vertices (k, 3), faces (m, 3))`` of each visual geometry's convex
    hull, in its own geometry frame (m) (`toolphys.assets.visual_meshes`)."""
    import trimesh

    from toolphys.assets.visual_meshes import visual_meshes

    out = []
    for mesh in visual_meshes(robot.visual_model):
        hull = trimesh.Trimesh(mesh.vertices).convex_hull
        out.append((mesh.index, mesh.name, np.asarray(hull.vertices), np.asarray(hull.faces)))
    return out


def scene_figure(vkc, q, qdot=None, *, hulls=None, goal=None, title: str = ""):
    """The robot holding the tool at configuration ``q`` (velocity ``qdot``) as a matplotlib Figure.

    Parameters
    ----------
    vkc : `toolphys.plan.VKC` (robot + tool).
    q, qdot : configuration (rad) and joint velocity (rad/s, default zero).
    hulls : `link_hulls(vkc.robot)`, computed here when not given (pass it to redraw quickly).
    goal : a `GoalSpec` to draw, or None.
    """
    import pinocchio as pin
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    robot, model = vkc.robot, vkc.model
    q = np.asarray(q, float)
    qdot = np.zeros(model.nv) if qdot is None else np.asarray(qdot, float)
    hulls = link_hulls(robot) if hulls is None else hulls
    data = model.createData()
    pin.forwardKinematics(model, data, q, qdot)
    pin.updateFramePlacements(model, data)
    fig = Figure(figsize=(6.5, 6.0), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    points = []
    if robot.visual_model is not None and hulls:
        gdata = robot.visual_model.createData()
        pin.updateGeometryPlacements(robot.model, data, robot.visual_model, gdata)
        for i, _, vertices, faces in hulls:
            M = gdata.oMg[i]
            world = vertices @ M.rotation.T + M.translation
            ax.add_collection3d(Poly3DCollection(world[faces], facecolor="#c8c8d2", edgecolor="#8a8a96", linewidth=0.1, alpha=0.9))
            points.append(world)
    M = data.oMf[model.getFrameId(vkc.tool_frame)]
    tool = np.asarray(vkc.tool.mesh.vertices) @ M.rotation.T + M.translation
    ax.add_collection3d(Poly3DCollection(tool[np.asarray(vkc.tool.mesh.faces)], facecolor="#aa7846", edgecolor="none", alpha=1.0))
    points.append(tool)
    f_id = model.getFrameId(vkc.functional_frame)
    p_f = data.oMf[f_id].translation
    v_f = pin.getFrameVelocity(model, data, f_id, pin.LOCAL_WORLD_ALIGNED).linear
    ax.quiver(*p_f, *(ARROW_SECONDS * v_f), color="#e6c828", lw=2, label="tool velocity")
    ws = robot.workspace
    centre = np.asarray(ws.target_position, float)
    half = 0.4
    corners = np.array([[-half, -half], [half, -half], [half, half], [-half, half]]) + centre[:2]
    table = np.column_stack([corners, np.full(4, ws.table_height)])
    ax.add_collection3d(Poly3DCollection([table], facecolor="#786450", alpha=0.35))
    ax.scatter(*centre, color="#c83c28", s=30, label="target")
    points.append(table)
    if goal is not None:
        c = np.asarray(goal.contact_point, float)
        ax.quiver(*c, *(ARROW_SECONDS * np.asarray(goal.v_tool, float)), color="#3cc83c", lw=2, label="goal v_tool")
    everything = np.vstack(points)
    middle = 0.5 * (everything.min(axis=0) + everything.max(axis=0))
    radius = 0.5 * float(np.max(everything.max(axis=0) - everything.min(axis=0)))
    for setter, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), middle, strict=True):
        setter(m - radius, m + radius)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(fontsize=7, loc="upper left")
    if title:
        ax.set_title(title, fontsize=9)
    return fig
