"""Fill the variable registry after every step (issue 4, ``toolphys.sim.properties``).

:class:`PropertyObserver` is a simulation observer (``f(sim, row)``, see
`toolphys.sim.simulation.Simulation`): it adds one column per registry variable to the step's
row and the per-vertex fields ``von_mises`` (Pa) and ``contact_force`` (N) that recordings draw
(into ``sim.frame_fields``, stored with the frame). Run it before the `FractureObserver`, on the
step's converged state.

Action variables follow the tool's *functional part* (the part that strikes): with the affine
DOF ``q = (p, A)``, its centre is ``c = A c̄ + p`` and its velocity ``ċ = Ȧ c̄ + ṗ``; normals map
as ``n ∝ A⁻ᵀ n̄``; the angular velocity is the axial vector of the skew part of ``Ȧ A⁻¹``; the
acceleration is the backward difference of ``ċ`` over the step. ``action.orientation`` is the
angle between ``n`` and ``ċ`` (the paper's ``d_tool``); below 1 mm/s, where the velocity has no
direction, it is the tilt (the angle between ``n`` and −z).

What the strike delivers (issue 21 §1): ``action.effective_mass`` is the mass behind the
functional centre along its velocity (along −z below 1 mm/s), from the observer's ``strike_mass``
(`toolphys.sim.strike_inertia`: the tool and the hand for a person's strike; the arm's chain when
a robot holds the tool); ``action.momentum = m_eff |ċ|`` and ``action.kinetic_energy = ½ m_eff |ċ|²``.
``action.part_area`` is the area of the striking part's surface patch (``Part.area``) and, for
blades, ``action.edge_radius`` the radius of the edge the mesh presents: half the edge part's
thickness across the blade plane (a round edge of radius ``r`` spans ``2r``; the mesh's edge is a
flat strip of that width).

Simulation variables (the energies and the contact force come with the solver's row): the
contact area (the surface area, one third of each incident triangle, of the target vertices that
carry a force of a tool–target pair), the mean contact pressure ``|F| / A`` over it (0 without
contact), the tool–target pairs, the impulse |Σ F h| of the contact force, the von Mises stress (max and volume-weighted mean over the tets), the largest principal
Green strain. The ``contact_force`` field is the force of the tool–target pairs on each target
vertex; it sums to ``simulation.contact_force``.
"""

from __future__ import annotations

import numpy as np

from toolphys.kernels.stress_measures import tet_max_principal_strain, tet_von_mises
from toolphys.sim.normal_collisions import ContactSet
from toolphys.sim.strike_inertia import HAND_MASS, held_inertia, rigid_effective_mass

__all__ = ["PropertyObserver", "HeldStrikeMass", "tool_target_pairs", "vertex_areas", "edge_radius"]

_SPEED_FOR_DIRECTION = 1e-3  # m/s


def tool_target_pairs(cs: ContactSet, n_target: int) -> np.ndarray:
    """Mask of the pairs of ``cs`` with a target vertex (index < n_target) and a tool vertex."""
    verts = cs.verts
    valid = verts >= 0
    on_tool = (verts >= n_target) & valid
    on_target = (verts < n_target) & valid
    return on_tool.any(axis=1) & on_target.any(axis=1)


def vertex_areas(x: np.ndarray, surface: np.ndarray) -> np.ndarray:
    """Area (m²) attributed to each vertex: a third of each incident surface triangle."""
    p = x[surface]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    out = np.zeros(len(x))
    np.add.at(out, surface.reshape(-1), np.repeat(area / 3.0, 3))
    return out


def edge_radius(tool, part) -> float:
    """Radius (m) of the edge ``part`` of a blade ``tool`` presents: half the extent of its faces'
    vertices along the blade normal (module docstring)."""
    vertices = tool.mesh.vertices[np.unique(tool.mesh.faces[part.faces])]
    normal = np.asarray(tool.blade_normal, float) / np.linalg.norm(tool.blade_normal)
    across = vertices @ normal
    return 0.5 * float(across.max() - across.min())


def _rotation(A: np.ndarray) -> np.ndarray:
    """The rotation nearest to the affine map ``A`` (its polar factor)."""
    U, _, Vt = np.linalg.svd(A)
    return U @ Vt


class HeldStrikeMass:
    """The effective mass (kg) of a tool held by a hand, at its functional centre along a task-frame
    direction (`toolphys.sim.strike_inertia`: tool and hand one free rigid body).

    Parameters
    ----------
    tool : `toolphys.assets.types.Tool`.  grip_point : (3,) the hand's place, tool frame (m).
    functional_center : (3,) the struck point, tool frame (m).  hand_mass : kg.
    """

    def __init__(self, tool, grip_point, functional_center, hand_mass: float = HAND_MASS):
        self.mass, self.center, self.inertia = held_inertia(tool, grip_point, hand_mass)
        self.point = np.asarray(functional_center, float)

    def __call__(self, sim, direction: np.ndarray) -> float:
        R = _rotation(sim.q[3:].reshape(3, 3))
        return rigid_effective_mass(self.mass, self.center, self.inertia, self.point, R.T @ direction)


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    c = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


