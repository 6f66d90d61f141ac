"""The catalogue of shipped tools: their solids, declared features and what a person does with them.

`TOOL_SHAPES` maps each shipped tool's name to its `ToolShape` (material, description, the points
a person grasps and strikes with, the frame its mesh is stored in, …) and to the function that
builds its solid from `toolphys.assets.solid_modelling` primitives, lofts and boolean unions at
fixed resolutions; the only random shape (the rock) takes a fixed seed, so every solid is the
same on every call. `toolphys.assets.tool_build.build_tool` turns them into the files of
``data/tools/<name>/``. The tool-frame conventions (grip end of the handle at the origin, handle
along +x, …) are those documented in :mod:`toolphys.assets.tools`; lengths are in metres.

Dimensions are those of common hand tools (a 16 oz claw hammer without its claw, a 15 cm
chef's knife, a 0.6 kg hatchet, a 24 cm pan, a 20 cm combination wrench, 18 cm pliers, a
fist-sized rock, a 10 cm toy duck, a carpenter's mallet, a kitchen spatula, a 20 cm
screwdriver, a 300 ml mug). Each tool is one material (see
`toolphys.assets.tools.TOOL_DENSITIES`): a tool made of several (a wooden-handled axe) is
modelled in the one that carries most of its mass.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import manifold3d as mf
import numpy as np
import trimesh

from toolphys.assets.part_names import PartSpot
from toolphys.assets.solid_modelling import bar_x, loft, manifold_from_mesh, revolved_z, solid_union

__all__ = [
    "ToolShape", "TOOL_SHAPES", "KNIFE_EDGE_HALF_WIDTH", "AXE_EDGE_HALF_WIDTH",
    "hammer", "knife", "knife_features", "axe", "axe_features", "frying_pan", "wrench", "pliers",
    "rock", "toy_duck", "mallet", "spatula", "screwdriver", "screwdriver_features", "mug",
]


@dataclass(frozen=True)
class ToolShape:
    """What the builder knows of one tool beyond its mesh.

    grasp_point / strike_point : (3,) tool-frame points (m) on or near the surface; the parts
    containing the nearest surface points become ``human_grasp`` / ``human_strike``.
    palm_side : (3,) tool-frame outward normal of the surface a right hand's palm holds, or None.
    When given, ``human_grasp`` is the part nearest to ``grasp_point`` among those whose normal
    is within 45° of it (`toolphys.assets.tool_build.grasp_part`). The segmentation cuts a
    handle into bands whose frame sits on one side of the band; the planner's gripper approaches a part along its normal, so
    the side decides which hand's grip the part is. A right hand's power grip on a handle along
    +x, thumb towards the head (+x) and fingers curled the way the striking face points (−z),
    has its palm's outward normal along thumb × fingers = x × (−z) = +y: the palm lies against
    the handle's −y side (``palm_side = (0, −1, 0)``; see tests/plan/test_human_grip.py).
    handle_end : x (m, tool frame) where the handle meets the head or blade, or None (no
    handle): the bands (`toolphys.assets.tool_parts.is_band`) whose centre lies short of it are
    the tool's ``handle``, anywhere along which a person may hold it.
    min_edge : seam edges shorter than this (m) are collapsed (0: the shape has no seams).
    features : declared parts (name → faces) kept whole by the segmentation, e.g. a cutting edge.
    part_spots : one `toolphys.assets.part_names.PartSpot` per segmented part (the declared
    features keep their own names): the label of the part at each spot, a point (m) and facing
    in the build frame, moved with the mesh like the grasp and strike points.
    origin : ``"grip"`` (built in the tool frame), ``"com"`` (no handle: translated so that the
    centre of mass is the origin) or ``"principal"`` (also rotated so that the principal axes of
    inertia are the tool axes, largest extent along x). The two points are moved with the mesh.
    """

    name: str
    material: str
    description: str
    grasp_point: tuple[float, float, float]
    strike_point: tuple[float, float, float]
    palm_side: tuple[float, float, float] | None = None
    blade: bool = False
    blade_normal: tuple[float, float, float] | None = None
    origin: str = "grip"
    n_parts: int = 8
    features: Callable[[trimesh.Trimesh], dict[str, np.ndarray]] | None = None
    min_edge: float = 4.5e-4
    handle_end: float | None = None
    part_spots: tuple[PartSpot, ...] = ()


def _on_ellipsoid(label: str, direction, semi_axes, centre=(0.0, 0.0, 0.0)) -> PartSpot:
    """The spot of the ellipsoid ``centre + semi_axes · u`` (m) at ``u`` = unit ``direction``,
    facing the ellipsoid's normal there, ``u / semi_axes``."""
    u = np.asarray(direction, float) / np.linalg.norm(direction)
    semi = np.asarray(semi_axes, float)
    return PartSpot(label, tuple(np.asarray(centre, float) + semi * u), tuple(u / semi))


