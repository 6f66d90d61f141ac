"""The tool's oriented bounding box: eight points that keep the whole tool above the table.

The optimal-control problem and the goal IK keep the tool clear of the table through the
corners of the tool mesh's minimum-volume oriented bounding box (`trimesh.bounds.oriented_bounds`):
the lowest point of the tool is never lower than the lowest corner, so::

    min_i z(c_i) ≥ table   ⇒   every point of the tool is above the table

Eight points stand for the whole mesh at the price of the box's slack (for the shipped tools the
convex hull fills 40–70 % of the box; the slack lies beside the tool's narrow parts, e.g. under a
hammer's handle, level with its head).
"""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["tool_box_corners"]


def tool_box_corners(tool) -> np.ndarray:
    """(8, 3) corners of ``tool``'s oriented bounding box in the tool frame (m)."""
    import trimesh

    to_box, extents = trimesh.bounds.oriented_bounds(np.asarray(tool.mesh.vertices, float))
    signs = np.array(list(itertools.product((-0.5, 0.5), repeat=3)))
    corners_box = signs * np.asarray(extents, float)
    box_to_tool = np.linalg.inv(to_box)
    return corners_box @ box_to_tool[:3, :3].T + box_to_tool[:3, 3]
