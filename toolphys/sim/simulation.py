"""Time stepping: implicit Euler incremental potential minimised by projected Newton.

Each step from ``(xₙ, vₙ, qₙ, q̇ₙ)`` minimises over the target's vertex positions x and the
tool's affine DOF q (DESIGN §4; Li et al. 2020, eq. 2)::

    E(x, q) = ½‖x − x̃‖²_M + h²Ψ(x)                                  target: inertia, elasticity
            + ½‖q − q̃‖²_{M_A} + h² V_⊥(A) + G(q)                      tool: inertia, rigidity, grip
            + κ B(X) + D(X)                                           contact barrier, friction

with ``x̃ = xₙ + h vₙ + h² g``, ``q̃ = qₙ + h q̇ₙ + h² (g, 0)``, X the full vertex array (target
vertices then tool vertices ``A x̄ + p``), B the IPC barrier over every active pair (table plane,
tool–target, target self-contact), D the lagged friction potential, and G the grip's spring–
damper toward the prescribed pose at ``t_{n+1}`` or, in co-simulated execution, toward the anchor
of the arm holding the tool (`toolphys.sim.arm_drive`: the arm steps first, the step then pulls
the tool toward where the arm holds it at ``t_{n+1}``). Then ``v = (x − xₙ)/h``, ``q̇ = (q − qₙ)/h``.

Energies in the table are physical (J): ``κB/h²`` is the contact energy; forces are
``−κ∂B/∂x / h²`` (N).

κ follows IPC's adaptive rule (`toolphys.sim.barrier_stiffness`) with one change: the initial
estimate from the gradients is redone at the start of every step and κ is never decreased
(``κ = max(κ, κ_init)``), so that a fast tool arriving after the target settled on the table
meets a barrier scaled to its momentum rather than to the target's weight.

Columns of ``Trace.table`` (one row per frame, frame 0 the initial state): ``step``, ``time``
(s, the demonstration's clock), the registry's (`toolphys.sim.properties`)
``simulation.energy`` and ``simulation.energy.kinetic|elastic|contact`` (target kinetic,
elastic and κB/h², J), ``simulation.contact_force`` and ``simulation.contact_force.x|y|z``
(force of the tool on the target, N); solver diagnostics ``table_force_z`` (table on target,
N), ``active_pairs`` (all active contact pairs), ``min_distance`` (m, inf when no pair is within d̂), ``kappa`` (J/m⁴), ``newton_iterations``,
``newton_factorizations``, ``line_search_steps``, ``newton_residual`` (m/s), ``wall_time`` (s);
with a tool also ``tool_kinetic`` (J), ``tool_x|y|z`` (tool-frame origin, m) and
``tool_velocity_x|y|z`` (centre-of-mass velocity, m/s). Observers add columns: `simulate`'s
default ones fill every other registry variable (`PropertyObserver`) and fracture the target
(`FractureObserver`).
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from toolphys.errors import SimulationError
from toolphys.kernels.affine_body import affine_gradient, affine_vertex_positions
from toolphys.kernels.assembly import (
    csr_pattern,
    element_dofs,
    scatter_affine_triplets,
    scatter_element_values,
    scatter_values,
)
from toolphys.kernels.elasticity import elastic_energy, elastic_gradient, elastic_gradient_hessian
from toolphys.sim.barrier_stiffness import initial_barrier_stiffness, update_barrier_stiffness
from toolphys.sim.collision_mesh import CollisionMesh
from toolphys.sim.effect import Effect, effect_rule
from toolphys.sim.fracture_observer import FractureObserver
from toolphys.sim.newton import SPDSolver, minimize
from toolphys.sim.normal_collisions import BarrierContact
from toolphys.sim.property_observer import HeldStrikeMass, PropertyObserver, edge_radius
from toolphys.sim.scene import Scene, TargetBody, build_scene
from toolphys.sim.settings import SimSettings
from toolphys.sim.trace import Trace

__all__ = ["Simulation", "simulate"]

_TIMINGS = ("assembly", "solve", "ccd", "line_search")


class _StepPotential:
    """The incremental potential of one step as a `toolphys.sim.newton.NewtonProblem`."""

    def __init__(self, sim: Simulation, grip_target=None):
        self.sim = sim
        s = sim.settings
        h = s.dt
        self.h = h
        g = np.asarray(s.gravity)
        self.x_tilde = (sim.x + h * sim.v + h * h * g).ravel()
        self.x_prev_full = sim.full_positions(sim.x, sim.q)
        if sim.tool is not None:
            self.q_tilde = sim.q + h * sim.qdot
            if not s.grip_holds_weight:
                self.q_tilde[:3] += h * h * g
            if grip_target is not None:
                self.q_target, self.qdot_target = grip_target
            elif sim.scene.grip is not None:
                self.q_target = sim.scene.trajectory.q(sim.time + h)
                self.qdot_target = (self.q_target - sim.scene.trajectory.q(sim.time)) / h
            else:
                self.q_target = self.qdot_target = None
        self._cache_y = None
        self._cache = None
        self.friction = None
        self.min_distance = np.inf

    # -- pieces ------------------------------------------------------------------------------
    def split(self, y):
        n3 = self.sim.n_target_dof
        return y[:n3].reshape(-1, 3), (y[n3:] if self.sim.tool is not None else None)

    def seed(self, y, X, contact_set) -> None:
        """Use a contact set already built at the positions X of y."""
        self._cache_y = y
        self._cache = (X, contact_set)

    def contact_state(self, y):
        """``(X, contact set)`` at y, cached for the last y seen."""
        if self._cache_y is not y:
            x, q = self.split(y)
            X = self.sim.full_positions(x, q)
            self._cache = (X, self.sim.contact.build(X))
            self._cache_y = y
        return self._cache

    def energy_without_barrier(self, y) -> float:
        sim, h = self.sim, self.h
        body = sim.target
        x, q = self.split(y)
        dx = y[: sim.n_target_dof] - self.x_tilde
        e = 0.5 * float(dx @ (sim.mass_dof * dx))
        e += h * h * elastic_energy(x, body.tets, body.Dm_inv, body.volume, body.mu, body.lam)
        if q is not None:
            e += self._tool_terms(q, energy_only=True)
        return e

    def _tool_terms(self, q, energy_only=False):
        sim, h = self.sim, self.h
        tool = sim.tool
        dq = q - self.q_tilde
        M = tool.mass_matrix
        e_orth, g_orth, H_orth = tool.orthogonality(q)
        e = 0.5 * float(dq @ M @ dq) + h * h * e_orth
        g = M @ dq + h * h * g_orth
        H = M + h * h * H_orth
        if sim.scene.grip is not None:
            eg, gg, Hg = sim.scene.grip.incremental(q, self.q_target, self.qdot_target, sim.q, h)
            e, g, H = e + eg, g + gg, H + Hg
        return e if energy_only else (e, g, H)

    def _to_dof(self, vertex_gradient):
        """Full-vertex gradient (3N,) → DOF gradient (target DOF, then the tool's 12)."""
        sim = self.sim
        n3 = sim.n_target_dof
        if sim.tool is None:
            return vertex_gradient[:n3]
        g = np.empty(n3 + 12)
        g[:n3] = vertex_gradient[:n3]
        g[n3:] = affine_gradient(vertex_gradient[n3:].reshape(-1, 3), sim.tool.rest)
        return g

    # -- NewtonProblem -----------------------------------------------------------------------
    def energy(self, y) -> float:
        X, cs = self.contact_state(y)
        e = self.energy_without_barrier(y) + self.sim.kappa * cs.energy(X)
        if self.friction is not None:
            e += self.friction.energy(X)
        return e

    def gradient_without_barrier(self, y, hessian=True):
        """Gradient (and fixed-pattern CSR data of the Hessian) of everything but contact and
        friction; the data array is returned for the contact terms to be added in place."""
        sim, h = self.sim, self.h
        body = sim.target
        x, q = self.split(y)
        n3 = sim.n_target_dof
        g = np.empty(sim.n_dof)
        data = None
        if hessian:
            g_el, H_el = elastic_gradient_hessian(x, body.tets, body.Dm_inv, body.volume, body.mu, body.lam, True)
            data = np.zeros(sim.pattern["nnz"])
            H_el *= h * h
            scatter_element_values(data, sim.pattern["elastic"], H_el)
            scatter_values(data, sim.pattern["diagonal"], sim.mass_dof)
        else:
            g_el = elastic_gradient(x, body.tets, body.Dm_inv, body.volume, body.mu, body.lam)
        g[:n3] = sim.mass_dof * (y[:n3] - self.x_tilde) + h * h * g_el
        if q is not None:
            _, gq, Hq = self._tool_terms(q)
            g[n3:] = gq
            if hessian:
                scatter_values(data, sim.pattern["tool"], Hq.ravel())
        return g, data

    def gradient(self, y):
        g, _ = self.gradient_without_barrier(y, hessian=False)
        X, cs = self.contact_state(y)
        if cs.num_pairs:
            g += self.sim.kappa * self._to_dof(cs.gradient(X))
        if self.friction is not None and self.friction.num_pairs:
            g += self._to_dof(self.friction.gradient(X))
        return g

    def gradient_hessian(self, y):
        sim = self.sim
        pattern = sim.pattern
        g, data = self.gradient_without_barrier(y)
        X, cs = self.contact_state(y)
        terms = []
        if cs.num_pairs:
            g += sim.kappa * self._to_dof(cs.gradient(X))
            terms.append((cs.hessian(X), sim.kappa))
        if self.friction is not None and self.friction.num_pairs:
            g += self._to_dof(self.friction.gradient(X))
            terms.append((self.friction.hessian(X), 1.0))
        n3 = sim.n_target_dof
        n_body = 3 * sim.tool.n_vertices if sim.tool is not None else 0
        rest = sim.tool.rest if sim.tool is not None else np.zeros((0, 3))
        missed = []
        for (r, c, v), scale in terms:
            missed.append(
                scatter_affine_triplets(
                    data, pattern["indptr"], pattern["indices"], np.asarray(r, dtype=np.int64),
                    np.asarray(c, dtype=np.int64), np.asarray(v, dtype=np.float64), scale, n3, n3 + n_body, rest, n3,
                )
            )
        extra = [m for m in missed if m[0].size]
        if extra:
            r, c, v = (np.concatenate([m[i] for m in extra]) for i in range(3))
            data = sim.grow_pattern(r, c, data)
            pattern = sim.pattern
            np.add.at(data, pattern["slot_of"](r, c), v)
        H = sp.csr_matrix((data, pattern["indices"], pattern["indptr"]), shape=(sim.n_dof, sim.n_dof))
        return g, H

    def max_step(self, y, dy) -> float:
        x0, q0 = self.split(y)
        x1, q1 = self.split(y + dy)
        return self.sim.contact.collision_free_stepsize(
            self.sim.full_positions(x0, q0), self.sim.full_positions(x1, q1)
        )

    def displacement_norm(self, dy) -> float:
        dx, dq = self.split(dy)
        norm = float(np.abs(dx).max(initial=0.0))
        if dq is not None:
            norm = max(norm, float(np.abs(affine_vertex_positions(dq, self.sim.tool.rest)).max()))
        return norm

    def accept(self, y) -> bool:
        """After an accepted iterate: IPC's κ update. Returns whether κ (so E) changed."""
        sim = self.sim
        _, cs = self.contact_state(y)
        d = cs.min_distance
        changed = False
        if sim.adaptive_kappa:
            kappa = update_barrier_stiffness(self.min_distance, d, sim.kappa_max, sim.kappa, sim.bbox_diagonal)
            changed = kappa != sim.kappa
            sim.kappa = kappa
        self.min_distance = d
        return changed


class Simulation:
    """A running simulation of a `Scene`: state, contact, κ, the trace.

    Attributes
    ----------
    scene, settings, target (`TargetBody`, swapped whole by `set_target`), tool (`AffineTool`
    or None), time (s), step_index, x, v (target positions m, velocities m/s), q, qdot (tool),
    kappa (J/m⁴), trace (`Trace`), observers (callables ``f(sim, row)`` run on the initial
    frame and after each step; they may add entries to the row, record events, put per-vertex
    arrays into ``frame_fields`` (stored with the frame), or change the target with
    `set_target`), last_contact (``(X, ContactSet)`` of the last accepted state, None right
    after a topology change).
    """

    def __init__(self, scene: Scene, observers=()):
        self.scene = scene
        self.settings: SimSettings = scene.settings
        self.tool = scene.tool
        self.solver = SPDSolver(self.settings.linear_solver)
        self.time = float(scene.t0)
        self.step_index = 0
        self.q = None if self.tool is None else scene.q0.copy()
        self.qdot = None if self.tool is None else scene.qdot0.copy()
        self.observers = list(observers)
        self.adaptive_kappa = self.settings.barrier_stiffness == "adaptive"
        self.kappa = None if self.adaptive_kappa else float(self.settings.barrier_stiffness)
        self.kappa_max = self.kappa
        self.timings = dict.fromkeys(_TIMINGS, 0.0)
        tool_rest = None if self.tool is None else self.tool.rest
        tool_faces = None if self.tool is None else self.tool.faces
        self.trace = Trace(
            {**scene.meta, "settings": self.settings.to_dict(), "material": vars(scene.target.material).copy()},
            tool_rest,
            tool_faces,
        )
        self.set_target(scene.target, scene.x0, scene.v0)
        self.arm_columns = {} if scene.arm is None else scene.arm.columns(self, np.zeros(3), np.zeros(3))
        self._check_start()
        self._observe_and_record(self._row(0, 0, 0.0, np.inf, 0.0))

    # -- topology ----------------------------------------------------------------------------
    def set_target(self, body: TargetBody, x: np.ndarray, v: np.ndarray) -> None:
        """Install a target topology with its state: rebuilds masses, the collision mesh, the
        contact, the sparsity pattern and registers the topology in the trace."""
        n = body.n_vertices
        x = np.ascontiguousarray(x, dtype=np.float64)
        v = np.ascontiguousarray(v, dtype=np.float64)
        if x.shape != (n, 3) or v.shape != (n, 3):
            raise SimulationError(f"set_target: x and v must be ({n}, 3), got {x.shape} and {v.shape}")
        self.target, self.x, self.v = body, x, v
        self.n_target_dof = 3 * n
        self.n_dof = self.n_target_dof + (12 if self.tool is not None else 0)
        self.mass_dof = np.repeat(body.mass, 3)
        self.collision_mesh, self.contact = self.contact_for(body)
        self.pattern = self._pattern()
        self._factor = None
        self._factor_key = None
        self.last_contact = None
        self.topology = self.trace.add_topology(body.tets, body.surface)

    def contact_for(self, body: TargetBody) -> tuple[CollisionMesh, BarrierContact]:
        """The collision mesh and contact of ``body`` with this simulation's tool and table."""
        n = body.n_vertices
        table = self.settings.table
        bodies = [(0, n, body.surface, True, table)]
        rest = [body.rest]
        if self.tool is not None:
            bodies.append((n, self.tool.n_vertices, self.tool.faces, False, table))
            rest.append(self.tool.rest)
        mesh = CollisionMesh.from_bodies(bodies, plane_z=0.0, rest_positions=np.concatenate(rest))
        return mesh, BarrierContact(mesh, self.settings.dhat)

    def _pattern(self) -> dict:
        dofs = element_dofs(self.target.tets, 0)
        rows = [np.repeat(dofs, 12, axis=1).ravel(), np.arange(self.n_target_dof)]
        cols = [np.tile(dofs, (1, 12)).ravel(), np.arange(self.n_target_dof)]
        if self.tool is not None:
            block = self.n_target_dof + np.arange(12)
            rows.append(np.repeat(block, 12))
            cols.append(np.tile(block, 12))
            # target–tool coupling (contact): every surface DOF, so that contact triplets always
            # find a slot and the pattern stays fixed while contacts change (interior DOFs, which
            # no contact reaches, stay out: they doubled the factorisation's cost); a pair that
            # still misses a slot grows the pattern (`grow_pattern`)
            surface = np.unique(self.target.surface)
            target = (3 * surface[:, None] + np.arange(3)).ravel()
            rows += [np.repeat(target, 12), np.tile(block, target.size)]
            cols += [np.tile(block, target.size), np.repeat(target, 12)]
        sizes = np.cumsum([0] + [r.size for r in rows[:3]])
        indptr, indices, slot = csr_pattern(np.concatenate(rows), np.concatenate(cols), self.n_dof)
        return self._pattern_dict(
            indptr,
            indices,
            slot[sizes[0] : sizes[1]],
            slot[sizes[1] : sizes[2]],
            slot[sizes[2] : sizes[3]] if self.tool is not None else None,
        )

    def grow_pattern(self, rows, cols, data) -> np.ndarray:
        """Add entries (contact between vertices that share no tet) to the sparsity pattern, for
        the rest of this topology, so that the factorisation's symbolic analysis stays valid;
        returns ``data`` moved to the new pattern."""
        p = self.pattern
        n = self.n_dof
        old_rows = np.repeat(np.arange(n, dtype=np.int64), np.diff(p["indptr"]))
        old_keys = old_rows * n + p["indices"]
        keys = np.union1d(old_keys, np.asarray(rows, dtype=np.int64) * n + np.asarray(cols, dtype=np.int64))
        remap = np.searchsorted(keys, old_keys)
        urows = keys // n
        indptr = np.zeros(n + 1, dtype=np.int32)
        np.cumsum(np.bincount(urows, minlength=n), out=indptr[1:])
        self.pattern = self._pattern_dict(indptr, (keys - urows * n).astype(np.int32),
                                          *(None if p[k] is None else remap[p[k]] for k in ("elastic", "diagonal", "tool")))
        moved = np.zeros(keys.size)
        moved[remap] = data
        return moved

    def _pattern_dict(self, indptr, indices, elastic, diagonal, tool) -> dict:
        n = self.n_dof

        def slot_of(rows, cols):
            keys = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr)) * n + indices
            return np.searchsorted(keys, np.asarray(rows, dtype=np.int64) * n + np.asarray(cols, dtype=np.int64))

        return {"indptr": indptr, "indices": indices, "nnz": indices.size, "elastic": elastic,
                "diagonal": diagonal, "tool": tool, "slot_of": slot_of}

    # -- state -------------------------------------------------------------------------------
    def full_positions(self, x, q) -> np.ndarray:
        """The collision vertex array: target vertices, then tool vertices ``A x̄ + p`` (m)."""
        if self.tool is None:
            return np.ascontiguousarray(x)
        return np.concatenate([x, affine_vertex_positions(q, self.tool.rest)])

    @property
    def bbox_diagonal(self) -> float:
        X = self.full_positions(self.x, self.q)
        return float(np.linalg.norm(X.max(axis=0) - X.min(axis=0)))

    def _check_start(self) -> None:
        X = self.full_positions(self.x, self.q)
        if self.tool is not None and self.settings.table:
            zmin = float(X[self.target.n_vertices :, 2].min())
            if zmin <= 0.0:
                raise SimulationError(
                    f"tool '{self.tool.name}' reaches below the table at the start (min z = {zmin:.6g} m); "
                    "the start pose must be above z = 0"
                )
        if self.contact.has_intersections(X):
            alone = CollisionMesh.from_bodies([(0, self.target.n_vertices, self.target.surface, True, False)])
            if BarrierContact(alone, self.settings.dhat).has_intersections(self.x):
                raise SimulationError(f"target '{self.target.name}' intersects itself at the start")
            raise SimulationError(
                f"tool '{self.tool.name}' and target '{self.target.name}' intersect at the start "
                f"(t = {self.time:.4f} s); start earlier (lead_time) or move the tool"
            )
        d = self.contact.minimum_distance(X)
        if not d > 0.0:
            raise SimulationError("tool and target touch at the start (distance 0); a barrier cannot start there")

    # -- κ -----------------------------------------------------------------------------------
    def _init_kappa(self, potential: _StepPotential, y) -> None:
        """IPC's initial κ from the gradients at the start of the step; never decreases."""
        X, cs = potential.contact_state(y)
        g_energy, _ = potential.gradient_without_barrier(y, hessian=False)
        g_barrier = potential._to_dof(cs.gradient(X)) if cs.num_pairs else np.zeros_like(g_energy)
        kappa, kappa_max = initial_barrier_stiffness(
            self.bbox_diagonal,
            self.settings.dhat,
            float(self.target.mass.mean()),
            g_energy,
            g_barrier,
            min_scale=self.settings.kappa_min_scale,
        )
        self.kappa_max = kappa_max if self.kappa_max is None else max(self.kappa_max, kappa_max)
        self.kappa = kappa if self.kappa is None else max(self.kappa, kappa)

    # -- stepping ----------------------------------------------------------------------------
    def _y(self) -> np.ndarray:
        if self.tool is None:
            return self.x.ravel().copy()
        return np.concatenate([self.x.ravel(), self.q])

    def step(self) -> dict:
        """Advance one time step; returns the table row of the new frame."""
        s = self.settings
        h = s.dt
        wall = time.perf_counter()
        self._check_finite("at the start of the step")
        arm = self.scene.arm
        grip_target = arm.advance(self) if arm is not None else None
        potential = _StepPotential(self, grip_target)
        y0 = self._y()
        if self.last_contact is not None and np.array_equal(self.last_contact[0], potential.x_prev_full):
            potential.seed(y0, *self.last_contact)  # the previous step ended exactly here
        if self.adaptive_kappa:
            self._init_kappa(potential, y0)
        X0, cs0 = potential.contact_state(y0)
        potential.min_distance = cs0.min_distance
        if s.friction > 0.0 and cs0.num_pairs:
            potential.friction = cs0.friction(X0, self.kappa, s.friction, s.friction_eps_v * h)
        result = minimize(
            potential,
            y0,
            dt=h,
            tolerance=s.newton_tolerance,
            max_iterations=s.newton_max_iterations,
            max_halvings=s.line_search_max_halvings,
            armijo=s.armijo,
            solver=self.solver,
            factor=self._factor if self._factor_key == (self.kappa, cs0.num_pairs) else None,
        )
        self._factor = result.factor
        for key in _TIMINGS:
            self.timings[key] += result.timings[key]
        if not result.converged:
            raise SimulationError(
                f"Newton did not converge in {s.newton_max_iterations} iterations "
                f"(‖Δx‖∞/h = {result.residual:.3e} m/s, tolerance {s.newton_tolerance} m/s)"
            )
        x_new, q_new = potential.split(result.y)
        x_new = x_new.copy()
        self.v = (x_new - self.x) / h
        self.x = x_new
        if self.tool is not None:
            self.qdot = (q_new - self.q) / h
            self.q = q_new.copy()
        self.time += h
        self.step_index += 1
        self._check_finite("after the step")
        if arm is not None:
            self.arm_columns = arm.after_step(self, *grip_target)
        X, cs = potential.contact_state(result.y)
        self.last_contact = (X, cs)
        row = self._row(result.iterations, result.line_search_steps, time.perf_counter() - wall, cs.min_distance,
                        result.residual, X, cs)
        row["newton_factorizations"] = int(result.factorizations)
        # the next step may start from this factorisation if κ and the active set size stay
        self._factor_key = (self.kappa, cs.num_pairs)
        self._observe_and_record(row)
        return row

    def _check_finite(self, when: str) -> None:
        state = (("target positions", self.x), ("target velocities", self.v), ("tool DOF", self.q),
                 ("tool DOF rates", self.qdot))
        for name, value in state:
            if value is not None and not np.all(np.isfinite(value)):
                bad = np.flatnonzero(~np.isfinite(np.asarray(value).reshape(len(value), -1)).all(axis=1))
                raise SimulationError(f"{name} are not finite {when} (first bad index {bad[0]}, {bad.size} in all)")

    def _row(self, iterations, line_steps, wall, min_distance, residual, X=None, cs=None) -> dict:
        h = self.settings.dt
        body = self.target
        kinetic = 0.5 * float(np.sum(body.mass[:, None] * self.v * self.v))
        elastic = elastic_energy(self.x, body.tets, body.Dm_inv, body.volume, body.mu, body.lam)
        row = {
            "step": self.step_index,
            "time": self.time,
            "simulation.energy": kinetic + elastic,
            "simulation.energy.kinetic": kinetic,
            "simulation.energy.elastic": elastic,
            "simulation.energy.contact": 0.0,
            "simulation.contact_force": 0.0,
            "simulation.contact_force.x": 0.0,
            "simulation.contact_force.y": 0.0,
            "simulation.contact_force.z": 0.0,
            "table_force_z": 0.0,
            "active_pairs": 0,
            "min_distance": float(min_distance),
            "kappa": float(self.kappa) if self.kappa is not None else 0.0,
            "newton_iterations": int(iterations),
            "newton_factorizations": 0,
            "line_search_steps": int(line_steps),
            "newton_residual": float(residual),
            "wall_time": float(wall),
        }
        if self.tool is not None:
            row["tool_kinetic"] = self.tool.kinetic_energy(self.qdot)
            for axis, value in zip("xyz", self.q[:3], strict=True):
                row[f"tool_{axis}"] = float(value)
            for axis, value in zip("xyz", self.tool.center_velocity(self.qdot), strict=True):
                row[f"tool_velocity_{axis}"] = float(value)
            row.update(self.arm_columns)
        if cs is not None and cs.num_pairs:
            n = body.n_vertices
            forces = cs.vertex_forces(X, self.kappa) / (h * h)
            on_target = -(forces[n:].sum(axis=0) - self._plane_force_on_tool(X, cs))
            table = forces[:n].sum(axis=0) - on_target
            contact = self.kappa * cs.energy(X) / (h * h)
            row.update({
                "simulation.energy": kinetic + elastic + contact,
                "simulation.energy.contact": contact,
                "simulation.contact_force": float(np.linalg.norm(on_target)),
                "simulation.contact_force.x": float(on_target[0]),
                "simulation.contact_force.y": float(on_target[1]),
                "simulation.contact_force.z": float(on_target[2]),
                "table_force_z": float(table[2]),
                "active_pairs": int(cs.num_pairs),
            })
        return row

    def _plane_force_on_tool(self, X, cs) -> np.ndarray:
        """Force of the table on the tool (N): the tool vertices' share of the point–table pairs'
        forces ``−κ ∂B_PV/∂X / h²`` (zero without a tool or table)."""
        h = self.settings.dt
        table = cs.subset(cs.plane_vertex_pairs, X)
        return (table.vertex_forces(X, self.kappa) / (h * h))[self.target.n_vertices :].sum(axis=0)

    def _observe_and_record(self, row: dict) -> None:
        self.frame_fields = {}
        for observer in self.observers:
            observer(self, row)
        self.trace.append(row, self.x, self.topology, self.q, fields=self.frame_fields)

    def run(self, steps: int | None = None, *, progress: bool = False, out=None) -> Trace:
        """Run ``steps`` steps (default: the settings'); returns the trace.

        A failing step raises `SimulationError` naming the step and time, whose ``trace`` is the
        trace so far (also saved to ``out`` when given).
        """
        from tqdm import tqdm

        steps = self.settings.steps if steps is None else int(steps)
        bar = tqdm(total=steps, disable=not progress, desc="simulate", unit="step")
        try:
            for _ in range(steps):
                try:
                    self.step()
                except SimulationError as exc:
                    error = type(exc)(f"step {self.step_index + 1} (t = {self.time + self.settings.dt:.4f} s): {exc}",
                                            trace=self.trace)
                    if out is not None:
                        self.trace.meta["error"] = str(error)
                        self.trace.save(out)
                    raise error from exc
                bar.update(1)
                bar.set_postfix(newton=self.trace.rows[-1]["newton_iterations"], refresh=False)
        finally:
            bar.close()
        self.trace.meta["timings"] = dict(self.timings)
        if out is not None:
            self.trace.save(out)
        return self.trace