# the solids (tool frame: grip end of the handle at the origin, handle along +x)

#: half width (m) of the knife's flat cutting edge at the heel (it halves towards the tip)
KNIFE_EDGE_HALF_WIDTH = 0.0003
#: half width (m) of the axe's flat cutting edge
AXE_EDGE_HALF_WIDTH = 0.0005


def hammer() -> mf.Manifold:
    """All-steel hammer: 0.29 m elliptic handle, cylindrical head (axis z) whose flat striking
    face, 26 mm across, faces −z at z = −45 mm; a tapered peen on top."""
    handle = bar_x(0.0, 0.285, lambda u: 0.0062 + 0.0008 * (1 - u), lambda u: 0.0100 + 0.0012 * (1 - u),
                   n=14, stations=12)
    head = revolved_z(
        [(0.0, -0.045), (0.013, -0.045), (0.013, -0.030), (0.013, -0.015), (0.013, 0.0),
         (0.013, 0.015), (0.013, 0.030), (0.009, 0.045), (0.0, 0.045)],
        24,
    ).translate((0.285, 0.0, 0.0))
    return solid_union(handle, head)


def knife() -> mf.Manifold:
    """All-steel chef's knife, one loft: a 0.10 m elliptic handle, a short bolster, and a
    0.15 m blade (2.2 mm spine tapering to the tip, 35 mm deep at the heel, its edge curving up
    to the tip) whose cutting edge is a 0.6 mm flat facing −z; blade plane x–z."""
    n_side = 5
    def blade_section(u: float) -> np.ndarray:
        spine = 0.006 - 0.008 * max(0.0, (u - 0.6) / 0.4) ** 2
        edge = -0.029 + 0.027 * u**2.2
        t = 0.0011 * (1.0 - 0.7 * u)
        e = KNIFE_EDGE_HALF_WIDTH * (1.0 - 0.5 * u)
        s = np.linspace(0.0, 1.0, n_side + 2)[1:-1]
        right = [(e + (t - e) * si, edge + (spine - edge) * si) for si in s]
        ring = [(e, edge), *right, (t, spine), (-t, spine), *[(-y, z) for y, z in right[::-1]], (-e, edge)]
        return np.asarray(ring)

    def handle_section(u: float, m: int) -> np.ndarray:
        hy, hz = 0.0065, 0.0105 - 0.0015 * u
        angle = np.radians(-90.0 + 360.0 * (np.arange(m) + 0.5) / m)
        c, s = np.cos(angle), np.sin(angle)
        return np.column_stack([hy * np.sign(c) * np.abs(c) ** 0.8, hz * np.sign(s) * np.abs(s) ** 0.8])

    m = len(blade_section(0.0))
    sections = []
    for u in np.linspace(0.0, 1.0, 7):
        yz = handle_section(u, m)
        sections.append(np.column_stack([np.full(m, 0.100 * u), yz]))
    x0, x1 = 0.104, 0.255
    for u in np.linspace(0.0, 1.0, 29)[:-1]:
        yz = blade_section(u)
        sections.append(np.column_stack([np.full(len(yz), x0 + (x1 - x0) * u), yz]))
    sections.append(np.array([[x1, 0.0, -0.002]]))
    return loft(sections)


def knife_features(mesh: trimesh.Trimesh) -> dict[str, np.ndarray]:
    """The cutting edge: the blade's bottom flat (faces beyond the bolster facing down)."""
    c, n = mesh.triangles_center, mesh.face_normals
    return {"edge": np.flatnonzero((c[:, 0] > 0.104) & (np.abs(c[:, 1]) <= KNIFE_EDGE_HALF_WIDTH + 1e-9)
                                   & (n[:, 2] < -0.7))}


