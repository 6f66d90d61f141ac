"""The ``"cracks"`` opening of `FractureModel`: a crack opens as it grows, its front stays shared."""

import numpy as np
import pytest

from tests.sim.tet_grids import box_tets
from toolphys import SimulationError
from toolphys.assets.tet_quality import boundary_faces, signed_volumes
from toolphys.sim.collision_mesh import CollisionMesh
from toolphys.sim.fracture import FractureModel, separate_copies
from toolphys.sim.normal_collisions import BarrierContact

H = 0.01  # m, cube side of the test grids


def _faces_on_plane_x(model, vertices, tets, x, below_z=np.inf):
    """Interior faces whose three vertices lie on the plane ``x`` and at most at height ``below_z``."""
    corners = vertices[tets[model.pairs[:, 0, None], model.local_a]]
    on = np.isclose(corners[..., 0], x).all(axis=1) & (corners[..., 2] <= below_z + 1e-12).all(axis=1)
    return np.nonzero(on)[0]


def test_a_partial_crack_opens_behind_its_front_and_keeps_one_piece():
    vertices, tets = box_tets(2, 2, 2, H)
    model = FractureModel(vertices, tets, 1.1, opening="cracks")
    model.broken[_faces_on_plane_x(model, vertices, tets, H, below_z=H)] = True  # lower half of x = h
    new_tets, source = model.split(tets.astype(np.int64), len(vertices))
    plane = np.isclose(vertices[:, 0], H)
    behind_front = np.nonzero(plane & (vertices[:, 2] < H - 1e-12))[0]  # the crack front is the line z = h
    assert np.array_equal(np.sort(source[len(vertices):]), behind_front)
    assert model.copies_needed(tets) == len(behind_front)
    assert len(model.fragment_volume_fractions()) == 1
    assert np.array_equal(source[new_tets], tets)
    # both crack faces join the boundary: 2 squares × 2 triangles × 2 sides
    assert len(boundary_faces(new_tets)) == len(boundary_faces(tets)) + 8


def test_the_same_crack_does_not_open_under_fragment_opening():
    vertices, tets = box_tets(2, 2, 2, H)
    model = FractureModel(vertices, tets, 1.1)
    model.broken[_faces_on_plane_x(model, vertices, tets, H, below_z=H)] = True
    assert model.copies_needed(tets) == 0
    _, source = model.split(tets.astype(np.int64), len(vertices))
    assert len(source) == len(vertices)


def test_a_crack_through_the_body_opens_as_the_fragment_split_does():
    vertices, tets = box_tets(2, 1, 2, H)
    cracks = FractureModel(vertices, tets, 1.1, opening="cracks")
    fragments = FractureModel(vertices, tets, 1.1)
    for model in (cracks, fragments):
        model.broken[_faces_on_plane_x(model, vertices, tets, H)] = True
    tets_c, source_c = cracks.split(tets.astype(np.int64), len(vertices))
    tets_f, source_f = fragments.split(tets.astype(np.int64), len(vertices))
    assert np.array_equal(source_c, source_f) and np.array_equal(tets_c, tets_f)
    assert cracks.fragment_volume_fractions() == pytest.approx([0.5, 0.5])


def test_opened_copies_move_into_their_own_side_without_intersection():
    vertices, tets = box_tets(2, 2, 2, H)
    model = FractureModel(vertices, tets, 1.1, opening="cracks")
    model.broken[_faces_on_plane_x(model, vertices, tets, H, below_z=H)] = True
    new_tets, source = model.split(tets.astype(np.int64), len(vertices))
    n = len(vertices)
    eps = 1e-5
    x = separate_copies(vertices[source], new_tets, source, n, eps, plane_z=0.0)
    shift = np.linalg.norm(x - vertices[source], axis=1)
    assert np.allclose(shift[n:], eps) and np.all(shift[:n] == 0.0)  # copies moved eps, originals stayed
    side = np.sign(x[n:, 0] - H)
    rest = vertices[source]
    own = np.array([np.sign(rest[new_tets[(new_tets == v).any(axis=1)]].mean(axis=(0, 1))[0] - H)
                    for v in range(n, len(source))])
    assert np.array_equal(side, own)  # each copy went to the side of the crack its tets are on
    assert np.all(signed_volumes(x, new_tets) > 0)
    assert x[:, 2].min() >= 0.0
    surface = boundary_faces(new_tets)
    contact = BarrierContact(CollisionMesh.from_bodies([(0, len(x), surface, True, True)], plane_z=-1.0), dhat=1e-4)
    assert not contact.has_intersections(x)
    assert contact.minimum_distance(x) > 0.0


def test_crack_opening_needs_face_connected_vertex_stars():
    # two tets sharing only the edge (0, 1): vertex 0's tets are not joined through a face
    vertices = np.array([[0, 0, 0], [0, 0, 1], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], dtype=float)
    tets = np.array([[0, 1, 2, 3], [0, 1, 4, 5]])
    tets[signed_volumes(vertices, tets) < 0] = tets[signed_volumes(vertices, tets) < 0][:, [0, 1, 3, 2]]
    FractureModel(vertices, tets, 1.1)  # fragment opening does not need it
    with pytest.raises(SimulationError, match="share only an edge or a vertex"):
        FractureModel(vertices, tets, 1.1, opening="cracks")


def test_an_unknown_opening_is_refused():
    vertices, tets = box_tets(1, 1, 1, H)
    with pytest.raises(SimulationError, match="opening must be one of"):
        FractureModel(vertices, tets, 1.1, opening="shatter")