class PropertyObserver:
    """Adds the registry variables to every step's row.

    Parameters
    ----------
    functional_center, functional_normal : (3,) the functional part's centre (m) and outward
        unit normal in the tool frame.
    target_center : (3,) the target's centre in the task frame (m).
    blade_normal : (3,) the blade plane's normal in the tool frame, for blades; None otherwise.
    cut_normal : (3,) normal of the cut plane in the task frame (the carrot's axis, +x).
    strike_mass : ``f(sim, d) → kg``, the effective mass at the functional centre along the unit
        task-frame direction ``d`` (`HeldStrikeMass`, or the arm's); None: no effective mass,
        momentum or energy columns.
    part_area : area of the striking part (m²).  edge_radius : of a blade's edge (m), or None.
    """

    def __init__(self, functional_center, functional_normal, target_center, *, blade_normal=None,
                 cut_normal=(1.0, 0.0, 0.0), strike_mass=None, part_area: float | None = None,
                 edge_radius: float | None = None):
        self.c_bar = np.asarray(functional_center, dtype=float)
        self.n_bar = np.asarray(functional_normal, dtype=float)
        self.target_center = np.asarray(target_center, dtype=float)
        self.blade_normal = None if blade_normal is None else np.asarray(blade_normal, dtype=float)
        self.cut_normal = np.asarray(cut_normal, dtype=float)
        self.strike_mass = strike_mass
        self.part_area = part_area
        self.edge_radius = edge_radius
        self._previous_velocity = None
        self._impulse = np.zeros(3)

    def __call__(self, sim, row: dict) -> None:
        if sim.tool is not None:
            self._action(sim, row)
        self._simulation(sim, row)

    def _action(self, sim, row: dict) -> None:
        h = sim.settings.dt
        p, A = sim.q[:3], sim.q[3:].reshape(3, 3)
        p_dot, A_dot = sim.qdot[:3], sim.qdot[3:].reshape(3, 3)
        center = A @ self.c_bar + p
        velocity = A_dot @ self.c_bar + p_dot
        A_inv = np.linalg.inv(A)
        normal = A_inv.T @ self.n_bar
        normal /= np.linalg.norm(normal)
        W = A_dot @ A_inv
        omega = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
        previous = velocity if self._previous_velocity is None else self._previous_velocity
        acceleration = (velocity - previous) / h
        self._previous_velocity = velocity
        tilt = _angle(normal, np.array([0.0, 0.0, -1.0]))
        speed = float(np.linalg.norm(velocity))
        for name, vector in (("action.position", center - self.target_center), ("action.velocity", velocity),
                             ("action.acceleration", acceleration), ("action.angular_velocity", omega)):
            row[name] = float(np.linalg.norm(vector))
            for axis, value in zip("xyz", vector, strict=True):
                row[f"{name}.{axis}"] = float(value)
        row["action.orientation"] = _angle(normal, velocity) if speed > _SPEED_FOR_DIRECTION else tilt
        row["action.orientation.tilt"] = tilt
        if self.strike_mass is not None:
            direction = velocity / speed if speed > _SPEED_FOR_DIRECTION else np.array([0.0, 0.0, -1.0])
            mass = float(self.strike_mass(sim, direction))
            row["action.effective_mass"] = mass
            row["action.momentum"] = mass * speed
            row["action.kinetic_energy"] = 0.5 * mass * speed**2
        if self.part_area is not None:
            row["action.part_area"] = float(self.part_area)
        if self.edge_radius is not None:
            row["action.edge_radius"] = float(self.edge_radius)
        if self.blade_normal is not None:
            blade = A_inv.T @ self.blade_normal
            cos = abs(float(np.dot(blade, self.cut_normal)) / (np.linalg.norm(blade) * np.linalg.norm(self.cut_normal)))
            row["action.orientation.blade"] = float(np.arccos(np.clip(cos, 0.0, 1.0)))

    def _simulation(self, sim, row: dict) -> None:
        body = sim.target
        h = sim.settings.dt
        n = body.n_vertices
        force = np.zeros((n, 3))
        pairs = 0
        if sim.last_contact is not None and sim.tool is not None:
            X, cs = sim.last_contact
            mask = tool_target_pairs(cs, n)
            pairs = int(mask.sum())
            if pairs:
                force = cs.subset(mask, X).vertex_forces(X, sim.kappa)[:n] / (h * h)
        total = np.array([row[f"simulation.contact_force.{axis}"] for axis in "xyz"])
        self._impulse += total * h
        loaded = np.linalg.norm(force, axis=1) > 0.0
        area = float(vertex_areas(sim.x, body.surface)[loaded].sum()) if pairs else 0.0
        stress = tet_von_mises(sim.x, body.tets, body.Dm_inv, body.mu, body.lam)
        strain = tet_max_principal_strain(sim.x, body.tets, body.Dm_inv)
        row.update({
            "simulation.contact_area": area,
            "simulation.contact_pressure": float(np.linalg.norm(total)) / area if area > 0.0 else 0.0,
            "simulation.contact_pairs": pairs,
            "simulation.impulse": float(np.linalg.norm(self._impulse)),
            "simulation.stress": float(stress.max()),
            "simulation.stress.max": float(stress.max()),
            "simulation.stress.mean": float(np.dot(stress, body.volume) / body.volume.sum()),
            "simulation.strain": float(strain.max()),
        })
        vertex_stress = np.zeros(n)
        weight = np.zeros(n)
        np.add.at(vertex_stress, body.tets.reshape(-1), np.repeat(stress * body.volume, 4))
        np.add.at(weight, body.tets.reshape(-1), np.repeat(body.volume, 4))
        sim.frame_fields["von_mises"] = vertex_stress / np.maximum(weight, 1e-300)
        sim.frame_fields["contact_force"] = force