def axe() -> mf.Manifold:
    """All-steel hatchet: 0.34 m elliptic handle; a wedge head 90 mm tall through the handle's
    far end, its 75 mm cutting edge (a 1 mm flat) facing −z, its poll on top; blade plane x–z."""
    handle = bar_x(0.0, 0.335, lambda u: 0.0060 + 0.0010 * (1 - u), lambda u: 0.0105 + 0.0015 * (1 - u),
                   n=14, stations=14)
    sections = []
    zs = np.linspace(0.022, -0.068, 12)
    for k, z in enumerate(zs):
        u = k / (len(zs) - 1)
        half_len = 0.020 + 0.018 * u**1.5
        half_t = max(0.0075 * (1.0 - u) ** 0.8, AXE_EDGE_HALF_WIDTH)
        xc = 0.335 - 0.004 * u
        xs = np.linspace(xc - half_len, xc + half_len, 9)
        ring = [(x, -half_t) for x in xs] + [(x, half_t) for x in xs[::-1]]
        sections.append(np.column_stack([[p[0] for p in ring], [p[1] for p in ring], np.full(len(ring), z)]))
    return solid_union(handle, loft(sections))


def axe_features(mesh: trimesh.Trimesh) -> dict[str, np.ndarray]:
    """The cutting edge: the head's bottom flat."""
    c, n = mesh.triangles_center, mesh.face_normals
    return {"edge": np.flatnonzero((c[:, 2] < -0.0679) & (n[:, 2] < -0.99))}


def frying_pan() -> mf.Manifold:
    """Aluminium frying pan: 0.24 m across the rim, 45 mm deep, 3.5 mm wall, 0.18 m handle; the
    outside of the flat bottom faces −z."""
    r_rim, r_bot, depth, wall = 0.120, 0.100, 0.045, 0.0035
    profile = [(0.0, -depth), (r_bot, -depth), (r_rim, 0.0), (r_rim - wall, 0.0),
               (r_bot - wall * 0.9, -depth + wall), (0.0, -depth + wall)]
    pan = revolved_z(profile, 40).translate((0.180 + r_rim - 0.004, 0.0, 0.0))
    handle = bar_x(0.0, 0.182, 0.0085, lambda u: 0.0075 - 0.0025 * u, n=12, stations=9, power=3.0,
                   z_centre=lambda u: -0.004 + 0.002 * u)
    return solid_union(pan, handle)


def wrench() -> mf.Manifold:
    """Steel combination wrench, 0.20 m: a flat 5 mm shank with an open-end head (19 mm jaw) at
    the far end and a box-end ring at the grip end; flat in the x–y plane, thickness along z."""
    shank = mf.CrossSection.square((0.150, 0.016), center=True).translate((0.100, 0.0))
    head = mf.CrossSection.circle(0.020, 28).translate((0.178, 0.0))
    jaw = mf.CrossSection.square((0.040, 0.019), center=True).rotate(15.0).translate((0.195, 0.004))
    ring = mf.CrossSection.circle(0.016, 28).translate((0.016, 0.0))
    hole = mf.CrossSection.circle(0.0095, 12).translate((0.016, 0.0))
    outline = (shank + head + ring) - jaw - hole
    return mf.Manifold.extrude(outline, 0.006).translate((0.0, 0.0, -0.003)).refine_to_length(0.015)


def pliers() -> mf.Manifold:
    """Steel slip-joint pliers, closed, 0.18 m: two handles diverging towards the grip end, a
    pivot boss and tapered jaws at the far end; flat in the x–y plane."""
    handle_a = mf.CrossSection([np.array([[0.112, 0.0], [0.112, 0.010], [0.0, 0.034], [0.0, 0.020]])])
    handle_b = handle_a.mirror((0.0, 1.0))
    jaws = mf.CrossSection([np.array([[0.100, -0.011], [0.180, -0.003], [0.180, 0.003], [0.100, 0.011]])])
    boss = mf.CrossSection.circle(0.013, 24).translate((0.112, 0.0))
    plate = mf.Manifold.extrude(handle_a + handle_b + jaws + boss, 0.010).translate((0.0, 0.0, -0.005))
    return plate.refine_to_length(0.012)


