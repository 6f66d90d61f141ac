"""Part labels a person can read (``handle``, ``face``): aliases of the index names, unique, from
the geometry, kept in tool.toml's ``[part_labels]``; a user's mesh keeps ``p0 … pN``."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import trimesh

from toolphys.assets.part_names import LABEL_PATTERN, PartSpot, name_parts
from toolphys.assets.tool_parts import BACK_SUFFIX, is_band
from toolphys.assets.tools import list_tools, load_tool
from toolphys.errors import AssetError

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = list_tools()

# the label of the part a person grasps and the one they strike or cut with
PERSONS_PARTS = {
    "hammer": ("handle", "face"),
    "mallet": ("handle", "face"),
    "axe": ("handle", "edge"),
    "knife": ("handle", "edge"),
    "frying_pan": ("handle", "bottom"),
    "spatula": ("handle", "blade_bottom"),
    "mug": ("handle", "bottom"),
    "screwdriver": ("handle_bottom", "tip"),
    "wrench": ("shank_bottom", "head_right"),
    "pliers": ("left_handle_bottom", "jaws"),
    "rock": ("top", "bottom"),
    "toy_duck": ("head_right", "body_left"),
}

# the tool-frame direction each direction word of a label means
DIRECTIONS = {"front": (1, 0, 0), "rear": (-1, 0, 0), "left": (0, 1, 0), "right": (0, -1, 0),
              "top": (0, 0, 1), "bottom": (0, 0, -1)}


def test_every_shipped_tool_names_its_persons_parts():
    assert set(PERSONS_PARTS) == set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_index_name_and_label_find_the_same_part_and_so_do_their_back_sides(name):
    tool = load_tool(name)
    for part in tool.parts:
        assert tool.part(part.name) is part and tool.part(part.label) is part and tool.part(part.index) is part
    assert tool.back_sides or name not in ("hammer", "knife", "axe", "mallet", "spatula")
    for index, back in tool.back_sides.items():
        front = tool.parts[index]
        assert back.name == front.name + BACK_SUFFIX and back.label == front.label + BACK_SUFFIX
        assert tool.part(front.name + BACK_SUFFIX) is back and tool.part(front.label + BACK_SUFFIX) is back


@pytest.mark.parametrize("name", SHIPPED)
def test_every_segmented_part_has_its_own_label_and_no_name_is_used_twice(name):
    tool = load_tool(name)
    for part in tool.parts:
        if re.fullmatch(r"p\d+", part.name):
            assert part.label != part.name and LABEL_PATTERN.fullmatch(part.label), part.title
        else:  # a declared feature ("edge", "tip") is its own label
            assert part.label == part.name
    surfaces = list(tool.parts) + list(tool.back_sides.values())
    names = [n for p in surfaces for n in dict.fromkeys((p.name, p.label))]
    assert len(names) == len(set(names)), names


@pytest.mark.parametrize("name", SHIPPED)
def test_the_persons_parts_have_sensible_labels(name):
    tool = load_tool(name)
    assert (tool.part(tool.human_grasp).label, tool.part(tool.human_strike).label) == PERSONS_PARTS[name]


@pytest.mark.parametrize("name", SHIPPED)
def test_a_labels_direction_words_say_where_the_part_is_or_which_way_it_faces(name):
    """``left`` is +y, ``bottom`` −z, …: a part so labelled faces that way (a band, all round,
    is exempt) or lies on that side of the tool's bounding-box centre."""
    tool = load_tool(name)
    middle = tool.mesh.bounds.mean(axis=0)
    for part in tool.parts:
        for word in set(part.label.split("_")) & set(DIRECTIONS):
            d = np.asarray(DIRECTIONS[word], float)
            faces = not is_band(tool.mesh, part) and part.normal @ d > 0.3
            lies = (part.center - middle) @ d > 0
            assert faces or lies, f"{name}: {part.title} normal {part.normal.round(2)} centre {part.center.round(3)}"


