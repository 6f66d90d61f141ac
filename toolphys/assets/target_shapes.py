"""The catalogue of shipped targets: their closed surfaces, resolutions and default materials.

`TARGET_SHAPES` maps each shipped target's name to its shape (``"walnut"`` or ``"carrot"``) and
the vertex counts wanted of its tet mesh and of its surface; `target_surface` designs the closed,
outward triangle surface of a shape at a resolution, and `DEFAULT_MATERIALS` gives the
uncalibrated material of each shape. `toolphys.assets.target_build.build_target` tet-meshes the
surface and writes ``data/targets/<name>/``. Lengths are in metres; the surfaces are
deterministic (the walnut's wrinkles take a fixed seed).

Walnut
    An ellipsoid 35.9 mm long (x) × 28.2 mm wide (y) × 28.2 mm high (z), the mean in-shell sizes
    of common walnuts, wrinkled by a seeded sum of plane waves on the unit sphere (wavelength
    ≈ 9 mm, relative amplitude 2.5 %) and a suture ridge (0.5 mm high) in the plane ``y = 0``
    along the long axis. ``walnut`` has the paper's 1229 vertices; ``walnut_coarse`` (~300) and
    ``walnut_fine`` (~5000) are the same walnut at other resolutions (same seed and shape).
Carrot
    A surface of revolution 200 mm long with a 25 mm widest diameter: a blunt elliptic crown at
    ``−x``, a concave taper to a rounded 2.5 mm-radius tip at ``+x`` (the build then tilts it
    about ``y`` so that it lies on the table along its lower side, as a real carrot does).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull

from toolphys.assets.types import Material
from toolphys.errors import AssetError

__all__ = [
    "TARGET_SHAPES",
    "DEFAULT_MATERIALS",
    "WALNUT_SIZE",
    "WALNUT_SEED",
    "CARROT_LENGTH",
    "CARROT_RADIUS",
    "CARROT_TIP_RADIUS",
    "target_surface",
    "fibonacci_sphere",
    "walnut_surface",
    "carrot_profile",
    "carrot_surface",
]

WALNUT_SIZE = np.array([35.9e-3, 28.2e-3, 28.2e-3])  # length x, width y, height z (m)
WALNUT_SEED = 2022
CARROT_LENGTH = 0.200  # m
CARROT_RADIUS = 0.0125  # widest radius (m)
CARROT_TIP_RADIUS = 0.0025  # m

#: name -> (shape, wanted vertex count, wanted surface vertex count)
TARGET_SHAPES = {
    "walnut_coarse": ("walnut", 300, 180),
    "walnut": ("walnut", 1229, 640),
    "walnut_fine": ("walnut", 5000, 2100),
    "carrot_coarse": ("carrot", 420, 330),
    "carrot": ("carrot", 1500, 1000),
}

WALNUT_MATERIAL = Material(E=1.0e7, nu=0.3, rho=700.0, fracture_stretch=1.08, name="walnut_shell")
WALNUT_MATERIAL_SOURCE = (
    "uncalibrated defaults: E = 1e7 Pa, the stiffness of the DESIGN.md benchmark (the walnut run "
    "of the original IPC code); density = a 10.5 g in-shell walnut over the volume of its "
    "35.9 x 28.2 x 28.2 mm ellipsoid (1.5e-5 m^3), shell and kernel meshed as one solid; "
    "nu = 0.3, a common value for lignified plant tissue; fracture_stretch = 1.08, a brittle "
    "shell failing at a few percent strain; the calibrate job rewrites E and fracture_stretch"
)
CARROT_MATERIAL = Material(E=5.0e6, nu=0.4, rho=1040.0, fracture_stretch=1.15, name="carrot")
CARROT_MATERIAL_SOURCE = (
    "uncalibrated defaults: E = 5e6 Pa, the order (several MPa) that compression tests of raw "
    "carrot tissue report; nu = 0.4 for turgid, nearly incompressible parenchyma; density = "
    "1040 kg/m^3 (raw carrot barely sinks in water); fracture_stretch = 1.15, tougher than the "
    "walnut shell; the calibrate job rewrites E and fracture_stretch"
)

#: shape -> (its uncalibrated material, the material file's ``source`` saying where it comes from)
DEFAULT_MATERIALS: dict[str, tuple[Material, str]] = {
    "walnut": (WALNUT_MATERIAL, WALNUT_MATERIAL_SOURCE),
    "carrot": (CARROT_MATERIAL, CARROT_MATERIAL_SOURCE),
}


def target_surface(shape: str, n_surface: int) -> tuple[np.ndarray, np.ndarray]:
    """Closed outward surface (vertices (n, 3) m, faces (k, 3) int32) of ``shape`` for a wanted
    count of ``n_surface`` vertices.

    The walnut is `walnut_surface` with ``WALNUT_SEED``: exactly ``n_surface`` vertices. The
    carrot is `carrot_surface` at edge length ``ℓ = √(A / (0.87 n))``, taking its area as
    ``A = 2π (0.75 R) L`` (``R`` the widest radius, ``L`` the length) and one vertex per
    ``(√3/2) ℓ² ≈ 0.87 ℓ²`` of area, as in a mesh of equilateral triangles of edge ℓ; the taper
    makes the true area smaller, so it has fewer vertices (250 for 330, 677 for 1000). Raises
    `AssetError` for an unknown shape.
    """
    if shape == "walnut":
        return walnut_surface(n_surface, WALNUT_SEED)
    if shape == "carrot":
        edge = np.sqrt(2.0 * np.pi * 0.75 * CARROT_RADIUS * CARROT_LENGTH / (0.87 * n_surface))
        return carrot_surface(edge)
    raise AssetError(f"no target shape named '{shape}'; valid: {sorted(DEFAULT_MATERIALS)}")


def fibonacci_sphere(n: int) -> np.ndarray:
    """(n, 3) nearly uniform unit vectors on the golden-angle spiral: for ``i = k + ½``,
    ``z = 1 − 2i/n``, ``φ = π (1 + √5) i``, ``(x, y) = √(1 − z²) (cos φ, sin φ)``."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    r = np.sqrt(1.0 - z * z)
    phi = np.pi * (1.0 + np.sqrt(5.0)) * i
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def walnut_surface(n_surface: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Closed outward surface of the wrinkled walnut with ``n_surface`` vertices (m).

    The vertices are `fibonacci_sphere` directions ``d``, triangulated by their convex hull.
    Radius along ``d``: ``r(d) = 1 + a Σ_k sin(k_k · d + φ_k) / √K + h exp(−(d_y / w)²)`` with
    ``K = 24`` seeded waves (directions uniform, ``|k_k|`` uniform in 8–12, phases uniform),
    ``a = 0.025``, ``h = 0.035``, ``w = 0.2``; then scaled per axis so that the bounding box is
    exactly ``WALNUT_SIZE``.
    """
    rng = np.random.default_rng(seed)
    d = fibonacci_sphere(n_surface)
    faces = ConvexHull(d).simplices.astype(np.int32)
    normals = np.cross(d[faces[:, 1]] - d[faces[:, 0]], d[faces[:, 2]] - d[faces[:, 0]])
    inward = np.einsum("ij,ij->i", normals, d[faces].mean(axis=1)) < 0.0
    faces[inward] = faces[inward][:, ::-1]
    n_waves = 24
    directions = rng.normal(size=(n_waves, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    wave_vectors = directions * rng.uniform(8.0, 12.0, size=(n_waves, 1))
    phases = rng.uniform(0.0, 2.0 * np.pi, size=n_waves)
    wrinkles = 0.025 * np.sin(d @ wave_vectors.T + phases).sum(axis=1) / np.sqrt(n_waves)
    suture = 0.035 * np.exp(-((d[:, 1] / 0.2) ** 2))
    p = d * (1.0 + wrinkles + suture)[:, None]
    extent = p.max(axis=0) - p.min(axis=0)
    return p * (WALNUT_SIZE / extent), faces


def carrot_profile(x: np.ndarray) -> np.ndarray:
    """Carrot radius (m) at ``x ∈ [0, L]`` (m; crown at 0, tip at L).

    Elliptic crown over the first 10 mm, then ``r_t + (R − r_t)(1 − u)^1.3`` along
    ``u = (x − x_c)/(L − x_c)``, closed by a quarter-ellipse over the last ``r_t``.
    """
    L, R, rt = CARROT_LENGTH, CARROT_RADIUS, CARROT_TIP_RADIUS
    xc = 0.010
    u = np.clip((x - xc) / (L - xc), 0.0, 1.0)
    r = rt + (R - rt) * (1.0 - u) ** 1.3
    crown = np.sqrt(np.clip(1.0 - ((xc - x) / xc) ** 2, 0.0, 1.0))
    tip = np.sqrt(np.clip(1.0 - ((x - (L - rt)) / rt) ** 2, 0.0, 1.0))
    return r * np.where(x < xc, crown, 1.0) * np.where(x > L - rt, tip, 1.0)


def _zip_rings(a: np.ndarray, angles_a: np.ndarray, b: np.ndarray, angles_b: np.ndarray) -> list:
    """Triangles joining ring ``a`` (smaller x) to ring ``b``, advancing by angle; outward for +x rings."""
    na, nb = len(a), len(b)
    i = j = 0
    tris = []
    while i < na or j < nb:
        next_a = angles_a[i + 1] if i < na else np.inf
        next_b = angles_b[j + 1] if j < nb else np.inf
        if next_a <= next_b:
            tris.append((a[i % na], a[(i + 1) % na], b[j % nb]))
            i += 1
        else:
            tris.append((a[i % na], b[(j + 1) % nb], b[j % nb]))
            j += 1
    return tris


def carrot_surface(edge: float) -> tuple[np.ndarray, np.ndarray]:
    """Closed outward carrot surface (axis along x from 0 to L) with edge length about ``edge`` (m).

    Rings at equal arc length of the profile curve (`carrot_profile`), each with
    ``max(6, round(2πr/edge))`` points, staggered by half a step from ring to ring, joined by
    angle-ordered strips; a pole at each end.
    """
    xs = np.linspace(0.0, CARROT_LENGTH, 20001)
    rs = carrot_profile(xs)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(xs), np.diff(rs)))])
    n_rings = max(3, int(round(arc[-1] / edge)) - 1)
    s = np.linspace(0.0, arc[-1], n_rings + 2)[1:-1]
    ring_x = np.interp(s, arc, xs)
    ring_r = np.interp(s, arc, rs)
    points = [np.array([0.0, 0.0, 0.0])]
    rings, ring_angles = [], []
    for k, (x, r) in enumerate(zip(ring_x, ring_r, strict=True)):
        n = max(6, int(round(2.0 * np.pi * r / edge)))
        theta = 2.0 * np.pi * (np.arange(n + 1) + 0.5 * (k % 2)) / n
        start = len(points)
        points.extend(np.column_stack([np.full(n, x), r * np.cos(theta[:n]), r * np.sin(theta[:n])]))
        rings.append(np.arange(start, start + n))
        ring_angles.append(theta)
    points.append(np.array([CARROT_LENGTH, 0.0, 0.0]))
    tip = len(points) - 1
    first, last = rings[0], rings[-1]
    tris = [(0, first[(m + 1) % len(first)], first[m]) for m in range(len(first))]
    for k in range(len(rings) - 1):
        tris += _zip_rings(rings[k], ring_angles[k], rings[k + 1], ring_angles[k + 1])
    tris += [(tip, last[m], last[(m + 1) % len(last)]) for m in range(len(last))]
    return np.array(points), np.array(tris, dtype=np.int32)
