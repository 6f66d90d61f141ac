"""Recordings of single assets: a tool with its parts, a target, a robot at its initial pose."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from toolphys.record.stream import open_recording, part_colors

__all__ = ["record_tool", "record_target", "record_robot", "robot_link_meshes"]


def _blueprint(name: str):
    return rrb.Blueprint(rrb.Spatial3DView(origin="/", name=name), collapse_panels=True)


def record_tool(tool, path) -> Path:
    """Log ``tool``: every part a coloured sub-mesh, its centre and outward normal as an arrow.

    Entities: ``/tool/parts/<name>`` (Mesh3D, by index name), ``/tool/normals`` (Arrows3D, 20 % of
    the tool's largest extent long, labelled ``label (name)``), ``/tool/com`` (Points3D). Lengths
    in metres, tool frame.
    """
    rec = open_recording(path, "toolphys-assets", _blueprint(f"tool {tool.name}"))
    mesh = tool.mesh
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    colors = part_colors(len(tool.parts))
    for part, color in zip(tool.parts, colors, strict=True):
        faces = mesh.faces[part.faces]
        used, local = np.unique(faces, return_inverse=True)
        rec.log(
            f"/tool/parts/{part.name}",
            rr.Mesh3D(
                vertex_positions=mesh.vertices[used],
                triangle_indices=local.reshape(-1, 3),
                albedo_factor=np.append(color, 255),
            ),
            static=True,
        )
    length = 0.2 * float(np.max(mesh.extents))
    rec.log(
        "/tool/normals",
        rr.Arrows3D(
            origins=np.array([p.center for p in tool.parts]),
            vectors=length * np.array([p.normal for p in tool.parts]),
            colors=colors,
            labels=[p.title for p in tool.parts],
        ),
        static=True,
    )
    rec.log("/tool/com", rr.Points3D([tool.center_of_mass], radii=0.004), static=True)
    rec.flush()
    return Path(path)


def record_target(target, path) -> Path:
    """Log a target's boundary surface (``/target/surface``) and its tet vertices (``/target/nodes``)."""
    rec = open_recording(path, "toolphys-assets", _blueprint(f"target {target.name}"))
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log(
        "/target/surface",
        rr.Mesh3D(vertex_positions=target.vertices, triangle_indices=target.surface,
                  albedo_factor=[180, 140, 90, 255]),
        static=True,
    )
    rec.log("/target/nodes", rr.Points3D(target.vertices, radii=0.0003), static=True)
    rec.flush()
    return Path(path)


def robot_link_meshes(robot, q=None):
    """World-frame triangle meshes of the robot's visual geometry at configuration ``q``.

    Returns a list of ``(name, vertices (k, 3), faces (m, 3))``, one per visual geometry
    (`toolphys.assets.visual_meshes`: mesh files and primitives; an unreadable mesh is an
    `AssetError`).
    """
    import pinocchio as pin

    from toolphys.assets.visual_meshes import visual_meshes

    q = robot.q0 if q is None else np.asarray(q, dtype=float)
    gmodel = robot.visual_model
    if gmodel is None:
        return []
    data = robot.model.createData()
    gdata = gmodel.createData()
    pin.forwardKinematics(robot.model, data, q)
    pin.updateGeometryPlacements(robot.model, data, gmodel, gdata)
    meshes = []
    for mesh in visual_meshes(gmodel):
        placement = gdata.oMg[mesh.index].homogeneous  # the base placement is part of the model
        vertices = mesh.vertices @ placement[:3, :3].T + placement[:3, 3]
        meshes.append((mesh.name, vertices, mesh.faces))
    return meshes


def record_robot(robot, path, q=None) -> Path:
    """Log the robot's visual meshes at ``q`` (default: its initial pose) under ``/robot/<link>``,
    its workspace target as a point and the table as a box."""
    rec = open_recording(path, "toolphys-assets", _blueprint(f"robot {robot.name}"))
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    for name, vertices, faces in robot_link_meshes(robot, q):
        rec.log(
            f"/robot/{name}",
            rr.Mesh3D(vertex_positions=vertices, triangle_indices=faces, albedo_factor=[200, 200, 210, 255]),
            static=True,
        )
    ws = robot.workspace
    rec.log("/workspace/target", rr.Points3D([ws.target_position], radii=0.015, colors=[200, 60, 40]), static=True)
    rec.log(
        "/workspace/table",
        rr.Boxes3D(centers=[[ws.target_position[0], ws.target_position[1], ws.table_height - 0.01]],
                   half_sizes=[[0.4, 0.4, 0.01]], colors=[120, 100, 80]),
        static=True,
    )
    rec.flush()
    return Path(path)
