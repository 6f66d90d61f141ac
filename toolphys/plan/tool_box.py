"""The tool's box: eight points that keep the whole tool above the table.

The optimal-control problem and the goal IK keep the tool clear of the table through the eight
corners ``c_i`` of a box around the tool mesh: the lowest point of the tool is never lower than
the lowest corner, so::

    min_i z(c_i) ≥ table   ⇒   every point of the tool is above the table

Eight points stand for the whole mesh at the price of the box's slack. The box is aligned with
the frame of the striking part (z = its outward normal ``n``, x and y as in
`toolphys.assets.tool_parts.part_frame`): its face on the normal's side touches the tool's
farthest point along ``n``, so at a strike whose normal points down (``d_tool = 0``) the lowest
corner *is* the tool's lowest point, and there is no slack where the tool meets the target. The
minimum-volume box of the knife, which the planner used before, reaches 21.6 mm below the edge's
centre when the edge points down: a cut at the top of the 14.5 mm-high carrot put it under the
table, and no plan with the edge leading was feasible. Along the part's other axes the box can be
looser than the minimum-volume one; that slack only keeps the swing higher.
"""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["tool_box_corners"]

_SIGNS = np.array(list(itertools.product((0.0, 1.0), repeat=3)))


def tool_box_corners(tool, part) -> np.ndarray:
    """(8, 3) corners (m, tool frame) of the box around ``tool``'s mesh aligned with the frame
    of ``part`` (one of ``tool.parts``)."""
    frame = np.asarray(part.frame, float)
    R, origin = frame[:3, :3], frame[:3, 3]
    local = (np.asarray(tool.mesh.vertices, float) - origin) @ R
    return (local.min(axis=0) + _SIGNS * np.ptp(local, axis=0)) @ R.T + origin
