"""Tools: the objects used as tools, shipped or from any user mesh.

Tool frame
----------
Every shipped mesh is stored in its *tool frame* (metres):

* tools with a handle (hammer, knife, axe, frying pan, wrench, pliers, mallet, spatula,
  screwdriver): the origin is at the grip end of the handle and the handle runs along **+x**;
* the hammer's (and mallet's) head is at the far end of the handle, its striking face's outward
  normal along **−z**;
* the knife's blade runs along +x beyond the handle, its cutting edge (a 0.6 mm flat, the part
  named ``"edge"``) facing **−z** and the blade plane's normal along **±y**
  (``Tool.blade_normal = (0, 1, 0)``); the axe's edge (a 1 mm flat, also ``"edge"``) faces −z at
  the bottom of its head and its blade plane is x–z as well;
* the frying pan's bottom faces −z, the spatula's blade underside faces −z, the screwdriver's
  tip faces +x; the wrench and the pliers lie flat in the x–y plane (thickness along z);
* tools without a handle (rock, toy duck, mug): the origin is the centre of mass; the rock's
  axes are its principal axes of inertia (longest extent along x), the duck and the mug stand
  upright (+z up) with the duck's beak and the mug's handle towards +x.

``tool.toml`` names the part a person grasps (``human_grasp``) and strikes or cuts with
(``human_strike``): the parts holding the surface points nearest to its ``grasp_point`` and
``strike_point`` (the handle's middle, the hammer face's centre, the knife's edge, …), and may
list the parts of its ``handle``; its ``[part_labels]`` table gives the parts their labels
(``p3 = "handle"``, `toolphys.assets.part_names`), by which `Tool.part` finds them as well.

User meshes keep the frame they are given in.

Mass properties
---------------
For a closed outward surface, with ``V_f = a·(b×c)/6`` the signed volume of the tetrahedron
``(0, a, b, c)`` over face ``f``: ``V = Σ V_f``, ``c = Σ V_f (a+b+c)/4 / V`` and the volume
covariance ``C = Σ V_f/20 (a aᵀ + b bᵀ + c cᵀ + (a+b+c)(a+b+c)ᵀ)``. With density ``ρ``
(kg/m³): mass ``m = ρV`` and inertia about the centre of mass
``I = ρ (tr(C') 𝟙 − C')``, ``C' = C − V c cᵀ`` (kg m²).

Densities (``TOOL_DENSITIES``, kg/m³) are handbook values: carbon steel 7850, hardwood (beech,
ash, hickory at 12 % moisture, USDA Wood Handbook FPL-GTR-190: 650–830) 700, granite/basalt
rock 2600, engineering plastics (ABS 1050, nylon 6/6 1140) 1100, porcelain/stoneware 2400,
aluminium 2700.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import trimesh

from toolphys.assets.mesh_io import MESH_SUFFIXES, load_mesh
from toolphys.assets.part_names import label_parts
from toolphys.assets.paths import data_dir
from toolphys.assets.tool_parts import compute_parts, load_parts
from toolphys.assets.types import Tool
from toolphys.errors import AssetError

__all__ = [
    "TOOL_DENSITIES", "MIN_PART_FACES", "list_tools", "load_tool", "mass_properties",
    "refine_for_parts", "tools_dir",
]

MIN_PART_FACES = 300

TOOL_DENSITIES: dict[str, float] = {
    "steel": 7850.0,
    "wood": 700.0,
    "stone": 2600.0,
    "plastic": 1100.0,
    "ceramic": 2400.0,
    "aluminium": 2700.0,
}


def tools_dir() -> Path:
    """Folder of the shipped tools, ``data/tools``."""
    return data_dir() / "tools"


def list_tools() -> list[str]:
    """Names of the shipped tools (folders of ``data/tools`` holding a ``tool.toml``), sorted."""
    root = tools_dir()
    if not root.is_dir():
        return []
    return sorted(p.parent.name for p in root.glob("*/tool.toml"))


def mass_properties(mesh: trimesh.Trimesh, density: float) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass (kg), centre of mass (m) and inertia about it (kg m²) of a solid of uniform density.

    See the module docstring for the formulas; ``mesh`` must be closed and outward oriented.
    """
    v = np.asarray(mesh.vertices, dtype=np.float64)
    f = np.asarray(mesh.faces, dtype=np.int64)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    vol_f = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    volume = vol_f.sum()
    s = a + b + c
    com = (vol_f[:, None] * s).sum(axis=0) / (4.0 * volume)
    cov = np.einsum("i,ij,ik->jk", vol_f / 20.0, a, a)
    cov += np.einsum("i,ij,ik->jk", vol_f / 20.0, b, b)
    cov += np.einsum("i,ij,ik->jk", vol_f / 20.0, c, c)
    cov += np.einsum("i,ij,ik->jk", vol_f / 20.0, s, s)
    cov_com = cov - volume * np.outer(com, com)
    inertia = density * (np.trace(cov_com) * np.eye(3) - cov_com)
    return float(density * volume), com, 0.5 * (inertia + inertia.T)


