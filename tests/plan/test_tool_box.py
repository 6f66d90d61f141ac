"""The tool's oriented bounding box holds the whole tool: its lowest corner is never above the
tool's lowest point, however the tool is turned."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from toolphys import load_tool
from toolphys.plan.tool_box import tool_box_corners


@pytest.mark.parametrize("name", ["hammer", "knife", "mug", "toy_duck"])
def test_the_lowest_box_corner_bounds_the_tool_from_below_in_any_orientation(name):
    tool = load_tool(name)
    corners, vertices = tool_box_corners(tool), np.asarray(tool.mesh.vertices)
    for R in Rotation.random(50, random_state=0).as_matrix():
        assert (corners @ R.T)[:, 2].min() <= (vertices @ R.T)[:, 2].min() + 1e-9


def test_the_box_is_tight_along_its_axes():
    """Each face of the box touches the tool (a minimum-volume box, not a loose one)."""
    tool = load_tool("hammer")
    corners, vertices = tool_box_corners(tool), np.asarray(tool.mesh.vertices)
    centre = corners.mean(axis=0)
    axes = np.linalg.svd(corners - centre)[2]
    for axis in axes:
        along_c, along_v = (corners - centre) @ axis, (vertices - centre) @ axis
        np.testing.assert_allclose([along_c.min(), along_c.max()], [along_v.min(), along_v.max()], atol=1e-9)


def test_the_planner_computes_a_tools_box_once_and_again_for_another_mesh():
    import dataclasses

    from toolphys.assets.robots import load_robot
    from toolphys.plan import Planner

    planner, hammer = Planner(load_robot("ur5"), knots=4), load_tool("hammer")
    first = planner.tool_box(hammer)
    assert planner.tool_box(hammer) is first
    np.testing.assert_array_equal(first, tool_box_corners(hammer))
    longer = dataclasses.replace(hammer, mesh=hammer.mesh.copy().apply_scale(2.0))
    np.testing.assert_allclose(planner.tool_box(longer), 2.0 * first, atol=1e-9)