def default_observers(scene: Scene, tool, demo, *, properties: bool = True) -> list:
    """The observers `simulate` runs: the registry's `PropertyObserver` (following the
    demonstration's functional part, else the part a person strikes with; the mass behind it the
    arm's when the scene has one, else the tool's and the hand's at the demonstration's affordance
    part or the person's grasp) and, when the scene's
    settings say so, the `FractureObserver` after it."""
    observers = []
    if properties:
        part = tool.part(demo.functional_part or tool.human_strike or tool.parts[0].name)
        if scene.arm is not None:
            strike_mass = scene.arm.strike_mass
        else:
            grip = tool.part(demo.affordance_part or tool.human_grasp or tool.parts[0].name)
            strike_mass = HeldStrikeMass(tool, grip.center, part.center)
        observers.append(PropertyObserver(part.center, part.normal, scene.target.rest.mean(axis=0),
                                          blade_normal=tool.blade_normal if tool.blade else None,
                                          strike_mass=strike_mass, part_area=part.area,
                                          edge_radius=edge_radius(tool, part) if tool.blade and part.name == "edge" else None))
    if scene.settings.fracture:
        observers.append(FractureObserver(scene.settings.fracture_separation, scene.settings.fracture_opening))
    return observers


def simulate(
    task,
    demo,
    *,
    steps: int | None = None,
    dt: float | None = None,
    material=None,
    seed: int = 0,
    progress: bool = True,
    out=None,
    observers=(),
    properties: bool = True,
    fracture: bool | None = None,
    target: str | None = None,
    arm=None,
    placement: dict | None = None,
) -> Trace:
    """Simulate one trial of a task: the demonstration's tool strikes the task's target.

    Parameters
    ----------
    task : a task name (`toolphys.assets.list_tasks`), a TOML path or a loaded ``Task``.
    demo : a `Demonstration`, a demonstration name or file (`toolphys.load_demo`).
    steps, dt : override the task's number of steps and time step (s).
    material : override of the target's material (a ``Material`` or a dict of its fields);
        default: the task's ``[material]`` if any (for the task's own target), else the
        target's own.
    seed : recorded in the trace's metadata (the simulator itself makes no random choice).
    progress : show a progress bar.  out : folder to save the trace in (also on failure).
    observers : extra callables ``f(sim, row)`` run after the default ones (see `Simulation`).
    properties : fill every registry variable each step (`PropertyObserver`).
    fracture : apply the fracture rule (`FractureObserver`); default: the task's
        ``[sim] fracture`` setting.
    target : another target than the task's (e.g. ``"walnut_coarse"``), with its own material
        (``data/targets/<name>/material.toml``) unless ``material`` is given: the task's
        ``[material]`` is calibrated for the task's own target mesh.
    placement : ``{"scale": s, "offset": (Δx, Δy) m, "yaw": rad}``: the target resized, moved
        and turned on the table (`toolphys.assets.targets.placed_target`), or None.
    arm : a `toolphys.sim.arm_drive.ArmSetup`: the robot co-simulated, holding the tool by its
        grasp spring (which replaces the task's grip; the tool's weight hangs on it), from the
        pose where the arm holds the tool at the start; None: the grip follows the demonstration.

    Returns
    -------
    Trace, whose ``effect`` is the trial's `Effect`: the final fragments' volume fractions, the
    share of interior faces broken and the status by the task's rule (`toolphys.sim.effect`).
    A failing step raises `SimulationError` whose ``trace`` (judged the same way) ends at the
    last completed step.
    """
    from toolphys.assets import load_demo, load_target, load_tool
    from toolphys.assets.targets import placed_target
    from toolphys.assets.task import Task, load_task
    from toolphys.assets.types import Demonstration

    task = (task if isinstance(task, Task) else load_task(task)).on_target(target)
    settings = SimSettings.from_dict(task.sim, source=f"{task.path} [sim]")
    changes = {k: v for k, v in (("steps", steps), ("dt", dt), ("fracture", fracture)) if v is not None}
    if arm is not None:
        changes.update(grip_holds_weight=False, grip_stiffness=arm.grasp_stiffness, grip_damping=arm.grasp_damping)
    if changes:
        settings = settings.replace(**changes)
    rule = effect_rule(task)
    demo = demo if isinstance(demo, Demonstration) else load_demo(demo)
    target = load_target(task.target)
    if placement is not None:
        target = placed_target(target, **placement)
    tool = load_tool(demo.tool or task.tool)
    scene = build_scene(
        target,
        tool,
        demo,
        settings,
        material=material if material is not None else task.material,
        meta={"task": task.name, "seed": int(seed), **({"arm": arm.meta} if arm is not None else {})},
    )
    if arm is not None:
        drive = arm.build(scene.t0, settings.dt)
        q0, qdot0 = drive.tool_start(scene.tool, settings.grip_stiffness, settings.gravity)
        scene = dataclasses.replace(scene, q0=q0, qdot0=qdot0, arm=drive)
    defaults = default_observers(scene, tool, demo, properties=properties)
    fracture_observer = next((o for o in defaults if isinstance(o, FractureObserver)), None)
    sim = Simulation(scene, [*defaults, *observers])
    try:
        return sim.run(progress=progress, out=Path(out) if out is not None else None)
    finally:
        model = fracture_observer.model if fracture_observer is not None else None
        fractions = model.fragment_volume_fractions() if model is not None else np.ones(1)
        broken = model.broken_fraction if model is not None else 0.0
        sim.trace.effect = Effect.judge(fractions, rule, broken)
        if out is not None:
            sim.trace.save(out)
