"""Free-final-time optimal control of a robot holding a tool (paper eqs. 1–6), CasADi + IPOPT or Fatrop.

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

Three evaluations of the same problem:

* ``compile=False`` (default): SX, every per-knot function inlined, interpreted by CasADi's
  virtual machine: built in about 1.5 s (UR5, 40 knots; the exact Hessian, ~30 000 instructions
  per knot, dominates the solve);
* ``compile=False, inline=False``: MX around the per-knot functions mapped over the knots,
  interpreted: built in about 0.2 s, each solve 2–3x slower than inlined, so the quickest way to
  one strategy (`toolphys.plan.planner.solve` builds its problem so);
* ``compile=True``: the MX problem as compiled C (`toolphys.plan.compiled`, cached on disk: the
  first build of a problem takes tens of seconds, later ones a fraction of a second), about 5x
  faster per solve than inlined.

The decision vector and the constraints are ordered stage by stage, as a structure-exploiting
solver needs them (Fatrop, ``solver="fatrop"``; IPOPT solves the same NLP in any order, though
its iterates, and so now and then which local optimum it reaches, depend on it): stage ``k < N`` holds the
state ``x_k = (q_k, v_k, T, φ)`` and the control ``a_k`` (or ``u_k``), stage ``N`` the state
only; its rows are first the dynamics ``x_{k+1} − F(x_k, a_k) = 0`` (the symplectic step with
``v_{k+1}`` substituted, and ``T``, ``φ`` carried unchanged, so every stage sees the final time),
then its own path constraints. The cost is a sum of stage terms.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from toolphys.errors import PlanningError
from toolphys.plan.ik import IPOPT_QUIET, normal_plane
from toolphys.plan.interrupt import solve_interruptibly

__all__ = ["OCP", "OCPResult", "TRANSCRIPTIONS", "GOAL_MODES", "SOLVERS"]

TRANSCRIPTIONS = ("inverse", "forward")
#: NLP solvers: IPOPT (general sparse interior point) and Fatrop (interior point exploiting the
#: stage structure; Vanroye et al. 2023, "FATROP: A Fast Constrained Optimal Control Problem
#: Solver for Robot Trajectory Optimization and Control", IROS, doi:10.1109/IROS55552.2023.10342336)
SOLVERS = ("ipopt", "fatrop")

#: IPOPT's "acceptable" termination, for problems whose dual infeasibility stalls near the
#: optimum; feasibility is still demanded to 1e-8.
ACCEPTABLE = {"ipopt.acceptable_tol": 1e-4, "ipopt.acceptable_dual_inf_tol": 0.1,
              "ipopt.acceptable_constr_viol_tol": 1e-8, "ipopt.acceptable_iter": 5}
OK_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
GOAL_MODES = ("two_step", "in_ocp")
#: Fatrop's initial barrier parameter. Its default (0.1) pushes a good guess far into the interior;
#: on the UR5 hammer strategies (20 knots, in-OCP, 16 grasps) 1e-3 needs a median of 14 iterations
#: against 23, with every strategy solved; 1e-4 and 1e-5 fail some (measured 2026-12-24).
FATROP_MU_INIT = 1e-3


def _stage_rows(blocks):
    """Constraint rows of stages side by side: ``blocks`` of ``(expr (r, m), lo, hi)`` over the
    same ``m`` stages, with bounds broadcast to ``(r, m)``; returns the rows stage after stage (all
    rows of the first stage, then the second's…), their bounds and the number of rows per stage."""
    expr = ca.vertcat(*[e for e, _, _ in blocks])
    lo = np.vstack([np.broadcast_to(np.asarray(b, float), e.shape) for e, b, _ in blocks])
    hi = np.vstack([np.broadcast_to(np.asarray(b, float), e.shape) for e, _, b in blocks])
    return ca.vec(expr), lo.ravel(order="F"), hi.ravel(order="F"), int(expr.shape[0])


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
    max_iter : the solver's iteration limit.
    compile : evaluate compiled C (MX problem, disk cache) instead of interpreted SX.
    inline : with ``compile=False``, inline the per-knot functions in SX (slower build, faster
        solves; default) or interpret the mapped MX problem (quick build, slower solves).
    solver : ``"ipopt"`` (default) or ``"fatrop"`` (`SOLVERS`).

    Attributes
    ----------
    solver : the NLP solver's ``casadi.Function``.  library : the compiled library it runs (None
    when interpreted).  stage_constraints : constraint rows per stage besides the dynamics (Fatrop's
    ``ng``).
    """

    def __init__(self, chain, *, knots: int = 40, transcription: str = "inverse", goal_mode: str = "two_step",
                 W_qdot=None, W_u=None, w_T: float = 1.0, T_bounds=(0.05, 4.0), clearance: float = 0.01,
                 max_iter: int = 300, compile: bool = False, inline: bool = True, solver: str = "ipopt"):
        if transcription not in TRANSCRIPTIONS:
            raise PlanningError(f"transcription {transcription!r} is not one of {TRANSCRIPTIONS}")
        if goal_mode not in GOAL_MODES:
            raise PlanningError(f"goal_mode {goal_mode!r} is not one of {GOAL_MODES}")
        if solver not in SOLVERS:
            raise PlanningError(f"solver {solver!r} is not one of {SOLVERS}")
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

        nx, nu = 2 * nv + 2, nv
        self.nx, self.nu = nx, nu
        S = ca.SX if inline and not self.compiled else ca.MX
        Z = S.sym("Z", nx + nu, N)  # stage k < N: (q_k, v_k, T_k, φ_k, a_k)
        z_N = S.sym("z_N", nx)  # the final stage: (q_N, v_N, T_N, φ_N)
        x = ca.vertcat(ca.vec(Z), z_N)
        X = ca.horzcat(Z[:nx, :], z_N)
        Q, V, Ts, Phi, A = X[:nv, :], X[nv:2 * nv, :], X[2 * nv, :], X[2 * nv + 1, :], Z[nx:, :]
        sizes = {"payload": 10, "functional": 12, "q_goal": nv, "v_goal": nv, "p_goal": 3, "v_hat": 3, "e1": 3,
                 "e2": 3, "speed_scale": 1, "speed_exponent": 1, "cos_d": 1, "sin_d": 1, "centre": 3, "radius": 1, "table": 1, "box": 24}
        p = S.sym("p", sum(sizes.values()))
        offsets = np.cumsum([0, *sizes.values()])
        par = {name: p[int(offsets[i]):int(offsets[i + 1])] for i, name in enumerate(sizes)}
        payload, functional, q_goal, v_goal = par["payload"], par["functional"], par["q_goal"], par["v_goal"]
        p_goal, v_hat, e1, e2 = par["p_goal"], par["v_hat"], par["e1"], par["e2"]
        cos_d, sin_d, centre, radius, table = par["cos_d"], par["sin_d"], par["centre"], par["radius"], par["table"]
        box = par["box"]
        h = Ts / N  # (1, N+1): every stage carries T, the gap conditions keep it constant

        payloads = ca.repmat(payload, 1, N)
        if transcription == "inverse":
            acc, tau = A, chain.rnea.map(N)(Q[:, :N], V[:, :N], A, payloads)
        else:
            acc, tau = chain.aba.map(N)(Q[:, :N], V[:, :N], A, payloads), A
        v_next = V[:, :N] + ca.repmat(h[:N], nv, 1) * acc
        gap = X[:, 1:] - ca.vertcat(Q[:, :N] + ca.repmat(h[:N], nv, 1) * v_next, v_next, Ts[:N], Phi[:N])

        pose = chain.functional_pose.map(N + 1)
        P_f, N_f = pose(Q, ca.repmat(functional, 1, N + 1))
        Z_ee = chain.ee_position.map(N + 1)(Q)[2, :]
        Z_box = chain.box_heights.map(N)(Q[:, 1:], ca.repmat(box, 1, N))
        D = P_f[:, 1:N] - ca.repmat(centre, 1, N - 1)
        limits = [(tau, -robot.tau_max[:, None], robot.tau_max[:, None])] if transcription == "inverse" else []
        inner = [(P_f[2, 1:N] - table, clearance, np.inf), (Z_ee[1:N] - table, clearance, np.inf),
                 (Z_box[:, :N - 1] - table, clearance, np.inf), (ca.sum1(D * D) - radius**2, 0.0, np.inf)]
        final = [(Z_ee[N] - table, 0.0, np.inf), (Z_box[:, N - 1] - table, 0.0, np.inf)]
        if goal_mode == "two_step":
            final += [(Q[:, N] - q_goal, 0.0, 0.0), (V[:, N] - v_goal, 0.0, 0.0)]
        else:
            n_N = N_f[:, N]
            mobility = chain.mobility(Q[:, N], functional, payload, v_hat)
            speed = par["speed_scale"] * mobility ** par["speed_exponent"]
            final += [(P_f[:, N] - p_goal, 0.0, 0.0),
                      (ca.vertcat(ca.dot(n_N, e1) - sin_d * ca.cos(Phi[N]), ca.dot(n_N, e2) - sin_d * ca.sin(Phi[N])),
                       0.0, 0.0),
                      (cos_d * ca.dot(n_N, v_hat), 0.0, np.inf),
                      (chain.functional_jacobian(Q[:, N], functional) @ V[:, N] - speed * v_hat, 0.0, 0.0)]
        first = _stage_rows([(gap[:, :1], 0.0, 0.0), *[(e[:, :1], lo, hi) for e, lo, hi in limits]])
        middle = _stage_rows([(gap[:, 1:], 0.0, 0.0), *[(e[:, 1:], lo, hi) for e, lo, hi in limits], *inner])
        last = _stage_rows(final)
        g = ca.vertcat(first[0], middle[0], last[0])
        self.lbg = np.concatenate([first[1], middle[1], last[1]])
        self.ubg = np.concatenate([first[2], middle[2], last[2]])
        self.stage_constraints = [first[3] - nx] + [middle[3] - nx] * (N - 1) + [last[3]]

        Wq, Wu = ca.DM(self.W_qdot), ca.DM(self.W_u)
        C_qdot = ca.sum2(h[1:] * ca.sum1(Wq * V[:, 1:] ** 2))
        C_u = ca.sum2(h[:N] * ca.sum1(Wu * tau**2))
        total = C_qdot + C_u + self.w_T * Ts[N]
        self._parts = ca.Function("cost_parts", [x, p], [C_u, C_qdot, tau])
        nlp = {"x": x, "p": p, "f": total, "g": g}
        self.solver_name = solver
        options = self._solver_options(max_iter)
        if self.compiled:
            from toolphys.plan.compiled import compiled_nlpsol

            name = "".join(c if c.isalnum() else "_" for c in f"ocp_{robot.name}_{transcription}_{goal_mode}_{N}")
            self.solver, self.library = compiled_nlpsol(name, nlp, options, plugin=solver)
        else:
            self.solver, self.library = ca.nlpsol("ocp", solver, nlp, options), None

    def _solver_options(self, max_iter: int) -> dict:
        """IPOPT's options, or Fatrop's with the stage structure (`SOLVERS`)."""
        if self.solver_name == "ipopt":
            return {**IPOPT_QUIET, "ipopt.max_iter": max_iter, "ipopt.tol": 1e-6, "ipopt.mu_strategy": "adaptive",
                    **ACCEPTABLE}
        N = self.knots
        return {"print_time": False, "structure_detection": "manual", "N": N, "nx": [self.nx] * (N + 1),
                "nu": [self.nu] * N + [0], "ng": self.stage_constraints,
                "fatrop": {"print_level": 0, "max_iter": max_iter, "tol": 1e-6, "mu_init": FATROP_MU_INIT}}

    # --- layout -----------------------------------------------------------------------------

    def pack(self, q, v, a, T, phi: float = 0.0) -> np.ndarray:
        """Decision vector from (N+1, nv) ``q``, ``v``, (N, nv) ``a`` (or ``u``), ``T`` and ``φ``,
        stage by stage: ``(q_k, v_k, T, φ, a_k)`` for ``k < N``, then ``(q_N, v_N, T, φ)``."""
        N = self.knots
        q, v, a = (np.asarray(y, float) for y in (q, v, a))
        states = np.hstack([q, v, np.full((N + 1, 1), float(T)), np.full((N + 1, 1), float(phi))])
        return np.concatenate([np.hstack([states[:N], a.reshape(N, self.nu)]).ravel(), states[N]])

    def unpack(self, x: np.ndarray):
        """``(q, v, a, T)`` of a decision vector (`pack`'s layout)."""
        N, nv, nx = self.knots, self.nv, self.nx
        stages = np.asarray(x[:N * (nx + self.nu)]).reshape(N, nx + self.nu)
        states = np.vstack([stages[:, :nx], x[N * (nx + self.nu):]])
        return states[:, :nv], states[:, nv:2 * nv], stages[:, nx:], float(states[-1, 2 * nv])

    def _with_azimuth(self, x: np.ndarray, phi: float) -> np.ndarray:
        """``x`` with ``φ`` set at every stage."""
        N, width = self.knots, self.nx + self.nu
        x = np.array(x, float)
        x[2 * self.nv + 1:N * width:width] = phi
        x[-1] = phi
        return x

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

    def _failure(self, status, stats) -> str:
        """Why the solver stopped without a solution, in words."""
        if self.solver_name == "ipopt":
            return f"IPOPT {status}"
        return f"Fatrop stopped with return flag {status} after {int(stats.get('iter_count', -1))} iterations"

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
        phi, phi_range = self._azimuth(x0, functional, goal)
        x0 = self._with_azimuth(x0, phi)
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
        success = status in OK_STATUSES if self.solver_name == "ipopt" else bool(stats.get("success"))
        return OCPResult(
            t=np.linspace(0.0, T, self.knots + 1), q=q, qdot=v, u=np.asarray(u).reshape(self.knots, self.nv), T=T,
            C_u=C_u.item(), C_qdot=C_qdot.item(), total=float(sol["f"]), success=success,
            status="ok" if success else f"infeasible: {self._failure(status, stats)}", solve_time=elapsed,
            iterations=int(stats.get("iter_count", -1)), x=x,
        )
