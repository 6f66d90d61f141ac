"""The planned joint trajectory a tracking controller follows: ``t ↦ (q*, q̇*, τ_ff)``.

A plan is knots ``(t_k, q_k, q̇_k)``, ``k = 0…N``, and torques ``u_k`` held on ``[t_k, t_{k+1})``
(the planner's transcription, `toolphys.plan.ocp`: ``q_{k+1} = q_k + h q̇_{k+1}``, so a knot's
velocity is its interval's mean velocity, a backward difference, not the velocity at the knot).
The reference is therefore the C² cubic spline through the knots' *positions*, clamped to the
plan's velocities at both ends: at rest at the start, the planned strike velocity at ``t_N``
(`JointReference.state`, `joint_spline`). A cubic Hermite through the knots' positions *and*
velocities would read the interval means as knot velocities; its acceleration then jumps
at every knot, and on a 40-knot UR5 hammer swing (knots every 15.5 ms) an inverse-dynamics
feed-forward along it rang the grasp spring by ±100 N before contact and missed the strike point
by 4 mm; along the spline the same controller misses it by 0.06 mm.

The feed-forward torque is either

* ``"inverse_dynamics"``: ``τ_ff = ID(q*, q̇*, q̈*)`` along the reference (ID the inverse
  dynamics of arm and tool), what a position-controlled industrial arm's own controller computes
  from a joint trajectory it is sent; or
* ``"planned"``: the plan's ``u_k`` of the interval containing ``t``. These realise the plan
  exactly under the plan's own discrete dynamics (symplectic Euler at the knots' step), but not in
  continuous time (measured with ``bench cosim``).

After the last knot the reference *holds* the last planned configuration at rest, ``(q_N, 0)``,
with the holding torque ``τ_hold`` (the gravity torque of arm and tool at ``q_N``): nothing
continues through a target.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from toolphys.errors import SimulationError

__all__ = ["JointReference", "joint_spline"]


def joint_spline(t_knots, q, qdot) -> CubicSpline:
    """The C² cubic spline through the knots' positions ``q`` (rad) at ``t_knots`` (s), clamped
    to the first and last knot's velocities ``qdot[0]``, ``qdot[-1]`` (rad/s): the reference of
    the module docstring. Call it at ``t`` for ``q(t)``, with ``nu=1`` or ``2`` for its rates."""
    qdot = np.asarray(qdot, float)
    return CubicSpline(np.asarray(t_knots, float), np.asarray(q, float), axis=0, bc_type=((1, qdot[0]), (1, qdot[-1])))


class JointReference:
    """A plan as a reference (module docstring).

    Parameters
    ----------
    t : (N+1,) strictly increasing knot times (s).  q, qdot : (N+1, n) knots (rad, rad/s).
    u : (N, n) torques held on each interval (N m).  hold_torque : (n,) torque after ``t_N`` (N m).
    inverse_dynamics : ``(q, q̇, q̈) ↦ τ`` (N m) for the ``"inverse_dynamics"`` feed-forward, or
        None for the ``"planned"`` one.
    """

    def __init__(self, t, q, qdot, u, hold_torque, inverse_dynamics=None):
        self.inverse_dynamics = inverse_dynamics
        self.t = np.asarray(t, float)
        self.q = np.asarray(q, float)
        self.qdot = np.asarray(qdot, float)
        self.u = np.asarray(u, float)
        self.hold_torque = np.asarray(hold_torque, float)
        n_knots = self.t.size
        if self.t.ndim != 1 or n_knots < 2 or not np.all(np.diff(self.t) > 0):
            raise SimulationError("joint reference: t must be a strictly increasing array of ≥ 2 knot times (s)")
        n = self.q.shape[-1] if self.q.ndim == 2 else -1
        if (self.q.shape != (n_knots, n) or self.qdot.shape != (n_knots, n) or self.u.shape != (n_knots - 1, n)
                or self.hold_torque.shape != (n,)):
            raise SimulationError(
                f"joint reference: with {n_knots} knots, q and qdot must be ({n_knots}, n), u ({n_knots - 1}, n) and "
                f"hold_torque (n,); got {self.q.shape}, {self.qdot.shape}, {self.u.shape}, {self.hold_torque.shape}"
            )
        self._spline = joint_spline(self.t, self.q, self.qdot)

    @property
    def feedforward(self) -> str:
        """``"inverse_dynamics"`` or ``"planned"`` (module docstring)."""
        return "planned" if self.inverse_dynamics is None else "inverse_dynamics"

    def state(self, time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q*, q̇*, q̈*)`` of the clamped spline at ``time`` inside the knots (module docstring;
        rad, rad/s, rad/s²)."""
        spline = self._spline
        return spline(time), spline(time, 1), spline(time, 2)

    @property
    def end(self) -> float:
        """The last knot's time (s): the planned strike."""
        return float(self.t[-1])

    def __call__(self, time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q*, q̇*, τ_ff)`` at ``time`` (s); before the first knot, the first knot at rest with
        its torque."""
        if time >= self.t[-1]:
            return self.q[-1].copy(), np.zeros_like(self.qdot[-1]), self.hold_torque.copy()
        if time <= self.t[0]:
            return self.q[0].copy(), self.qdot[0].copy(), self.u[0].copy()
        q, qdot, qddot = self.state(time)
        if self.inverse_dynamics is not None:
            return q, qdot, np.asarray(self.inverse_dynamics(q, qdot, qddot), float)
        k = min(int(np.searchsorted(self.t, time, side="right")) - 1, self.t.size - 2)
        return q, qdot, self.u[k].copy()
