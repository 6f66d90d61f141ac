"""The tool's box holds the whole tool: its lowest corner is never above the tool's lowest point,
however the tool is turned; aligned with the striking part, it is exact along the part's normal."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from toolphys import load_tool
from toolphys.plan.tool_box import tool_box_corners


@pytest.mark.parametrize("name", ["hammer", "knife", "mug", "toy_duck"])
def test_the_lowest_box_corner_bounds_the_tool_from_below_in_any_orientation(name):
    tool = load_tool(name)
    vertices = np.asarray(tool.mesh.vertices)
    for part in tool.parts:
        corners = tool_box_corners(tool, part)
        for R in Rotation.random(20, random_state=part.index).as_matrix():
            assert (corners @ R.T)[:, 2].min() <= (vertices @ R.T)[:, 2].min() + 1e-9


@pytest.mark.parametrize("name", ["hammer", "knife", "rock"])
def test_every_face_of_the_box_touches_the_tool(name):
    """Along each axis of the part's frame the box spans exactly the mesh: no loose face."""
    tool = load_tool(name)
    vertices = np.asarray(tool.mesh.vertices)
    for part in tool.parts:
        corners = tool_box_corners(tool, part)
        for axis in np.asarray(part.frame)[:3, :3].T:
            np.testing.assert_allclose([(corners @ axis).min(), (corners @ axis).max()],
                                       [(vertices @ axis).min(), (vertices @ axis).max()], atol=1e-12)


def test_with_the_knifes_edge_pointing_down_its_lowest_corner_is_the_edge():
    """The cut the carrot needs: edge first, its normal straight down. The box's lowest corner is
    level with the edge's centre, the knife's lowest point (its minimum-volume box reaches
    21.6 mm lower, below the 14.5 mm-high carrot's table)."""
    knife = load_tool("knife")
    edge = next(p for p in knife.parts if p.name == knife.human_strike)
    down = Rotation.align_vectors([[0.0, 0.0, -1.0]], [edge.normal])[0].as_matrix()
    for spin in np.linspace(0.0, 2 * np.pi, 7):
        R = Rotation.from_rotvec([0.0, 0.0, spin]).as_matrix() @ down
        lowest_corner = (tool_box_corners(knife, edge) @ R.T)[:, 2].min()
        assert lowest_corner == pytest.approx((R @ edge.center)[2], abs=1e-9)
        assert lowest_corner == pytest.approx((np.asarray(knife.mesh.vertices) @ R.T)[:, 2].min(), abs=1e-9)
