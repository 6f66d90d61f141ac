"""Visual meshes of the shipped robots: every geometry drawn, primitives to their size, and a
broken mesh file refused by name instead of left out."""

import numpy as np
import pytest

from toolphys.assets import load_robot
from toolphys.assets.visual_meshes import visual_meshes
from toolphys.errors import AssetError


@pytest.mark.parametrize("name", ["ur5", "baxter_right", "human_arm", "panda"])
def test_every_visual_geometry_of_a_shipped_robot_has_triangles(name):
    visual = load_robot(name).visual_model
    meshes = visual_meshes(visual)
    assert [m.index for m in meshes] == list(range(len(visual.geometryObjects)))
    for mesh in meshes:
        assert len(mesh.faces) > 0 and mesh.faces.max() < len(mesh.vertices)
        assert np.isfinite(mesh.vertices).all()


def test_primitives_are_drawn_to_their_size():
    visual = load_robot("baxter_right").visual_model
    by_index = {m.index: m for m in visual_meshes(visual)}
    seen = set()
    for i, geom in enumerate(visual.geometryObjects):
        g, kind, extent = geom.geometry, type(geom.geometry).__name__, np.ptp(by_index[i].vertices, axis=0)
        if kind == "Box":
            np.testing.assert_allclose(extent, 2 * np.asarray(g.halfSide), rtol=1e-12)
        elif kind == "Cylinder":
            np.testing.assert_allclose(extent, [2 * g.radius, 2 * g.radius, 2 * g.halfLength], rtol=1e-2)
        elif kind == "Sphere":
            np.testing.assert_allclose(extent, 2 * g.radius, rtol=1e-2)
        else:
            continue
        seen.add(kind)
    assert seen == {"Box", "Cylinder", "Sphere"}


def test_an_unreadable_mesh_file_is_named_not_skipped(tmp_path):
    visual = load_robot("ur5").visual_model.copy()
    broken = tmp_path / "broken.dae"
    broken.write_text("not a COLLADA file")
    geom = visual.geometryObjects[2]
    geom.meshPath = str(broken)
    with pytest.raises(AssetError, match=rf"'{geom.name}'.*broken\.dae"):
        visual_meshes(visual)
