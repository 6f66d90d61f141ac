"""The paper's two-step goal (§II-B): a goal pose ``q_g`` by IK, then ``q̇_g`` by the pseudo-inverse.

Step 1 solves, from several seeds, the nonlinear program::

    min_q  Σ_i ((q_i − q0_i) / (q_max,i − q_min,i))²            (stay close to the start pose)
    s.t.   p_f(q) = p_g                                          (functional centre at contact)
           ∠(n_f(q), v̂) = d_tool,  v̂ = v_tool / |v_tool|         (paper eq. 9)
           z_ee(q) ≥ table + clearance,   z_box(q) ≥ table,   q_min ≤ q ≤ q_max

The angle condition is not imposed as the paper's ``n_f·v̂ = cos d_tool``: at ``d_tool = 0`` (the
usual strike) that is the maximum of ``n_f·v̂``, its gradient vanishes at every solution, the
constraint qualification fails and IPOPT needs 50–150 iterations or stops with a failed step. As in
`toolphys.plan.ocp`, with ``(e₁, e₂)`` an orthonormal basis of the plane normal to ``v̂``
(`normal_plane`) and a free azimuth ``φ`` (a second decision variable, fixed when
``sin d_tool = 0``), the same set of normals is::

    n_f·e₁ = sin d_tool cos φ,   n_f·e₂ = sin d_tool sin φ,   cos d_tool (n_f·v̂) ≥ 0

whose Jacobian has full rank at every ``d_tool``. ``z_box`` are the heights of the corners of the
tool's box aligned with the striking part (`toolphys.plan.tool_box`): no part of the tool is below the table.

IPOPT keeps the feasible solution of least objective whose goal velocity respects the
joint speed limits. The first seed is the reference pose itself; since the objective is the
distance to it, its own local minimum is the pose sought, so the random restarts run only when it
gives no usable goal (no convergence, a singular Jacobian, or a goal velocity beyond the speed
limits) — or always, with ``exhaustive=True``. Step 2 is the minimum-norm joint velocity producing the tool velocity::

    q̇_g = Jᵀ (J Jᵀ)⁻¹ v_tool,   J = ∂p_f/∂q (3×n)                (paper eq. 10)

For a goal on momentum or kinetic energy (`toolphys.goal`), ``v_tool`` is the velocity that
delivers it with the chain's effective mass at ``q_g`` along ``v̂``
(``GoalSpec.velocity_at(1 / μ(q_g))``, ``μ`` = `Chain.mobility`, tool included): the pose comes
first, the speed follows from the mass the pose puts behind the contact.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from toolphys.errors import PlanningError
from toolphys.plan.interrupt import solve_interruptibly
from toolphys.plan.operational_inertia import SINGULAR_MOBILITY

__all__ = ["GoalIK", "IKResult", "goal_velocity", "normal_plane", "IPOPT_QUIET"]

#: IPOPT options silencing its output
IPOPT_QUIET = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False}


def normal_plane(v_tool) -> tuple[np.ndarray, np.ndarray]:
    """An orthonormal basis ``(e₁, e₂)`` of the plane normal to ``v_tool``, with ``e₁ × e₂ = v̂``."""
    v_hat = np.asarray(v_tool, float) / np.linalg.norm(v_tool)
    axis = np.eye(3)[int(np.argmin(np.abs(v_hat)))]
    e1 = np.cross(axis, v_hat)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(v_hat, e1)


def goal_velocity(J: np.ndarray, v_tool: np.ndarray, max_condition: float = 1e8) -> np.ndarray:
    """Minimum-norm ``q̇ = Jᵀ(JJᵀ)⁻¹ v`` (rad/s) for a 3×n Jacobian; `PlanningError` if singular."""
    J = np.asarray(J, float)
    JJt = J @ J.T
    if np.linalg.cond(JJt) > max_condition:
        raise PlanningError(f"the functional-frame Jacobian is singular at the goal pose (cond(JJᵀ) = {np.linalg.cond(JJt):.3g})")
    return J.T @ np.linalg.solve(JJt, np.asarray(v_tool, float))


@dataclass
class IKResult:
    """Goal pose ``q`` (rad), goal velocity ``qdot`` (rad/s), whether it is usable and why not."""

    q: np.ndarray
    qdot: np.ndarray
    success: bool
    message: str
    position_error: float
    angle_error: float


class GoalIK:
    """Step 1 and 2 of the paper's goal for one robot, parametric in the tool (built once).

    Parameters
    ----------
    chain : `toolphys.plan.chain.Chain` of the robot.
    clearance : minimum height of the gripper above the table at the goal (m).
    limit_margin : joint limits shrunk by this much (rad) so the goal is strictly inside.
    compile : run compiled C (`toolphys.plan.compiled`, cached on disk) instead of interpreted SX.
    """

    def __init__(self, chain, *, clearance: float = 0.02, limit_margin: float = 1e-3, compile: bool = False):
        robot = chain.robot
        self.chain = chain
        nv = chain.nv
        q, phi = ca.SX.sym("q", nv), ca.SX.sym("phi")
        functional = ca.SX.sym("functional", 12)
        goal_p, v_hat, e1, e2 = (ca.SX.sym(n, 3) for n in ("p_g", "v_hat", "e1", "e2"))
        cos_d, sin_d, table = ca.SX.sym("cos_d"), ca.SX.sym("sin_d"), ca.SX.sym("table")
        box = ca.SX.sym("box", 24)
        q_ref = ca.SX.sym("q_ref", nv)
        p_f, n_f = chain.functional_pose(q, functional)
        scale = ca.DM(1.0 / np.maximum(robot.q_max - robot.q_min, 1e-6))
        objective = ca.sumsqr((q - q_ref) * scale)
        g = ca.vertcat(p_f - goal_p, ca.dot(n_f, e1) - sin_d * ca.cos(phi), ca.dot(n_f, e2) - sin_d * ca.sin(phi),
                       cos_d * ca.dot(n_f, v_hat), chain.ee_position(q)[2] - table, chain.box_heights(q, box) - table)
        params = ca.vertcat(functional, box, goal_p, v_hat, e1, e2, cos_d, sin_d, table, q_ref)
        nlp = {"x": ca.vertcat(q, phi), "f": objective, "g": g, "p": params}
        self._normal = ca.Function("functional_normal", [q, functional], [n_f])
        options = {**IPOPT_QUIET, "ipopt.max_iter": 150, "ipopt.tol": 1e-10}
        if compile:
            from toolphys.plan.compiled import compiled_nlpsol

            name = "".join(c if c.isalnum() else "_" for c in f"goal_ik_{robot.name}")
            self.solver, _ = compiled_nlpsol(name, nlp, options)
        else:
            self.solver = ca.nlpsol("goal_ik", "ipopt", nlp, options)
        self.lbg = np.r_[np.zeros(6), clearance, np.zeros(8)]
        self.ubg = np.r_[np.zeros(5), np.full(10, np.inf)]
        self.lbx = robot.q_min + limit_margin
        self.ubx = robot.q_max - limit_margin

    def seeds(self, n: int, seed: int) -> list[np.ndarray]:
        """The start pose, then ``n − 1`` uniform draws within the limits (clipped to ±π)."""
        robot = self.chain.robot
        rng = np.random.default_rng(seed)
        lo, hi = np.maximum(self.lbx, -np.pi), np.minimum(self.ubx, np.pi)
        return [np.clip(robot.q0, self.lbx, self.ubx)] + [rng.uniform(lo, hi) for _ in range(n - 1)]

    def solve(self, functional: np.ndarray, box: np.ndarray, goal, *, n_seeds: int = 6, seed: int = 0,
              q_ref: np.ndarray | None = None, exhaustive: bool = False, payload: np.ndarray | None = None) -> IKResult:
        """Best goal pose over ``n_seeds`` seeds and its goal velocity (see module docstring).

        ``exhaustive=False`` stops after the first seed (the reference pose) when it gives a usable
        goal; ``True`` solves every seed and keeps the best.

        ``functional`` is `toolphys.plan.chain.functional_values` of the VKC, ``box`` its
        `toolphys.plan.vkc.VKC.box_values`, ``payload`` its ``payload_values`` (needed for a goal
        on momentum or energy, whose speed depends on the effective mass); ``goal`` a GoalSpec.
        Never raises for an unreachable goal: the result says why it failed.
        """
        robot = self.chain.robot
        v_hat = goal.direction
        if goal.quantity != "action.velocity" and payload is None:
            raise PlanningError(f"GoalIK: a goal on {goal.quantity} needs the tool's payload (VKC.payload_values) "
                                "for the effective mass")
        e1, e2 = normal_plane(goal.v_tool)
        sin_d = np.sin(goal.d_tool)
        ref = robot.q0 if q_ref is None else q_ref
        p = np.r_[functional, box, goal.contact_point, v_hat, e1, e2, np.cos(goal.d_tool), sin_d,
                  robot.workspace.table_height, ref]
        candidates = []
        seeds = self.seeds(n_seeds, seed)
        seeds[0] = np.clip(ref, self.lbx, self.ubx)
        for i, q_seed in enumerate(seeds):
            n_seed = np.array(self._normal(q_seed, functional)).ravel()
            phi = float(np.arctan2(n_seed @ e2, n_seed @ e1))
            phi_lo, phi_hi = (phi, phi) if abs(sin_d) < 1e-12 else (-4 * np.pi, 4 * np.pi)
            sol = solve_interruptibly(self.solver, x0=np.r_[q_seed, phi], p=p, lbx=np.r_[self.lbx, phi_lo],
                                      ubx=np.r_[self.ubx, phi_hi], lbg=self.lbg, ubg=self.ubg)
            q = np.array(sol["x"]).ravel()[:-1]
            p_f, n_f = (np.array(x).ravel() for x in self.chain.functional_pose(q, functional))
            pos_err = float(np.linalg.norm(p_f - goal.contact_point))
            ang_err = float(abs(np.arccos(np.clip(n_f @ v_hat, -1, 1)) - goal.d_tool))
            if pos_err > 1e-5 or ang_err > 1e-4:
                continue
            J = np.array(self.chain.functional_jacobian(q, functional))
            v_tool = goal.v_tool if goal.quantity == "action.velocity" else \
                goal.velocity_at(self.effective_mass(q, functional, payload, v_hat))
            try:
                qdot = goal_velocity(J, v_tool)
            except PlanningError:
                continue
            ratio = float(np.max(np.abs(qdot) / robot.v_max))
            candidates.append((ratio > 1.0, float(sol["f"]), q, qdot, pos_err, ang_err, ratio))
            if i == 0 and ratio <= 1.0 and not exhaustive:
                break
        if not candidates:
            return IKResult(ref.copy(), np.zeros_like(ref), False,
                            f"unreachable: no IK solution places the functional part at {goal.contact_point.tolist()} "
                            f"with angle {goal.d_tool:.3f} rad to v_tool ({n_seeds} seeds)", np.inf, np.inf)
        too_fast, _, q, qdot, pos_err, ang_err, ratio = min(candidates, key=lambda c: (c[0], c[1]))
        if too_fast:
            return IKResult(q, qdot, False,
                            f"velocity limit: the goal joint velocity needs {ratio:.2f}× the joint speed limit", pos_err, ang_err)
        return IKResult(q, qdot, True, "ok", pos_err, ang_err)

    def effective_mass(self, q, functional, payload, direction) -> float:
        """The chain's effective mass (kg) at the functional frame along ``direction`` at ``q``,
        tool included (``1 / Chain.mobility``; ``inf`` where the chain cannot move the frame that way)."""
        mobility = float(self.chain.mobility(q, functional, payload, direction))
        return float("inf") if mobility <= SINGULAR_MOBILITY else 1.0 / mobility
