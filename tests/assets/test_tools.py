"""Shipped tools, load_tool and mesh repair: geometry, mass properties, parts, errors, rebuild."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
import trimesh

from tests.reproducibility import assert_reproduced
from toolphys.assets import build_tool
from toolphys.assets.mesh_io import body_count, load_mesh, signed_volume
from toolphys.assets.tools import TOOL_DENSITIES, list_tools, load_tool, mass_properties
from toolphys.errors import AssetError

ROOT = Path(__file__).resolve().parents[2]

# plausible masses (kg) of the real objects these model
MASS_RANGE = {
    "hammer": (0.3, 1.0),
    "knife": (0.1, 0.35),
    "axe": (0.4, 1.5),
    "frying_pan": (0.4, 2.0),
    "wrench": (0.1, 0.5),
    "pliers": (0.1, 0.4),
    "rock": (0.2, 2.0),
    "toy_duck": (0.05, 0.4),
    "mallet": (0.2, 0.8),
    "spatula": (0.02, 0.2),
    "screwdriver": (0.04, 0.25),
    "mug": (0.2, 0.5),
}
SHIPPED = list_tools()


def winding_number(mesh: trimesh.Trimesh, points: np.ndarray) -> np.ndarray:
    """Generalised winding number (Van Oosterom–Strackee solid angles / 4π): 1 inside, 0 outside."""
    tri = np.asarray(mesh.triangles)
    out = np.empty(len(points))
    for s in range(0, len(points), 2000):
        p = points[s : s + 2000]
        a, b, c = (tri[None, :, k, :] - p[:, None, :] for k in range(3))
        la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
        num = np.einsum("pfi,pfi->pf", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("pfi,pfi->pf", a, b) * lc
               + np.einsum("pfi,pfi->pf", b, c) * la + np.einsum("pfi,pfi->pf", c, a) * lb)
        out[s : s + 2000] = 2.0 * np.arctan2(num, den).sum(axis=1) / (4.0 * np.pi)
    return out


def test_the_twelve_tools_are_shipped():
    assert set(MASS_RANGE) <= set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_mesh_is_a_closed_outward_single_body(name):
    tool = load_tool(name)
    mesh = tool.mesh
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert signed_volume(np.asarray(mesh.vertices), np.asarray(mesh.faces)) > 0
    assert body_count(mesh) == 1
    assert 200 <= len(mesh.faces) <= 2200
    lo, hi = MASS_RANGE[name]
    assert lo <= tool.mass <= hi, f"{name}: {tool.mass:.3f} kg outside [{lo}, {hi}]"
    assert tool.density == TOOL_DENSITIES[tool.material]


@pytest.mark.parametrize("name", SHIPPED)
def test_mass_properties_agree_with_trimesh(name):
    tool = load_tool(name)
    mesh = tool.mesh.copy()
    mesh.density = tool.density
    assert tool.mass == pytest.approx(mesh.mass, rel=1e-9)
    np.testing.assert_allclose(tool.center_of_mass, mesh.center_mass, atol=1e-9)
    np.testing.assert_allclose(tool.inertia, mesh.moment_inertia, rtol=1e-7, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(tool.inertia) > 0)


@pytest.mark.parametrize("name", ["hammer", "rock"])
def test_mass_properties_agree_with_monte_carlo(name):
    """Volume, centre of mass and inertia against uniform samples classified by winding number."""
    tool = load_tool(name)
    lo, hi = tool.mesh.bounds
    rng = np.random.default_rng(7)
    n = 30000
    pts = lo + (hi - lo) * rng.random((n, 3))
    inside = winding_number(tool.mesh, pts) > 0.5
    box = np.prod(hi - lo)
    volume = box * inside.mean()
    assert tool.mass == pytest.approx(tool.density * volume, rel=4 * np.sqrt(box / volume / n))
    q = pts[inside]
    com = q.mean(axis=0)
    spread = q.std(axis=0) / np.sqrt(len(q))
    assert np.all(np.abs(com - tool.center_of_mass) < 5 * spread + 1e-9)
    r = q - tool.center_of_mass
    inertia = tool.mass * ((r**2).sum(axis=1).mean() * np.eye(3) - r.T @ r / len(q))
    np.testing.assert_allclose(inertia, tool.inertia, atol=0.05 * np.abs(tool.inertia).max())


@pytest.mark.parametrize("name", SHIPPED)
def test_parts_cover_the_surface_once_with_outward_normals_on_the_surface(name):
    tool = load_tool(name)
    mesh = tool.mesh
    assert 6 <= len(tool.parts) <= 12
    faces = np.sort(np.concatenate([p.faces for p in tool.parts]))
    np.testing.assert_array_equal(faces, np.arange(len(mesh.faces)))
    centers = np.array([p.center for p in tool.parts])
    normals = np.array([p.normal for p in tool.parts])
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-12)
    _, dist, _ = trimesh.proximity.closest_point(mesh, centers)
    assert dist.max() < 1e-9
    eps = 5e-5
    assert np.all(winding_number(mesh, centers + eps * normals) < 0.5)
    assert np.all(winding_number(mesh, centers - eps * normals) > 0.5)
    for p in tool.parts:
        np.testing.assert_allclose(p.frame[:3, :3].T @ p.frame[:3, :3], np.eye(3), atol=1e-12)
        np.testing.assert_allclose(p.frame[:3, 2], p.normal, atol=1e-12)
        np.testing.assert_allclose(p.frame[:3, 3], p.center)
        assert p.area == pytest.approx(mesh.area_faces[p.faces].sum())
    assert sum(p.area for p in tool.parts) == pytest.approx(mesh.area)


@pytest.mark.parametrize("name", SHIPPED)
def test_human_parts_exist(name):
    tool = load_tool(name)
    assert tool.part(tool.human_grasp) is not tool.part(tool.human_strike)


@pytest.mark.parametrize("name", ["hammer", "mallet", "axe", "knife"])
def test_a_handle_is_bands_around_the_x_axis_short_of_the_striking_part(name):
    from toolphys.assets.tool_parts import is_band

    tool = load_tool(name)
    assert tool.human_grasp in tool.handle
    strike = tool.part(tool.human_strike)
    for part in map(tool.part, tool.handle):
        assert is_band(tool.mesh, part)
        assert abs(part.normal[0]) < 0.2  # across the handle, which runs along +x
        assert part.center[0] < strike.center[0]
    assert load_tool("rock").handle == ()


def _hammer_with(tmp_path, line):
    import shutil

    folder = tmp_path / "hammer"
    shutil.copytree(ROOT / "data" / "tools" / "hammer", folder)
    toml = folder / "tool.toml"
    toml.write_text("\n".join(line if ln.startswith("handle") else ln for ln in toml.read_text().splitlines()))
    return folder


def test_a_handle_naming_no_part_or_missing_the_persons_grasp_is_refused(tmp_path):
    with pytest.raises(AssetError, match=r"no part 'p9'; valid: handle_end \(p0\), butt \(p1\)"):
        load_tool(_hammer_with(tmp_path / "a", 'handle = ["p0", "p9"]'))
    with pytest.raises(AssetError, match=r"human_grasp 'p3' is not one of its handle's parts \['p0', 'p2'\]"):
        load_tool(_hammer_with(tmp_path / "b", 'handle = ["p0", "p2"]'))


def test_hammer_strikes_with_its_face_along_minus_z():
    tool = load_tool("hammer")
    face = tool.part(tool.human_strike)
    assert face.normal @ [0, 0, -1] > 0.999
    assert abs(face.center[2] - tool.mesh.bounds[0, 2]) < 1e-9
    handle = tool.part(tool.human_grasp)
    assert abs(handle.normal[0]) < 0.2 and handle.center[0] < 0.25
    assert tool.mesh.bounds[0, 0] == pytest.approx(0.0, abs=1e-12)


def test_knife_cuts_with_its_edge_along_minus_z():
    tool = load_tool("knife")
    assert tool.blade
    np.testing.assert_allclose(np.abs(tool.blade_normal), [0, 1, 0])
    edge = tool.part(tool.human_strike)
    assert edge.normal @ [0, 0, -1] > 0.95
    assert edge.center[0] > 0.1
    assert tool.mesh.bounds[0, 0] == pytest.approx(0.0, abs=1e-12)


# --------------------------------------------------------------------------- user meshes, errors


def _sphere() -> trimesh.Trimesh:
    return trimesh.creation.icosphere(subdivisions=2, radius=0.03)


def test_repair_merges_duplicates_and_fixes_flipped_and_inverted_faces(tmp_path):
    good = _sphere()
    soup = good.vertices[good.faces].reshape(-1, 3)
    faces = np.arange(len(soup)).reshape(-1, 3)
    rng = np.random.default_rng(3)
    flip = rng.random(len(faces)) < 0.3
    faces[flip] = faces[flip][:, ::-1]
    faces = np.concatenate([faces, faces[:5]])  # duplicated faces
    faces = faces[:, ::-1]  # and everything inside out
    path = tmp_path / "soup.obj"
    trimesh.Trimesh(soup, faces, process=False).export(path)
    repaired = load_mesh(path)
    assert len(repaired.vertices) == len(good.vertices)
    assert len(repaired.faces) == len(good.faces)
    assert repaired.is_watertight and repaired.is_winding_consistent
    assert repaired.volume == pytest.approx(good.volume, rel=1e-6)  # OBJ export rounds


@pytest.mark.parametrize("around", [False, True])
def test_repair_fills_a_small_hole(tmp_path, around):
    """One missing triangle, or the five-sided hole left by removing the faces around a vertex."""
    good = _sphere()
    removed = np.any(good.faces == 0, axis=1) if around else np.arange(len(good.faces)) == 0
    open_mesh = trimesh.Trimesh(good.vertices, good.faces[~removed], process=False)
    path = tmp_path / "holey.stl"
    open_mesh.export(path)
    repaired = load_mesh(path)
    assert repaired.is_watertight
    assert repaired.volume == pytest.approx(good.volume, rel=0.01)


@pytest.mark.parametrize("suffix", [".obj", ".stl", ".ply", ".glb", ".off"])
def test_user_mesh_formats_load_with_a_material(tmp_path, suffix):
    box = trimesh.creation.box(extents=(0.2, 0.03, 0.02))
    path = tmp_path / f"bar{suffix}"
    box.export(path)
    tool = load_tool(path, material="wood")
    assert tool.mass == pytest.approx(700.0 * 0.2 * 0.03 * 0.02, rel=1e-6)  # float32 formats
    np.testing.assert_allclose(tool.inertia, np.diag(tool.mass / 12 * np.array(
        [0.03**2 + 0.02**2, 0.2**2 + 0.02**2, 0.2**2 + 0.03**2])), rtol=1e-5, atol=1e-15)
    assert tool.human_grasp is None and 6 <= len(tool.parts) <= 12
    assert load_tool(path, density=1000.0).mass == pytest.approx(1000.0 * 0.2 * 0.03 * 0.02, rel=1e-6)


def test_shipped_density_can_be_overridden():
    assert load_tool("hammer", material="wood").mass == pytest.approx(
        load_tool("hammer").mass * 700.0 / 7850.0)


def test_missing_file_is_an_asset_error(tmp_path):
    with pytest.raises(AssetError, match="does not exist"):
        load_tool(tmp_path / "nothing.stl", density=1000.0)


def test_unreadable_file_is_an_asset_error(tmp_path):
    path = tmp_path / "junk.ply"
    path.write_bytes(b"ply\nthis is not a mesh\x00\x01")
    with pytest.raises(AssetError, match="junk.ply.*unreadable"):
        load_tool(path, density=1000.0)


def test_open_mesh_that_cannot_be_repaired_is_refused(tmp_path):
    good = _sphere()
    keep = good.triangles_center[:, 2] < 0.01
    path = tmp_path / "bowl.obj"
    trimesh.Trimesh(good.vertices, good.faces[keep], process=False).export(path)
    with pytest.raises(AssetError, match="bowl.obj.*not watertight.*open boundary loop"):
        load_tool(path, density=1000.0)


def test_two_bodies_are_refused(tmp_path):
    a = trimesh.creation.box(extents=(0.05, 0.05, 0.05))
    b = a.copy()
    b.apply_translation((0.2, 0, 0))
    path = tmp_path / "pair.stl"
    trimesh.util.concatenate([a, b]).export(path)
    with pytest.raises(AssetError, match="pair.stl.*2 separate bodies"):
        load_tool(path, density=1000.0)


def test_flat_mesh_is_refused(tmp_path):
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float) * 0.1
    path = tmp_path / "flat.obj"
    trimesh.Trimesh(v, [[0, 1, 2], [1, 3, 2], [2, 1, 0], [2, 3, 1]], process=False).export(path)
    with pytest.raises(AssetError, match="flat.obj"):
        load_tool(path, density=1000.0)


def test_unknown_name_lists_the_shipped_tools():
    with pytest.raises(AssetError, match=r"unknown tool 'spoon'.*hammer.*knife"):
        load_tool("spoon")


def test_user_mesh_without_density_says_so(tmp_path):
    path = tmp_path / "box.stl"
    trimesh.creation.box(extents=(0.1, 0.1, 0.1)).export(path)
    with pytest.raises(AssetError, match="needs a density"):
        load_tool(path)
    with pytest.raises(AssetError, match="unknown material 'unobtainium'.*steel"):
        load_tool(path, material="unobtainium")
    with pytest.raises(AssetError, match="positive finite"):
        load_tool(path, density=-3.0)


# --------------------------------------------------------------------------- the builder


def _obj_arrays(path: Path) -> dict:
    """The vertices (m) and faces of an OBJ file, as arrays."""
    mesh = trimesh.load(path, process=False)
    return {"vertices": np.asarray(mesh.vertices, dtype=float), "faces": np.asarray(mesh.faces)}


def _tool_files(folder: Path) -> dict:
    """What a built tool folder holds, parsed: the mesh's arrays, the parts (without the mesh's
    hash, which changes with the mesh's last bits) and the tool's TOML."""
    parts = json.loads((folder / "parts.json").read_text())
    parts.pop("mesh_sha256")
    return {"mesh": _obj_arrays(folder / "mesh.obj"), "parts": parts,
            "tool": tomllib.loads((folder / "tool.toml").read_text())}


def test_build_tool_is_deterministic_and_matches_the_shipped_files(tmp_path):
    """`build_tool` is bit-identical on one machine; the shipped files (built on another) within
    the README's cross-machine tolerance (tests/reproducibility.py)."""
    name = "knife"
    first = build_tool(name, tmp_path / "a")
    second = build_tool(name, tmp_path / "b")
    for file in ("mesh.obj", "parts.json", "tool.toml"):
        assert (first / file).read_bytes() == (second / file).read_bytes()
    assert_reproduced(_tool_files(first), _tool_files(ROOT / "data" / "tools" / name), name)
    assert load_tool(first).mass == pytest.approx(load_tool(name).mass, rel=1e-12)


