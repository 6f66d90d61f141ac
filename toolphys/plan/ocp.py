"""Free-final-time optimal control of a robot holding a tool (paper eqs. 1–6), CasADi + IPOPT.

Problem, with ``N`` knots, step ``h = T / N``, states ``(q_k, v_k)``, ``k = 0…N``, torques ``u_k``::

    min   C_qdot + C_u + w_T T,   C_qdot = h Σ_k v_{k+1}ᵀ W_q̇ v_{k+1},   C_u = h Σ_k u_kᵀ W_u u_k
    s.t.  q_{k+1} = q_k + h v_{k+1},   v_{k+1} = v_k + h a_k            (symplectic Euler)
          a_k = ABA(q_k, v_k, u_k)      ("forward":  u free, the paper's transcription)
          u_k = RNEA(q_k, v_k, a_k)     ("inverse":  a free, u an expression; faster)
          q_0 = q_start, v_0 = 0,  q_min ≤ q ≤ q_max,  |v| ≤ v_max,  |u| ≤ τ_max,  T_min ≤ T ≤ T_max
          z_f(q_k), z_ee(q_k), z_box(q_k) ≥ table + clearance,  |p_f(q_k) − c_t| ≥ r_t   for 0 < k < N
          z_ee(q_N), z_box(q_N) ≥ table
          goal "two_step": q_N = q_g, v_N = q̇_g   (from `toolphys.plan.ik.GoalIK`)
          goal "in_ocp":   p_f(q_N) = p_g,  ∠(n_f(q_N), v̂) = d_tool,  J(q_N) v_N = v̂ · a μ(q_N)^b

In the in-OCP goal the speed at contact follows from the chain's effective mass at the final
knot, ``1/μ(q_N)`` (`toolphys.plan.chain.Chain.mobility`), through the goal's speed law
``s = a μ^b`` (`toolphys.goal`): ``b = 0`` is the plain velocity goal, ``b = 1`` one on momentum,
``b = ½`` one on kinetic energy. ``a`` and ``b`` are parameters, so one built problem serves all three.

The angle condition is not imposed as the paper's ``n_f·v̂ = cos d_tool``: at ``d_tool = 0`` (the
usual strike, normal along the velocity) that is the maximum of ``n_f·v̂``, its gradient vanishes
and IPOPT stalls or fails with a singular step. With ``e₁, e₂`` an orthonormal basis of the plane
normal to ``v̂`` and a free azimuth ``φ`` (one more decision variable), the same set of normals is::

    n_f·e₁ = sin d_tool cos φ,   n_f·e₂ = sin d_tool sin φ,   cos d_tool (n_f·v̂) ≥ 0

whose Jacobian has full rank at every ``d_tool`` (``φ`` is fixed when ``sin d_tool = 0``).

``c_t`` is the target's centre on the table and ``r_t = |p_g − c_t|``, so the functional part
approaches the contact from outside the target. ``z_box`` are the heights of the eight corners of
the tool's box aligned with the striking part (`toolphys.plan.tool_box`), so no part of the tool (a hammer's
head swinging under its handle, say) passes below the table. Both transcriptions impose the same discrete
dynamics, so their optima coincide up to solver tolerance. Default weights make the cost
dimensionless per second: ``W_q̇ = diag(1/v_max²)``, ``W_u = diag(1/τ_max²)``, ``w_T = 1``.

One `OCP` is built per (robot, knots, transcription, goal mode): the tool's inertia, the
functional frame, the start state and the goal are NLP parameters, so solving another grasp or
goal reuses the compiled problem, warm-started from a guess or an earlier solution.

Two evaluations of the same problem: ``compile=False`` writes it in SX, every per-knot function
inlined, and CasADi interprets it (built in seconds; the exact Hessian, ~30 000 instructions per
knot, dominates the solve); ``compile=True`` writes it in MX around the per-knot functions mapped
over the knots and runs compiled C (`toolphys.plan.compiled`, cached on disk: the first build of a
problem takes tens of seconds, later ones a fraction of a second), about 5x faster per solve.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from toolphys.errors import PlanningError
from toolphys.plan.ik import IPOPT_QUIET, normal_plane
from toolphys.plan.interrupt import solve_interruptibly

__all__ = ["OCP", "OCPResult", "TRANSCRIPTIONS", "GOAL_MODES"]

TRANSCRIPTIONS = ("inverse", "forward")

#: IPOPT's "acceptable" termination, for problems whose dual infeasibility stalls near the
#: optimum; feasibility is still demanded to 1e-8.
ACCEPTABLE = {"ipopt.acceptable_tol": 1e-4, "ipopt.acceptable_dual_inf_tol": 0.1,
              "ipopt.acceptable_constr_viol_tol": 1e-8, "ipopt.acceptable_iter": 5}
OK_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
GOAL_MODES = ("two_step", "in_ocp")


@dataclass
class OCPResult:
    """A solved (or failed) trajectory: ``t`` (N+1,), ``q``, ``qdot`` (N+1, nv), ``u`` (N, nv)."""

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    u: np.ndarray
    T: float
    C_u: float
    C_qdot: float
    total: float
    success: bool
    status: str
    solve_time: float
    iterations: int
    x: np.ndarray = field(repr=False, default=None)


class OCP:
    """The optimal-control problem of one robot (see module docstring), built once.

    Parameters
    ----------
    chain : `toolphys.plan.chain.Chain` of the robot.
    knots : number of intervals N.
    transcription : ``"inverse"`` (RNEA, default) or ``"forward"`` (ABA).
    goal_mode : ``"two_step"`` or ``"in_ocp"``.
    W_qdot, W_u : diagonal weights (nv,), default ``1/v_max²`` and ``1/τ_max²``.
    w_T : weight of the final time (1/s).
    T_bounds : (T_min, T_max) (s).
    clearance : height kept above the table by the functional point, the gripper and the tool's
        box before the final knot (m).
    max_iter : IPOPT iteration limit.
    compile : evaluate compiled C (MX problem, disk cache) instead of interpreted SX.

    Attributes
    ----------
    solver : the IPOPT ``casadi.Function``.  library : the compiled library it runs (None when
    interpreted).
    """

    def __init__(self, chain, *, knots: int = 40, transcription: str = "inverse", goal_mode: str = "two_step",
                 W_qdot=None, W_u=None, w_T: float = 1.0, T_bounds=(0.05, 4.0), clearance: float = 0.01,
                 max_iter: int = 300, compile: bool = False):
        if transcription not in TRANSCRIPTIONS:
            raise PlanningError(f"transcription {transcription!r} is not one of {TRANSCRIPTIONS}")
        if goal_mode not in GOAL_MODES:
            raise PlanningError(f"goal_mode {goal_mode!r} is not one of {GOAL_MODES}")
        if knots < 2:
            raise PlanningError(f"knots must be at least 2, got {knots}")
        robot = chain.robot
        self.chain, self.robot = chain, robot
        self.knots, self.transcription, self.goal_mode = int(knots), transcription, goal_mode
        self.T_bounds = tuple(float(x) for x in T_bounds)
        nv, N = chain.nv, self.knots
        self.nv = nv
        self.W_qdot = np.asarray(W_qdot if W_qdot is not None else 1.0 / robot.v_max**2, float).reshape(nv)
        self.W_u = np.asarray(W_u if W_u is not None else 1.0 / robot.tau_max**2, float).reshape(nv)
        self.w_T = float(w_T)
        self.compiled = bool(compile)

        S = ca.MX if self.compiled else ca.SX
        Q = S.sym("Q", nv, N + 1)
        V = S.sym("V", nv, N + 1)
        A = S.sym("A", nv, N)  # accelerations (inverse) or torques (forward)
        T = S.sym("T")
        phi = S.sym("phi")  # azimuth of the functional normal about v̂ (in-OCP goal only)
        x = ca.vertcat(ca.vec(Q), ca.vec(V), ca.vec(A), T, phi)
        sizes = {"payload": 10, "functional": 12, "q_goal": nv, "v_goal": nv, "p_goal": 3, "v_hat": 3, "e1": 3,
                 "e2": 3, "speed_scale": 1, "speed_exponent": 1, "cos_d": 1, "sin_d": 1, "centre": 3, "radius": 1, "table": 1, "box": 24}
        p = S.sym("p", sum(sizes.values()))
        offsets = np.cumsum([0, *sizes.values()])
        par = {name: p[int(offsets[i]):int(offsets[i + 1])] for i, name in enumerate(sizes)}
        payload, functional, q_goal, v_goal = par["payload"], par["functional"], par["q_goal"], par["v_goal"]
        p_goal, v_hat, e1, e2 = par["p_goal"], par["v_hat"], par["e1"], par["e2"]
        cos_d, sin_d, centre, radius, table = par["cos_d"], par["sin_d"], par["centre"], par["radius"], par["table"]
        box = par["box"]
        h = T / N

        payloads = ca.repmat(payload, 1, N)
        if transcription == "inverse":
            acc, tau = A, chain.rnea.map(N)(Q[:, :N], V[:, :N], A, payloads)
        else:
            acc, tau = chain.aba.map(N)(Q[:, :N], V[:, :N], A, payloads), A
        g, lbg, ubg = [], [], []

        def add(expr, lo, hi):
            g.append(ca.vec(expr))
            n = g[-1].shape[0]
            lbg.append(np.broadcast_to(lo, (n,)).astype(float))
            ubg.append(np.broadcast_to(hi, (n,)).astype(float))

        add(Q[:, 1:] - Q[:, :N] - h * V[:, 1:], 0.0, 0.0)
        add(V[:, 1:] - V[:, :N] - h * acc, 0.0, 0.0)
        if transcription == "inverse":
            add(tau, -np.tile(robot.tau_max, N), np.tile(robot.tau_max, N))

        pose = chain.functional_pose.map(N + 1)
        P_f, N_f = pose(Q, ca.repmat(functional, 1, N + 1))
        Z_ee = chain.ee_position.map(N + 1)(Q)[2, :]
        Z_box = chain.box_heights.map(N)(Q[:, 1:], ca.repmat(box, 1, N))
        inner = slice(1, N)
        add(P_f[2, inner] - table, clearance, np.inf)
        add(Z_ee[inner] - table, clearance, np.inf)
        add(Z_box[:, :N - 1] - table, clearance, np.inf)
        add(Z_box[:, N - 1] - table, 0.0, np.inf)
        D = P_f[:, inner] - ca.repmat(centre, 1, N - 1)
        add(ca.sum1(D * D) - radius**2, 0.0, np.inf)
        add(Z_ee[N] - table, 0.0, np.inf)

        if goal_mode == "two_step":
            add(Q[:, N] - q_goal, 0.0, 0.0)
            add(V[:, N] - v_goal, 0.0, 0.0)
        else:
            add(P_f[:, N] - p_goal, 0.0, 0.0)
            n_N = N_f[:, N]
            add(ca.vertcat(ca.dot(n_N, e1) - sin_d * ca.cos(phi), ca.dot(n_N, e2) - sin_d * ca.sin(phi)), 0.0, 0.0)
            add(cos_d * ca.dot(n_N, v_hat), 0.0, np.inf)
            mobility = chain.mobility(Q[:, N], functional, payload, v_hat)
            speed = par["speed_scale"] * mobility ** par["speed_exponent"]
            add(chain.functional_jacobian(Q[:, N], functional) @ V[:, N] - speed * v_hat, 0.0, 0.0)

        Wq, Wu = ca.DM(self.W_qdot), ca.DM(self.W_u)
        C_qdot = h * ca.sum2(ca.sum1(Wq * V[:, 1:] ** 2))
        C_u = h * ca.sum2(ca.sum1(Wu * tau**2))
        total = C_qdot + C_u + self.w_T * T
        self._parts = ca.Function("cost_parts", [x, p], [C_u, C_qdot, tau])
        nlp = {"x": x, "p": p, "f": total, "g": ca.vertcat(*g)}
        options = {**IPOPT_QUIET, "ipopt.max_iter": max_iter, "ipopt.tol": 1e-6, "ipopt.mu_strategy": "adaptive",
                   **ACCEPTABLE}
        if self.compiled:
            from toolphys.plan.compiled import compiled_nlpsol

            name = "".join(c if c.isalnum() else "_" for c in f"ocp_{robot.name}_{transcription}_{goal_mode}_{N}")
            self.solver, self.library = compiled_nlpsol(name, nlp, options)
        else:
            self.solver, self.library = ca.nlpsol("ocp", "ipopt", nlp, options), None
        self.lbg, self.ubg = np.concatenate(lbg), np.concatenate(ubg)
        self._n = (nv * (N + 1), nv * (N + 1), nv * N)

    # --- layout -----------------------------------------------------------------------------

    def pack(self, q, v, a, T, phi: float = 0.0) -> np.ndarray:
        """Decision vector from (N+1, nv) ``q``, ``v``, (N, nv) ``a`` (or ``u``), ``T`` and ``φ``."""
        return np.concatenate([np.asarray(q).ravel(), np.asarray(v).ravel(), np.asarray(a).ravel(), [T, phi]])

    def unpack(self, x: np.ndarray):
        nq, nvv, na = self._n
        N, nv = self.knots, self.nv
        q = x[:nq].reshape(N + 1, nv)
        v = x[nq:nq + nvv].reshape(N + 1, nv)
        a = x[nq + nvv:nq + nvv + na].reshape(N, nv)
        return q, v, a, float(x[-2])

    def bounds(self, q_start: np.ndarray, phi: tuple = (0.0, 0.0)):
        """Simple bounds: limits on q, v, (u), T, ``phi = (φ_min, φ_max)``; the start state pinned."""
        robot, N = self.robot, self.knots
        q_lo, q_hi = np.tile(robot.q_min, (N + 1, 1)), np.tile(robot.q_max, (N + 1, 1))
        v_lo, v_hi = np.tile(-robot.v_max, (N + 1, 1)), np.tile(robot.v_max, (N + 1, 1))
        q_lo[0] = q_hi[0] = q_start
        v_lo[0] = v_hi[0] = 0.0
        if self.transcription == "forward":
            a_lo, a_hi = np.tile(-robot.tau_max, (N, 1)), np.tile(robot.tau_max, (N, 1))
        else:
            a_lo, a_hi = np.full((N, self.nv), -np.inf), np.full((N, self.nv), np.inf)
        return (self.pack(q_lo, v_lo, a_lo, self.T_bounds[0], phi[0]),
                self.pack(q_hi, v_hi, a_hi, self.T_bounds[1], phi[1]))

    def initial_guess(self, q_start, q_end, v_end, T: float, payload) -> np.ndarray:
        """A guess reaching ``(q_end, v_end)``: a cubic from rest, torques from RNEA."""
        N = self.knots
        s = np.linspace(0.0, 1.0, N + 1)[:, None]
        dq = np.asarray(q_end) - np.asarray(q_start)
        # cubic with q(0)=q_start, q'(0)=0, q(1)=q_end, q'(1)=v_end·T
        b = 3 * dq - np.asarray(v_end) * T
        c = np.asarray(v_end) * T - 2 * dq
        q = q_start + b * s**2 + c * s**3
        q = np.clip(q, self.robot.q_min, self.robot.q_max)
        h = T / N
        v = np.vstack([np.zeros(self.nv), np.diff(q, axis=0) / h])
        a = np.diff(v, axis=0) / h
        if self.transcription == "forward":
            rnea = self.chain.rnea.map(N)
            a = np.array(rnea(q[:N].T, v[:N].T, a.T, np.tile(payload[:, None], (1, N)))).T
            a = np.clip(a, -self.robot.tau_max, self.robot.tau_max)
        return self.pack(q, v, a, T)

    # --- solving ----------------------------------------------------------------------------

    def parameters(self, payload, functional, box, goal, q_goal=None, v_goal=None, workspace=None) -> np.ndarray:
        ws = workspace or self.robot.workspace
        centre = np.asarray(ws.target_position, float)
        radius = float(np.linalg.norm(goal.contact_point - centre))
        qg = np.zeros(self.nv) if q_goal is None else q_goal
        vg = np.zeros(self.nv) if v_goal is None else v_goal
        e1, e2 = normal_plane(goal.v_tool)
        scale, exponent = goal.speed_law
        return np.r_[payload, functional, qg, vg, goal.contact_point, goal.direction, e1, e2, scale, exponent,
                     np.cos(goal.d_tool), np.sin(goal.d_tool), centre, radius, ws.table_height, box]

    def _azimuth(self, x0, functional, goal) -> tuple[float, tuple]:
        """``φ`` of the guess's final functional normal and the bounds of ``φ`` (fixed unless the
        in-OCP goal has ``sin d_tool ≠ 0``)."""
        if self.goal_mode != "in_ocp":
            return 0.0, (0.0, 0.0)
        q_N = self.unpack(x0)[0][-1]
        n = np.array(self.chain.functional_pose(q_N, functional)[1]).ravel()
        e1, e2 = normal_plane(goal.v_tool)
        phi = float(np.arctan2(n @ e2, n @ e1))
        if abs(np.sin(goal.d_tool)) < 1e-12:
            return phi, (phi, phi)
        return phi, (-4 * np.pi, 4 * np.pi)

    def solve(self, payload, functional, box, goal, x0: np.ndarray, *, q_start=None, q_goal=None, v_goal=None,
              workspace=None) -> OCPResult:
        """Solve from the decision-vector guess ``x0``; never raises on infeasibility.

        ``payload``, ``functional``, ``box``: the tool and its grasp as `toolphys.plan.chain` describes.

        ``q_goal``/``v_goal`` are required in the two-step mode (from `GoalIK`).
        """
        if self.goal_mode == "two_step" and (q_goal is None or v_goal is None):
            raise PlanningError("the two-step goal mode needs q_goal and v_goal from the IK step")
        q_start = self.robot.q0 if q_start is None else q_start
        p = self.parameters(payload, functional, box, goal, q_goal, v_goal, workspace)
        x0 = np.array(x0, float)
        x0[-1], phi_range = self._azimuth(x0, functional, goal)
        lbx, ubx = self.bounds(q_start, phi_range)
        start = time.perf_counter()
        sol = solve_interruptibly(self.solver, x0=np.clip(x0, lbx, ubx), p=p, lbx=lbx, ubx=ubx, lbg=self.lbg,
                                  ubg=self.ubg)
        elapsed = time.perf_counter() - start
        stats = self.solver.stats()
        x = np.array(sol["x"]).ravel()
        q, v, a, T = self.unpack(x)
        C_u, C_qdot, tau = (np.array(y) for y in self._parts(x, p))
        u = tau.T if self.transcription == "inverse" else a
        status = stats.get("return_status", "unknown")
        success = status in OK_STATUSES
        return OCPResult(
            t=np.linspace(0.0, T, self.knots + 1), q=q, qdot=v, u=np.asarray(u).reshape(self.knots, self.nv), T=T,
            C_u=C_u.item(), C_qdot=C_qdot.item(), total=float(sol["f"]), success=success,
            status="ok" if success else f"infeasible: IPOPT {status}", solve_time=elapsed,
            iterations=int(stats.get("iter_count", -1)), x=x,
        )