def refine_for_parts(mesh: trimesh.Trimesh, min_faces: int = MIN_PART_FACES) -> trimesh.Trimesh:
    """``mesh`` with every triangle split into four (edge midpoints) until it has at least
    ``min_faces`` faces, so that a coarse mesh (a 12-triangle box) can be cut into parts. The
    shape, volume and mass properties are unchanged."""
    while len(mesh.faces) < min_faces:
        v, f = trimesh.remesh.subdivide(mesh.vertices, mesh.faces)
        mesh = trimesh.Trimesh(v, f, process=False)
    return mesh


def _resolve_density(density, material, where: str) -> tuple[str, float]:
    if material is not None and material not in TOOL_DENSITIES:
        raise AssetError(
            f"{where}: unknown material '{material}'; valid: {sorted(TOOL_DENSITIES)}"
        )
    if density is None:
        if material is None:
            raise AssetError(
                f"{where}: a user mesh needs a density (kg/m³), e.g. load_tool(path, density=700), "
                f"or a material name, one of {sorted(TOOL_DENSITIES)}"
            )
        density = TOOL_DENSITIES[material]
    density = float(density)
    if not (math.isfinite(density) and density > 0.0):
        raise AssetError(f"{where}: density must be a positive finite number (kg/m³), got {density}")
    return material or "custom", density


def _from_folder(folder: Path, density, material) -> Tool:
    toml_path = folder / "tool.toml"
    try:
        cfg = tomllib.loads(toml_path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise AssetError(f"tool file '{toml_path}' is unreadable: {exc}") from exc
    for key in ("name", "material", "density", "mesh", "parts"):
        if key not in cfg:
            raise AssetError(f"tool file '{toml_path}' lacks the field '{key}'")
    if density is None and material is None:
        material, density = cfg["material"], cfg["density"]
    material, density = _resolve_density(density, material, f"tool '{cfg['name']}'")
    mesh = load_mesh(folder / cfg["mesh"])
    labels = cfg.get("part_labels", {})
    if not isinstance(labels, dict):
        raise AssetError(f"tool file '{toml_path}': part_labels must be a table (index name = \"label\")")
    parts = label_parts(load_parts(folder / cfg["parts"], mesh), labels, f"tool file '{toml_path}'")
    mass, com, inertia = mass_properties(mesh, density)
    blade_normal = cfg.get("blade_normal")
    tool = Tool(
        name=str(cfg["name"]), mesh=mesh, material=material, density=density, mass=mass,
        center_of_mass=com, inertia=inertia, parts=parts,
        human_grasp=cfg.get("human_grasp"), human_strike=cfg.get("human_strike"),
        handle=tuple(str(n) for n in cfg.get("handle", ())),
        blade=bool(cfg.get("blade", False)),
        blade_normal=None if blade_normal is None else np.asarray(blade_normal, dtype=np.float64),
    )
    for key in ("human_grasp", "human_strike"):
        if getattr(tool, key) is not None:
            tool.part(getattr(tool, key))
    for name in tool.handle:
        tool.part(name)
    if tool.handle and tool.human_grasp is not None and tool.human_grasp not in tool.handle:
        raise AssetError(f"tool file '{toml_path}': human_grasp {tool.human_grasp!r} is not one of its handle's "
                         f"parts {list(tool.handle)}")
    return tool


def load_tool(name_or_path: str | Path, density: float | None = None,
              material: str | None = None) -> Tool:
    """A shipped tool by name, or a tool from a mesh file (OBJ, STL, PLY, GLB/GLTF, OFF).

    Parameters
    ----------
    name_or_path : one of :func:`list_tools`, a shipped-style folder holding ``tool.toml``, or a
        mesh file (repaired on load, see :mod:`toolphys.assets.mesh_io`, subdivided to at least
        ``MIN_PART_FACES`` faces, see :func:`refine_for_parts`; its parts are computed).
    density : kg/m³; overrides the shipped one. Required for a mesh file unless ``material``.
    material : one of ``TOOL_DENSITIES``; its density is used when ``density`` is None.
    """
    target = Path(name_or_path)
    shipped = list_tools()
    if str(name_or_path) in shipped:
        return _from_folder(tools_dir() / name_or_path, density, material)
    if target.is_dir() and (target / "tool.toml").is_file():
        return _from_folder(target, density, material)
    looks_like_path = target.suffix.lower() in MESH_SUFFIXES or len(target.parts) > 1
    if not looks_like_path and not target.exists():
        raise AssetError(f"unknown tool '{name_or_path}'; shipped tools: {shipped}, or give a mesh "
                         f"file path ({', '.join(MESH_SUFFIXES)})")
    mat, rho = _resolve_density(density, material, f"mesh file '{target}'")
    mesh = refine_for_parts(load_mesh(target))
    mass, com, inertia = mass_properties(mesh, rho)
    return Tool(
        name=target.stem, mesh=mesh, material=mat, density=rho, mass=mass, center_of_mass=com,
        inertia=inertia, parts=compute_parts(mesh),
    )
