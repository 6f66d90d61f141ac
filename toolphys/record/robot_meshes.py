"""A robot's visual meshes in a rerun recording: logged once in their link frames, then placed
per frame at a joint configuration (the plan's recording and a co-simulated trial's share it)."""

from __future__ import annotations

import numpy as np
import rerun as rr

__all__ = ["RobotMeshes"]

#: the robot's colour in every recording (RGBA)
ROBOT_ALBEDO = [200, 200, 210, 255]


class RobotMeshes:
    """The visual meshes of ``robot`` under the entity path ``prefix`` (``/robot``, ``/scene/robot``).

    ``origin`` (m, world frame) is subtracted from every placement: a trial's scene is drawn in the
    task frame, whose origin sits at ``origin`` in the robot's world. A robot without a visual
    model logs nothing.
    """

    def __init__(self, robot, prefix: str, origin=(0.0, 0.0, 0.0)):
        from toolphys.assets.visual_meshes import visual_meshes

        self.robot, self.prefix = robot, prefix.rstrip("/")
        self.origin = np.asarray(origin, float)
        visual = robot.visual_model
        self.links = visual_meshes(visual) if visual is not None else []
        self._data = robot.model.createData()
        self._gdata = visual.createData() if visual is not None else None

    def log_static(self, rec) -> None:
        """Each link's mesh in its own frame, once."""
        for _, name, vertices, faces in self.links:
            rec.log(f"{self.prefix}/{name}", rr.Mesh3D(vertex_positions=vertices, triangle_indices=faces,
                                                        albedo_factor=ROBOT_ALBEDO), static=True)

    def log_pose(self, rec, q) -> None:
        """Each link placed at joint configuration ``q`` (rad, m), at the recording's current time."""
        if not self.links:
            return
        import pinocchio as pin

        pin.forwardKinematics(self.robot.model, self._data, np.asarray(q, float))
        pin.updateGeometryPlacements(self.robot.model, self._data, self.robot.visual_model, self._gdata)
        for i, name, _, _ in self.links:
            M = self._gdata.oMg[i]
            rec.log(f"{self.prefix}/{name}", rr.Transform3D(translation=M.translation - self.origin, mat3x3=M.rotation))