def test_the_unknown_part_error_lists_labels_index_names_and_back_sides():
    with pytest.raises(AssetError, match=r"no part 'claw'; valid: handle_end \(p0\), butt \(p1\), .*"
                                         r"handle \(p3\), .*face \(p6\).*other sides: .*handle_back \(p3_back\)"):
        load_tool("hammer").part("claw")
    with pytest.raises(AssetError, match=r"no part 'face_back'"):  # the face is no band
        load_tool("hammer").part("face_back")


def test_a_users_mesh_keeps_its_index_names(tmp_path):
    path = tmp_path / "bar.stl"
    trimesh.creation.box(extents=(0.2, 0.03, 0.02)).export(path)
    tool = load_tool(path, material="wood")
    assert all(re.fullmatch(r"p\d+", p.name) and p.label == p.name == p.title for p in tool.parts)


def _spots(tool) -> tuple[PartSpot, ...]:
    """The hammer's labels as spots at its parts' centres, facing their normals (none for bands)."""
    return tuple(PartSpot(p.label, tuple(p.center), None if is_band(tool.mesh, p) else tuple(p.normal))
                 for p in tool.parts)


def test_labels_follow_the_spots_not_their_order():
    tool = load_tool("hammer")
    spots = _spots(tool)
    expected = {p.name: p.label for p in tool.parts}
    assert name_parts(tool.mesh, tool.parts, spots, "hammer") == expected
    assert name_parts(tool.mesh, tool.parts, spots[::-1], "hammer") == expected


def test_spots_that_cannot_label_every_part_once_are_refused():
    tool = load_tool("hammer")
    spots = _spots(tool)
    with pytest.raises(AssetError, match="7 part spots .* for 8 parts"):
        name_parts(tool.mesh, tool.parts, spots[:-1], "hammer")
    with pytest.raises(AssetError, match="distinct lowercase words"):
        name_parts(tool.mesh, tool.parts, (*spots[:-1], PartSpot("handle", (0.0, 0.0, 0.0))), "hammer")
    with pytest.raises(AssetError, match="distinct lowercase words"):
        name_parts(tool.mesh, tool.parts, (*spots[:-1], PartSpot("top_back", (0.0, 0.0, 0.0))), "hammer")
    facing_nowhere = tuple(PartSpot(s.label, s.point, (0.0, 0.0, 1.0)) for s in spots)
    with pytest.raises(AssetError, match="no one-to-one labelling lets every part face its spot"):
        name_parts(tool.mesh, tool.parts, facing_nowhere, "hammer")


def _labelled(tmp_path, name, **labels) -> Path:
    """A copy of the shipped tool ``name`` whose ``[part_labels]`` table is ``labels``."""
    folder = tmp_path / name
    shutil.copytree(ROOT / "data" / "tools" / name, folder)
    toml = folder / "tool.toml"
    head = toml.read_text().split("[part_labels]")[0]
    toml.write_text(head + "[part_labels]\n" + "".join(f'{k} = "{v}"\n' for k, v in labels.items()))
    return folder


def test_a_tool_file_with_clashing_or_stray_labels_is_refused(tmp_path):
    with pytest.raises(AssetError, match=r"part names \['handle'\] name more than one part"):
        load_tool(_labelled(tmp_path / "a", "hammer", p0="handle", p3="handle"))
    with pytest.raises(AssetError, match=r"part names \['edge'\] name more than one part"):
        load_tool(_labelled(tmp_path / "b", "knife", p2="edge"))
    with pytest.raises(AssetError, match=r"part labels for parts \['p9'\] there are not"):
        load_tool(_labelled(tmp_path / "c", "hammer", p9="claw"))
    with pytest.raises(AssetError, match=r"part labels \['Handle', 'p4'\] are not lowercase words"):
        load_tool(_labelled(tmp_path / "d", "hammer", p3="Handle", p0="p4"))
    tool = load_tool(_labelled(tmp_path / "e", "hammer", p3="grip"))
    assert tool.part("grip") is tool.part("p3") and tool.part("p0").label == "p0"