def rock() -> mf.Manifold:
    """A fist-sized granite cobble: an ellipsoid (semi-axes 55, 40, 32 mm) with low-frequency
    random radial bumps (seeded)."""
    rng = np.random.default_rng(20220420)
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    dirs = rng.normal(size=(10, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    amps = rng.uniform(-0.08, 0.08, size=10)
    u = np.asarray(sphere.vertices)
    radial = 1.0 + np.sum(amps[None, :] * np.exp(-(1.0 - u @ dirs.T) * 3.0), axis=1)
    v = u * radial[:, None] * np.array([0.055, 0.040, 0.032])
    return manifold_from_mesh(v, np.asarray(sphere.faces))


def toy_duck() -> mf.Manifold:
    """A Psyduck-like plastic toy, 0.11 m tall: blobby body, big round head, flat beak towards
    +x, two stubby arms; stands on the table."""
    def ellipsoid(r, centre, segments=24):
        return mf.Manifold.sphere(1.0, segments).scale(r).translate(centre)

    body = ellipsoid((0.036, 0.032, 0.030), (0.0, 0.0, 0.030))
    head = ellipsoid((0.032, 0.032, 0.029), (0.004, 0.0, 0.078))
    beak = ellipsoid((0.020, 0.016, 0.006), (0.032, 0.0, 0.071), 16)
    arm_l = ellipsoid((0.010, 0.008, 0.016), (0.010, 0.030, 0.036), 12)
    arm_r = ellipsoid((0.010, 0.008, 0.016), (0.010, -0.030, 0.036), 12)
    return solid_union(body, head, beak, arm_l, arm_r)


def mallet() -> mf.Manifold:
    """Beech carpenter's mallet: 0.26 m round handle, a cylindrical head 70 mm across and 120 mm
    long (axis z), its striking faces along ±z; the person strikes with the −z face."""
    handle = bar_x(0.0, 0.275, lambda u: 0.0125 - 0.0015 * u, lambda u: 0.0135 - 0.0015 * u,
                   n=16, stations=10)
    zs = [-0.060, -0.040, -0.020, 0.0, 0.020, 0.040, 0.060]
    profile = [(0.0, zs[0]), *[(0.035, z) for z in zs], (0.0, zs[-1])]
    head = revolved_z(profile, 28).translate((0.290, 0.0, 0.0))
    return solid_union(handle, head)


def spatula() -> mf.Manifold:
    """Nylon kitchen spatula, 0.30 m: a flat 0.19 m handle and a 3 mm blade 95 × 75 mm bent
    15° down; the blade's underside faces −z."""
    handle = bar_x(0.0, 0.200, 0.0095, 0.0045, n=12, stations=10, power=3.0)
    outline = mf.CrossSection([np.array([[0.0, -0.009], [0.095, -0.037], [0.100, -0.030],
                                         [0.100, 0.030], [0.095, 0.037], [0.0, 0.009]])])
    blade = mf.Manifold.extrude(outline, 0.003, n_divisions=1).translate((0.0, 0.0, -0.0015))
    blade = blade.rotate((0.0, 15.0, 0.0)).translate((0.192, 0.0, 0.0))
    return solid_union(handle, blade).refine_to_length(0.020)


def screwdriver() -> mf.Manifold:
    """Flat-blade screwdriver, 0.21 m: a fluted 0.10 m plastic handle, a 6 mm shaft and a flat
    tip facing +x. Modelled in plastic: the handle carries most of the mass."""
    angle = np.radians(np.arange(48) * 7.5)
    r = 0.0145 + 0.0012 * np.cos(6 * angle)
    outline = mf.CrossSection([np.column_stack([r * np.cos(angle), r * np.sin(angle)])])
    grip = mf.Manifold.extrude(outline, 0.100, n_divisions=5).rotate((0.0, 90.0, 0.0))
    shaft = bar_x(0.095, 0.200, 0.003, 0.003, n=12, stations=6)
    tip = loft([np.array([[0.199, -0.003, -0.003], [0.199, 0.003, -0.003], [0.199, 0.003, 0.003],
                          [0.199, -0.003, 0.003]]),
                np.array([[0.210, -0.0035, -0.0006], [0.210, 0.0035, -0.0006], [0.210, 0.0035, 0.0006],
                          [0.210, -0.0035, 0.0006]])])
    return solid_union(grip, shaft, tip)


def screwdriver_features(mesh: trimesh.Trimesh) -> dict[str, np.ndarray]:
    """The blade tip: the flat end face at x = 0.21 m."""
    c, n = mesh.triangles_center, mesh.face_normals
    return {"tip": np.flatnonzero((c[:, 0] > 0.2099) & (n[:, 0] > 0.99))}


def mug() -> mf.Manifold:
    """Stoneware mug, 300 ml: 82 mm across, 95 mm tall, 5 mm wall, 7 mm bottom, a D-shaped
    handle towards +x; standing, opening up."""
    r, h, wall, bottom = 0.041, 0.095, 0.005, 0.007
    profile = [(0.0, 0.0), (r, 0.0), (r, 0.03), (r, 0.06), (r, h), (r - wall, h), (r - wall, 0.06),
               (r - wall, 0.03), (r - wall, bottom), (0.0, bottom)]
    cup = revolved_z(profile, 36)
    loop = mf.CrossSection.circle(0.030, 24) - mf.CrossSection.circle(0.021, 24)
    loop = loop.scale((0.9, 1.0))
    handle = mf.Manifold.extrude(loop, 0.012).translate((0.0, 0.0, -0.006)).rotate((90.0, 0.0, 0.0))
    handle = handle.translate((r + 0.004, 0.0, 0.050)) - mf.Manifold.cylinder(h, r - wall, r - wall, 36)
    return solid_union(cup, handle)


# the parts' labels (`toolphys.assets.part_names`): one spot per segmented part, build frame (m);
# directions: front +x, rear −x, left +y, right −y, top +z, bottom −z

_S = PartSpot
_X, _Y, _Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
_NX, _NY, _NZ = (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0)

_HAMMER_PARTS = (
    _S("butt", (0.0, 0.0, 0.0), _NX), _S("handle_end", (0.035, 0.0, 0.0)),
    _S("lower_handle", (0.107, 0.0, 0.0)), _S("handle", (0.178, 0.0, 0.0)), _S("neck", (0.245, 0.0, 0.0)),
    _S("head", (0.285, 0.013, 0.0)), _S("face", (0.285, 0.0, -0.045), _NZ), _S("head_top", (0.285, 0.0, 0.045), _Z),
)
_KNIFE_PARTS = (
    _S("butt", (0.0, 0.0, 0.0), _NX), _S("handle", (0.025, 0.0, 0.0)), _S("neck", (0.077, 0.0, 0.0)),
    _S("blade_right", (0.133, -0.001, -0.011), _NY), _S("blade_left", (0.133, 0.001, -0.011), _Y),
    _S("tip_right", (0.2, -0.0006, -0.006), _NY), _S("tip_left", (0.2, 0.0006, -0.006), _Y),
)
_AXE_PARTS = (
    _S("handle_end", (0.045, 0.0, 0.0)), _S("handle", (0.155, 0.0, 0.0)), _S("neck", (0.265, 0.0, 0.0)),
    _S("blade_right", (0.333, -0.0042, -0.025), _NY), _S("blade_left", (0.333, 0.0042, -0.025), _Y),
    _S("head_rear", (0.304, 0.0, -0.03), _NX), _S("head_front", (0.36, 0.0, -0.01), _X),
    _S("head_top", (0.335, 0.0, 0.022), _Z),
)
_FRYING_PAN_PARTS = (
    _S("handle", (0.09, 0.0, -0.003)), _S("bottom", (0.296, 0.0, -0.045), _NZ),
    _S("inside_bottom", (0.296, 0.0, -0.0415), _Z),
    _S("wall_right", (0.296, -0.110, -0.022), _NY), _S("wall_left", (0.296, 0.110, -0.022), _Y),
    _S("inside_right", (0.296, -0.106, -0.02), _Y), _S("inside_left", (0.296, 0.106, -0.02), _NY),
    _S("inside_front", (0.402, 0.0, -0.02), _NX),
)
_WRENCH_PARTS = (
    _S("ring_bottom", (0.004, 0.0, -0.003), _NZ), _S("ring_hole", (0.0255, 0.0, 0.0)),
    _S("shank_bottom", (0.09, 0.0, -0.003), _NZ), _S("shank_top", (0.09, 0.0, 0.003), _Z),
    _S("shank_right", (0.09, -0.008, 0.0), _NY),
    _S("head_bottom", (0.165, 0.0, -0.003), _NZ), _S("head_top", (0.165, 0.0, 0.003), _Z),
    _S("head_right", (0.178, -0.02, 0.0), _NY), _S("head_left", (0.176, 0.0199, 0.0), _Y),
    _S("jaw", (0.176, 0.0, 0.0), _X),
)
_PLIERS_PARTS = (
    _S("right_handle_bottom", (0.05, -0.017, -0.005), _NZ), _S("right_handle_top", (0.05, -0.017, 0.005), _Z),
    _S("left_handle_bottom", (0.05, 0.017, -0.005), _NZ), _S("left_handle_top", (0.05, 0.017, 0.005), _Z),
    _S("right_handle_end", (0.0, -0.027, 0.0), _NX), _S("left_handle_end", (0.0, 0.027, 0.0), _NX),
    _S("jaws", (0.15, 0.0, 0.005)),
)
_ROCK = (0.055, 0.040, 0.032)
_ROCK_PARTS = tuple(_on_ellipsoid(label, d, _ROCK) for label, d in (
    ("top", _Z), ("bottom", _NZ), ("front", _X), ("left", _Y), ("rear_bottom", (-1.0, 0.0, -1.0)),
    ("rear_right", (-1.0, -0.7, 0.3)), ("bottom_right", (0.0, -1.0, -1.0)), ("top_right", (0.0, -1.0, 1.0)),
))
_DUCK_BODY, _DUCK_HEAD = ((0.036, 0.032, 0.030), (0.0, 0.0, 0.030)), ((0.032, 0.032, 0.029), (0.004, 0.0, 0.078))
_TOY_DUCK_PARTS = (
    _on_ellipsoid("body_right", (-0.6, -0.8, 0.0), *_DUCK_BODY), _on_ellipsoid("body_left", (-0.6, 0.8, 0.0), *_DUCK_BODY),
    _on_ellipsoid("belly", _X, *_DUCK_BODY),
    _on_ellipsoid("head_right", (-0.1, -0.9, 0.4), *_DUCK_HEAD), _on_ellipsoid("head_left", (-0.1, 0.9, 0.4), *_DUCK_HEAD),
    _S("beak", (0.052, 0.0, 0.071)),
    _S("arm_left", (0.010, 0.038, 0.036), _Y), _S("arm_right", (0.010, -0.038, 0.036), _NY),
)
_MALLET_PARTS = (
    _S("handle", (0.065, 0.0, 0.0)), _S("neck", (0.2, 0.0, 0.0)),
    _S("head_right", (0.275, -0.03, 0.0), _NY), _S("head_left", (0.275, 0.03, 0.0), _Y),
    _S("head_front", (0.325, 0.0, 0.0), _X), _S("face", (0.29, 0.0, -0.06), _NZ), _S("top_face", (0.29, 0.0, 0.06), _Z),
)
_SPATULA_PARTS = (
    _S("handle_end", (0.029, 0.0, 0.0)), _S("handle", (0.1, 0.0, 0.0)), _S("neck", (0.17, 0.0, 0.0)),
    _S("blade_top", (0.245, 0.0, -0.0128), (0.26, 0.0, 0.97)),
    _S("blade_bottom", (0.225, 0.0, -0.0103), (-0.26, 0.0, -0.97)),
    _S("blade_tip", (0.285, 0.0, -0.0263), (-0.26, 0.0, -0.97)),
)
_SCREWDRIVER_PARTS = (
    _S("butt", (0.0, 0.0, 0.0), _NX), _S("handle_top", (0.05, 0.0, 0.0157), _Z),
    _S("handle_bottom", (0.05, 0.0, -0.0157), _NZ), _S("handle_front", (0.1, 0.0, 0.01), _X),
    _S("shaft", (0.15, 0.0, 0.0)), _S("blade", (0.205, 0.0, 0.0)),
)
_MUG_PARTS = (
    _S("wall_rear", (-0.041, 0.0, 0.05), _NX), _S("wall_front", (0.029, 0.029, 0.05), (1.0, 1.0, 0.0)),
    _S("inside_rear", (-0.036, 0.0, 0.05), _X), _S("inside_front", (0.036, 0.0, 0.05), _NX),
    _S("bottom", (0.0, 0.0, 0.0), _NZ), _S("inside_bottom", (0.0, 0.0, 0.007), _Z),
    _S("rim", (0.0, 0.0385, 0.095), _Z), _S("handle", (0.072, 0.0, 0.05)),
)


#: name -> (its `ToolShape`, the function building its solid in the build frame, m)
TOOL_SHAPES: dict[str, tuple[ToolShape, Callable[[], mf.Manifold]]] = {
    "hammer": (
        ToolShape(
            "hammer", "steel",
            "all-steel hammer, 0.33 m, flat striking face (normal −z) at the far end",
            grasp_point=(0.14, 0.0, -0.011), strike_point=(0.285, 0.0, -0.045), palm_side=(0.0, -1.0, 0.0),
            handle_end=0.26, part_spots=_HAMMER_PARTS),
        hammer,
    ),
    "knife": (
        ToolShape(
            "knife", "steel",
            "all-steel chef's knife, 0.26 m, cutting edge facing −z, blade plane normal ±y",
            grasp_point=(0.05, 0.0, -0.011), strike_point=(0.17, 0.0, -0.0245),
            blade=True, blade_normal=(0.0, 1.0, 0.0), features=knife_features, n_parts=10, min_edge=0.0,
            handle_end=0.10, part_spots=_KNIFE_PARTS),
        knife,
    ),
    "axe": (
        ToolShape("axe", "steel", "all-steel hatchet, 0.37 m, cutting edge facing −z, blade plane normal ±y",
                  grasp_point=(0.15, 0.0, -0.012), strike_point=(0.335, 0.0, -0.068),
                  blade=True, blade_normal=(0.0, 1.0, 0.0), features=axe_features, n_parts=10,
                  handle_end=0.29, part_spots=_AXE_PARTS),
        axe,
    ),
    "frying_pan": (
        ToolShape("frying_pan", "aluminium", "aluminium frying pan, 24 cm, bottom facing −z",
                  grasp_point=(0.09, 0.0, 0.0), strike_point=(0.30, 0.0, -0.045), part_spots=_FRYING_PAN_PARTS),
        frying_pan,
    ),
    "wrench": (
        ToolShape("wrench", "steel", "steel combination wrench, 0.20 m, flat in x–y",
                  grasp_point=(0.09, 0.0, -0.003), strike_point=(0.178, -0.020, 0.0), n_parts=10, part_spots=_WRENCH_PARTS),
        wrench,
    ),
    "pliers": (
        ToolShape("pliers", "steel", "steel slip-joint pliers (closed), 0.18 m, flat in x–y",
                  grasp_point=(0.05, 0.02, -0.005), strike_point=(0.112, 0.0, -0.005), part_spots=_PLIERS_PARTS),
        pliers,
    ),
    "rock": (
        ToolShape("rock", "stone", "granite cobble, 11 cm, principal axes, origin at the COM",
                  grasp_point=(0.0, 0.0, 0.05), strike_point=(0.0, 0.0, -0.05), origin="principal", part_spots=_ROCK_PARTS),
        rock,
    ),
    "toy_duck": (
        ToolShape("toy_duck", "plastic", "Psyduck-like plastic toy, 0.11 m tall, beak towards +x",
                  grasp_point=(0.0, 0.0, 0.12), strike_point=(0.0, 0.0, -0.05), origin="com", part_spots=_TOY_DUCK_PARTS),
        toy_duck,
    ),
    "mallet": (
        ToolShape("mallet", "wood", "beech mallet, 0.33 m, striking face (normal −z) at the far end",
                  grasp_point=(0.12, 0.0, -0.013), strike_point=(0.29, 0.0, -0.06), handle_end=0.25, part_spots=_MALLET_PARTS),
        mallet,
    ),
    "spatula": (
        ToolShape("spatula", "plastic", "nylon spatula, 0.30 m, blade underside facing −z",
                  grasp_point=(0.10, 0.0, -0.0045), strike_point=(0.245, 0.0, -0.017), part_spots=_SPATULA_PARTS),
        spatula,
    ),
    "screwdriver": (
        ToolShape("screwdriver", "plastic", "flat-blade screwdriver, 0.21 m, tip facing +x",
                  grasp_point=(0.05, 0.0, -0.015), strike_point=(0.21, 0.0, 0.0),
                  features=screwdriver_features, part_spots=_SCREWDRIVER_PARTS),
        screwdriver,
    ),
    "mug": (
        ToolShape("mug", "ceramic", "stoneware mug, 300 ml, handle towards +x, opening up",
                  grasp_point=(0.08, 0.0, 0.05), strike_point=(0.0, 0.0, -0.05), origin="com", part_spots=_MUG_PARTS),
        mug,
    ),
}

