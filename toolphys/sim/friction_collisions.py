"""Friction: the lagged smoothed friction potential of a contact set's pairs (ipc-toolkit's
``TangentialCollisions`` with its ``FrictionPotential``).

IPC friction (Li et al. 2020, §5): normal force magnitudes and tangent bases frozen at the
previous configuration, IPC's C¹ mollified Coulomb law; the loops run in
:mod:`toolphys.kernels.friction`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from toolphys.errors import SimulationError
from toolphys.kernels.friction import (
    friction_potential,
    friction_potential_gradient,
    friction_potential_hessian,
    lagged_friction_data,
)
from toolphys.sim.collision_mesh import checked_positions

if TYPE_CHECKING:
    from toolphys.sim.normal_collisions import ContactSet

__all__ = ["FrictionSet"]


class FrictionSet:
    """Lagged smoothed friction potential ``D(x)`` over the displacement ``x − x_prev``.

    ``D(x) = Σ_k μ λ_k f₀(‖T_kᵀ Δx_k‖)`` with IPC's ``f₀`` (``f₁(y) = 2y/ε − y²/ε²`` for
    ``y < ε = eps_v_dt``, 1 beyond), λ_k the lagged normal force and ``T_k`` the lagged
    tangent basis of pair k (:mod:`toolphys.kernels.friction`).
    """

    def __init__(self, contact: ContactSet, x_prev, kappa, mu, eps_v_dt):
        if mu < 0.0 or not np.isfinite(mu):
            raise SimulationError(f"FrictionSet: mu must be ≥ 0, got {mu}")
        if not (eps_v_dt > 0.0 and np.isfinite(eps_v_dt)):
            raise SimulationError(f"FrictionSet: eps_v_dt must be a positive length in m, got {eps_v_dt}")
        self.mu = mu
        self.eps_v_dt = eps_v_dt
        self.x_prev = x_prev
        self.num_vertices = x_prev.shape[0]
        if mu == 0.0 or contact.num_pairs == 0:
            empty = np.zeros(0, dtype=np.int64)
            self.kinds, self.verts = empty, np.zeros((0, 4), dtype=np.int64)
            self.normal_force = np.zeros(0)
            self.coords = np.zeros((0, 4))
            self.bases = np.zeros((0, 3, 2))
        else:
            self.kinds, self.verts = contact.kinds, contact.verts
            self.normal_force, self.coords, self.bases = lagged_friction_data(
                x_prev, contact.kinds, contact.verts, contact.dtypes, contact.eps_x,
                contact.weights, contact.plane_z, contact.dhat2, kappa
            )
        self.num_pairs = int(self.kinds.shape[0])

    def _x(self, x, where):
        return checked_positions(x, self.num_vertices, f"FrictionSet.{where}")

    def energy(self, x) -> float:
        """``D(x)`` in J (when κ makes ``λ`` a force in N)."""
        return float(friction_potential(self._x(x, "energy"), self.x_prev, self.kinds, self.verts,
                                        self.normal_force, self.coords, self.bases, self.mu,
                                        self.eps_v_dt))

    def gradient(self, x) -> np.ndarray:
        """``∂D/∂x`` (3n,), in N."""
        return friction_potential_gradient(self._x(x, "gradient"), self.x_prev, self.kinds,
                                           self.verts, self.normal_force, self.coords, self.bases,
                                           self.mu, self.eps_v_dt)

    def hessian(self, x):
        """COO triplets of ``∂²D/∂x²`` over 3n DOF (N/m); PSD by construction (see
        :mod:`toolphys.kernels.friction`)."""
        return friction_potential_hessian(self._x(x, "hessian"), self.x_prev, self.kinds,
                                          self.verts, self.normal_force, self.coords, self.bases,
                                          self.mu, self.eps_v_dt)
