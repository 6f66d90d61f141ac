"""Part segmentation of tool surfaces: coverage, connectivity, creases, fixed parts, frames, cache."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import trimesh

from toolphys.assets.tool_parts import (
    BACK_SUFFIX,
    back_side,
    compute_parts,
    is_band,
    load_parts,
    part_at_point,
    part_frame,
    save_parts,
    segment_faces,
)
from toolphys.errors import AssetError


def _t_shape() -> trimesh.Trimesh:
    """A hammer-like T: a long bar along x and a cylinder (axis z) at its end, unioned."""
    bar = trimesh.creation.box(extents=(0.30, 0.02, 0.02))
    bar.apply_translation((0.15, 0, 0))
    bar = bar.subdivide().subdivide().subdivide()
    head = trimesh.creation.cylinder(radius=0.015, height=0.09, sections=20)
    head.apply_translation((0.30, 0, 0))
    return trimesh.boolean.union([bar, head], engine="manifold")


def _connected(mesh: trimesh.Trimesh, faces: np.ndarray) -> bool:
    inside = np.zeros(len(mesh.faces), dtype=bool)
    inside[faces] = True
    adj = mesh.face_adjacency
    keep = inside[adj[:, 0]] & inside[adj[:, 1]]
    G = sp.coo_matrix((np.ones(keep.sum()), (adj[keep, 0], adj[keep, 1])), shape=(len(inside),) * 2)
    _, labels = sp.csgraph.connected_components(G, directed=False)
    return len(np.unique(labels[faces])) == 1


@pytest.fixture(scope="module")
def t_shape():
    return _t_shape()


def test_parts_partition_the_surface_into_connected_patches(t_shape):
    parts = compute_parts(t_shape, n_parts=8)
    assert 6 <= len(parts) <= 12
    all_faces = np.sort(np.concatenate([p.faces for p in parts]))
    np.testing.assert_array_equal(all_faces, np.arange(len(t_shape.faces)))
    assert all(_connected(t_shape, p.faces) for p in parts)
    assert [p.index for p in parts] == list(range(len(parts)))


def test_flat_end_faces_behind_creases_are_whole_parts(t_shape):
    """Each end disc of the head is bounded by a 90° crease: it must be exactly one part."""
    parts = compute_parts(t_shape, n_parts=8)
    for sign in (-1.0, 1.0):
        disc = np.flatnonzero(
            (t_shape.face_normals @ [0, 0, sign] > 0.999)
            & (np.abs(t_shape.triangles_center[:, 2] - sign * 0.045) < 1e-6)
        )
        part = part_at_point(t_shape, parts, (0.30, 0.0, sign * 0.045))
        np.testing.assert_array_equal(np.sort(part.faces), disc)
        assert part.normal @ [0, 0, sign] > 0.999


def test_the_long_bar_is_split_along_its_length(t_shape):
    parts = compute_parts(t_shape, n_parts=8)
    along = {part_at_point(t_shape, parts, (x, 0.0, 0.01)).name for x in (0.03, 0.12, 0.21)}
    assert len(along) >= 2


def test_segmentation_is_deterministic(t_shape):
    a, names_a = segment_faces(t_shape, 8, seed=0)
    b, names_b = segment_faces(t_shape.copy(), 8, seed=0)
    np.testing.assert_array_equal(a, b)
    assert names_a == names_b


def test_fixed_parts_are_kept_whole_and_named(t_shape):
    bottom = np.flatnonzero(t_shape.face_normals @ [0, 0, -1] > 0.999)
    parts = compute_parts(t_shape, n_parts=8, fixed={"face": bottom})
    face = [p for p in parts if p.name == "face"]
    assert len(face) == 1
    np.testing.assert_array_equal(np.sort(face[0].faces), bottom)
    with pytest.raises(AssetError, match="overlaps"):
        segment_faces(t_shape, 8, fixed={"a": bottom, "b": bottom[:2]})


def test_centres_lie_on_their_own_faces_with_the_face_normal(t_shape):
    for p in compute_parts(t_shape, n_parts=8):
        dist = np.linalg.norm(t_shape.triangles_center[p.faces] - p.center, axis=1)
        k = p.faces[np.argmin(dist)]
        assert dist.min() < 1e-12
        np.testing.assert_allclose(p.normal, t_shape.face_normals[k], atol=1e-12)


@pytest.mark.parametrize("normal", [(0, 0, -1), (0, 1, 0), (1, 0, 0), (-0.6, 0.0, 0.8)])
def test_part_frame_is_right_handed_with_z_along_the_normal(normal):
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    T = part_frame(np.array([0.1, 0.2, 0.3]), n)
    R = T[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    np.testing.assert_allclose(R[:, 2], n, atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], [0.1, 0.2, 0.3])
    if abs(n[0]) < 0.9:
        assert R[1, 0] == pytest.approx(0.0, abs=1e-12)  # x axis stays in the plane of tool x


def test_parts_round_trip_through_json(tmp_path, t_shape):
    parts = compute_parts(t_shape, n_parts=8)
    path = tmp_path / "parts.json"
    save_parts(path, t_shape, parts)
    back = load_parts(path, t_shape)
    assert [p.name for p in back] == [p.name for p in parts]
    for p, q in zip(parts, back, strict=True):
        np.testing.assert_array_equal(p.faces, q.faces)
        np.testing.assert_array_equal(p.center, q.center)
        np.testing.assert_array_equal(p.frame, q.frame)
        assert p.area == q.area


def test_a_cache_of_another_mesh_is_refused(tmp_path, t_shape):
    path = tmp_path / "parts.json"
    save_parts(path, t_shape, compute_parts(t_shape, n_parts=8))
    moved = t_shape.copy()
    moved.apply_translation((1e-6, 0, 0))
    with pytest.raises(AssetError, match="parts.json.*different mesh.*build_tools"):
        load_parts(path, moved)


def test_bad_arguments_are_refused(t_shape):
    with pytest.raises(AssetError, match=r"n_parts = 3 .*\[6, 12\]"):
        segment_faces(t_shape, 3)
    tiny = trimesh.creation.box()
    with pytest.raises(AssetError, match="12 faces"):
        segment_faces(tiny, 8)


def test_the_hammers_handle_segments_are_bands_and_its_faces_are_not():
    from toolphys.assets import load_tool

    hammer = load_tool("hammer")
    bands = {p.name for p in hammer.parts if is_band(hammer.mesh, p)}
    assert {"p0", "p2", "p3", "p4"} <= bands  # the four handle segments
    assert not bands & {"p1", "p6", "p7"}  # the butt, the face, the head's top: one side each


def test_a_bands_back_side_is_across_the_handle_facing_the_other_way():
    from toolphys.assets import load_tool

    hammer = load_tool("hammer")
    mesh = hammer.mesh
    for name in ("p0", "p2", "p3", "p4"):
        front = hammer.part(name)
        back = back_side(mesh, front)
        assert back.name == name + BACK_SUFFIX and back.index == front.index
        assert back.normal @ front.normal < -0.95
        # across the handle (12-14 mm thick), within one mesh face of the mirror point along it
        gap = (front.center - back.center) @ front.normal
        assert 0.010 < gap < 0.016, (name, gap)
        assert abs((front.center - back.center)[0]) < 0.01
        _, distance, face = trimesh.proximity.closest_point(mesh, back.center[None])
        assert distance[0] < 1e-9 and face[0] in front.faces
        np.testing.assert_allclose(back.frame[:3, 2], back.normal, atol=1e-12)
        np.testing.assert_allclose(back.frame[:3, 3], back.center, atol=1e-12)


def test_no_back_side_where_the_hand_has_no_room_or_there_is_one_side():
    from toolphys.assets import load_tool

    hammer = load_tool("hammer")
    assert back_side(hammer.mesh, hammer.part("p6")) is None  # the flat face is not a band
    # the head's sides wrap around it, but their other side is the head's back beside the handle
    assert is_band(hammer.mesh, hammer.part("p5")) and back_side(hammer.mesh, hammer.part("p5")) is None
    assert back_side(hammer.mesh, hammer.part("p5"), hand_radius=0.001) is not None