def test_build_tool_lists_the_shapes_of_an_unknown_name(tmp_path):
    with pytest.raises(AssetError, match=r"no tool shape named 'spoon'; valid: .*hammer.*knife"):
        build_tool("spoon", tmp_path)


def test_mass_properties_of_a_rotated_offset_box_match_the_closed_form():
    """Box a × b × c, density ρ: m = ρabc, I = m/12 diag(b²+c², a²+c², a²+b²) in its own axes."""
    a, b, c, rho = 0.12, 0.05, 0.02, 2700.0
    box = trimesh.creation.box(extents=(a, b, c))
    R = trimesh.transformations.rotation_matrix(0.7, [1.0, 2.0, 3.0])
    R[:3, 3] = [0.3, -0.2, 0.1]
    box.apply_transform(R)
    mass, com, inertia = mass_properties(box, rho)
    assert mass == pytest.approx(rho * a * b * c, rel=1e-12)
    np.testing.assert_allclose(com, [0.3, -0.2, 0.1], atol=1e-14)
    local = mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    np.testing.assert_allclose(inertia, R[:3, :3] @ local @ R[:3, :3].T, rtol=1e-10, atol=1e-16)


def test_screwdriver_tip_faces_plus_x():
    tool = load_tool("screwdriver")
    tip = tool.part(tool.human_strike)
    assert tip.name == "tip" and tip.normal @ [1, 0, 0] > 0.999
    assert tip.center[0] == pytest.approx(tool.mesh.bounds[1, 0], abs=1e-9)
