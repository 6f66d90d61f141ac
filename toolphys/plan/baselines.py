"""Baselines the optimal strategies are compared with (paper §IV-B and §IV-C).

* `mimic_human` — the robot uses the person's parts (the demonstration's, else the tool's
  ``human_grasp`` / ``human_strike``) and tracks the observed tool pose trajectory by IK up to the
  contact, then the trajectory is *retimed* — slowed by the least factor ``α ≥ 1`` — until it
  respects the robot's speed and torque limits. Its cost uses the planner's formula with the
  torques from RNEA: ``C_u = Σ h uᵀW_u u``, ``C_q̇ = Σ h q̇ᵀW_q̇ q̇``, plus ``T``. A tracked path
  on which a corner of the tool's box (`toolphys.plan.tool_box`) passes below the table is
  infeasible: a person's path moved onto the robot's target may start lower than the table.
* `kinematic_planner` — the paper's kinematic baseline: the functional part's centre to the
  contact point with its normal along gravity (IK), reached by a straight joint-space line with a
  cubic rest-to-rest time law at the fastest duration the speed and torque limits allow; there is
  no velocity goal, so the tool arrives at rest.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from toolphys.errors import PlanningError
from toolphys.plan.chain import functional_values
from toolphys.plan.ik import IPOPT_QUIET
from toolphys.plan.interrupt import solve_interruptibly
from toolphys.plan.planner import Planner, limit_violations
from toolphys.plan.strategy import Strategy
from toolphys.plan.vkc import build_vkc

__all__ = ["mimic_human", "kinematic_planner", "retime", "trajectory_cost"]


def trajectory_cost(t, qdot, u, W_qdot, W_u) -> dict:
    """``C_u = Σ_k h_k u_kᵀW_u u_k``, ``C_qdot = Σ_k h_k q̇_{k+1}ᵀW_q̇ q̇_{k+1}``, ``T``, total."""
    h = np.diff(t)
    C_u = float(np.sum(h * np.sum(W_u * u**2, axis=1)))
    C_qdot = float(np.sum(h * np.sum(W_qdot * qdot[1:] ** 2, axis=1)))
    T = float(t[-1] - t[0])
    return {"C_u": C_u, "C_qdot": C_qdot, "T": T, "total": C_u + C_qdot + T}


def _torques(vkc, q, qdot, t) -> np.ndarray:
    """RNEA torques of the transcription's scheme: ``a_k = (q̇_{k+1} − q̇_k) / h_k`` at ``(q_k, q̇_k)``."""
    import pinocchio as pin

    model, data = vkc.model, vkc.model.createData()
    a = np.diff(qdot, axis=0) / np.diff(t)[:, None]
    return np.array([pin.rnea(model, data, q[k], qdot[k], a[k]) for k in range(len(a))])


def retime(vkc, q, t, *, max_factor: float = 50.0):
    """Slow ``q(t)`` by the least ``α ≥ 1`` (t → α t) so that speeds and torques are within limits.

    Velocities are the backward differences ``q̇_{k+1} = (q_{k+1} − q_k)/h_k`` (``q̇_0 = 0``), so
    speeds scale by ``1/α``; torques are recomputed with RNEA, bisecting on ``α``.

    Returns
    -------
    t, qdot, u, alpha : the retimed knots, velocities, torques and the factor.
    """
    robot = vkc.robot

    def profile(alpha):
        ts = t[0] + alpha * (t - t[0])
        qdot = np.vstack([np.zeros(q.shape[1]), np.diff(q, axis=0) / np.diff(ts)[:, None]])
        return ts, qdot, _torques(vkc, q, qdot, ts)

    def ok(alpha):
        ts, qdot, u = profile(alpha)
        return not limit_violations(robot, q, qdot, u)

    lo = 1.0
    if ok(lo):
        return (*profile(lo), lo)
    hi = 2.0
    while not ok(hi):
        hi *= 2.0
        if hi > max_factor:
            raise PlanningError(f"cannot retime within limits: slowed {max_factor:g}x and still over a limit")
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return (*profile(hi), hi)


class _PoseIK:
    """IK for the full tool pose: ``min |p − p_d|² + w |R − R_d|²_F + ε |q − q_prev|²``."""

    def __init__(self, chain, rotation_weight: float = 0.05, smoothing: float = 1e-4):
        robot = chain.robot
        q = ca.SX.sym("q", chain.nv)
        T_tool = ca.SX.sym("T_tool", 12)
        target = ca.SX.sym("target", 12)
        q_prev = ca.SX.sym("q_prev", chain.nv)
        p, R = chain.dynamics.placement_expr(q, chain.joint, ca.reshape(T_tool[0:9], 3, 3), T_tool[9:12])
        Rd, pd = ca.reshape(target[0:9], 3, 3), target[9:12]
        f = ca.sumsqr(p - pd) + rotation_weight * ca.sumsqr(R - Rd) + smoothing * ca.sumsqr(q - q_prev)
        self.pose = ca.Function("tool_pose", [q, T_tool], [p, R])
        self.solver = ca.nlpsol("pose_ik", "ipopt", {"x": q, "f": f, "p": ca.vertcat(T_tool, target, q_prev)},
                                {**IPOPT_QUIET, "ipopt.max_iter": 100})
        self.lbx, self.ubx = robot.q_min, robot.q_max

    def solve(self, T_tool, pose, q_prev):
        target = np.concatenate([pose[:3, :3].reshape(-1, order="F"), pose[:3, 3]])
        sol = solve_interruptibly(self.solver, x0=q_prev, p=np.r_[T_tool, target, q_prev], lbx=self.lbx,
                                  ubx=self.ubx)
        return np.array(sol["x"]).ravel()


def _quat_to_matrix(qw, qx, qy, qz) -> np.ndarray:
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ])


def _strategy(robot, tool, vkc, mode, t, q, qdot, u, goal, planner, status, meta):
    ocp = planner.ocp("two_step")
    cost = trajectory_cost(t, qdot, u, ocp.W_qdot, ocp.W_u)
    return Strategy(robot=robot.name, tool=tool.name, affordance=vkc.affordance.name, functional=vkc.functional.name,
                    grasp_roll=vkc.grasp_roll, goal_mode=mode, trajectory={"t": t, "q": q, "qdot": qdot, "u": u},
                    cost=cost, status=status, goal=goal, vkc=vkc, meta=meta)


def _timed_strategy(robot, tool, vkc, mode, q, t, goal, planner, meta, status="ok") -> Strategy:
    """The joint path ``q`` at times ``t`` retimed to the limits (`retime`) with ``status``; when
    no slowing brings it within them, an infeasible strategy at its own timing, with the reason."""
    try:
        t_r, qdot, u, alpha = retime(vkc, q, t)
    except PlanningError as exc:
        qdot = np.vstack([np.zeros(robot.dof), np.diff(q, axis=0) / np.diff(t)[:, None]])
        return _strategy(robot, tool, vkc, mode, t, q, qdot, _torques(vkc, q, qdot, t), goal, planner,
                         f"infeasible: {exc}", meta)
    return _strategy(robot, tool, vkc, mode, t_r, q, qdot, u, goal, planner, status, {**meta, "retime_factor": alpha})


def mimic_human(robot, tool, demo, *, goal=None, grasp_roll: float = 0.0, knots: int = 40,
                planner: Planner | None = None, max_tracking_error: float = 0.02) -> Strategy:
    """Track a demonstration with the person's parts (see module docstring).

    Parameters
    ----------
    robot, tool : `Robot`, `Tool`.  demo : `toolphys.assets.types.Demonstration` (task frame).
    goal : if given, the demonstration is translated so that its contact lands on
        ``goal.contact_point``; else it is placed by ``robot.workspace.task_to_world``.
    grasp_roll : rad.  knots : samples of the tracked trajectory up to the contact.
    max_tracking_error : tool-position error (m) above which the strategy is invalid.
    """
    affordance = demo.affordance_part or tool.human_grasp
    functional = demo.functional_part or tool.human_strike
    if affordance is None or functional is None:
        raise PlanningError(f"demonstration '{demo.name}' and tool '{tool.name}' name no grasp/strike parts to mimic")
    planner = planner or Planner(robot, knots=knots)
    vkc = build_vkc(robot, tool, affordance, functional, grasp_roll)
    t_contact = float(demo.meta.get("t_contact", demo.t[-1]))
    t = np.linspace(demo.t[0], t_contact, knots + 1)
    pos = np.column_stack([np.interp(t, demo.t, demo.position[:, i]) for i in range(3)])
    quat = np.column_stack([np.interp(t, demo.t, demo.quaternion[:, i]) for i in range(4)])
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    world = robot.workspace.task_to_world.copy()
    if goal is not None:
        R_c = _quat_to_matrix(*quat[-1])
        contact_task = pos[-1] + R_c @ vkc.functional.center
        world[:3, 3] = goal.contact_point - contact_task
    poses = []
    for p, qq in zip(pos, quat, strict=True):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = _quat_to_matrix(*qq), p
        poses.append(world @ T)
    ik = _PoseIK(planner.chain)
    T_tool = np.concatenate([vkc.joint_T_tool[:3, :3].reshape(-1, order="F"), vkc.joint_T_tool[:3, 3]])
    best, q_prev = None, None
    for seed_q in planner.ik.seeds(6, 0):
        q_first = ik.solve(T_tool, poses[0], seed_q)
        err = np.linalg.norm(np.array(ik.pose(q_first, T_tool)[0]).ravel() - poses[0][:3, 3])
        if best is None or err < best:
            best, q_prev = err, q_first
    qs = []
    for pose in poses:
        q_prev = ik.solve(T_tool, pose, q_prev)
        qs.append(q_prev)
    q = np.array(qs)
    errors = [np.linalg.norm(np.array(ik.pose(qk, T_tool)[0]).ravel() - pose[:3, 3]) for qk, pose in zip(q, poses, strict=True)]
    tracking = float(max(errors))
    box = vkc.box_values()
    clearance = min(float(np.min(np.array(planner.chain.box_heights(qk, box)))) for qk in q) - robot.workspace.table_height
    status = "ok"
    if tracking > max_tracking_error:
        status = f"infeasible: the robot tracks the demonstration only to {tracking:.3f} m (limit {max_tracking_error} m)"
    elif clearance < 0.0:
        status = f"infeasible: the mimicked tool path passes {-clearance:.3f} m below the table (the tool's box)"
    return _timed_strategy(robot, tool, vkc, "mimic", q, t - t[0], goal, planner,
                           {"demo": demo.name, "tracking_error": tracking}, status)


def kinematic_planner(robot, tool, contact_point, *, affordance=None, functional=None, grasp_roll: float = 0.0,
                      knots: int = 40, planner: Planner | None = None, seed: int = 0) -> Strategy:
    """The kinematic baseline (see module docstring): no velocity goal, normal along gravity.

    ``contact_point`` (3,) is the world point the functional centre must reach (the target's top).
    """
    from toolphys.goal import GoalSpec

    affordance = affordance or tool.human_grasp
    functional = functional or tool.human_strike
    planner = planner or Planner(robot, knots=knots)
    vkc = build_vkc(robot, tool, affordance, functional, grasp_roll)
    down = GoalSpec(contact_point, planner.chain.dynamics.gravity / np.linalg.norm(planner.chain.dynamics.gravity), 0.0)
    ik = planner.ik.solve(functional_values(vkc), vkc.box_values(), down, n_seeds=planner.ik_seeds, seed=seed)
    if not np.isfinite(ik.position_error):
        empty = np.zeros((0, robot.dof))
        return Strategy(robot=robot.name, tool=tool.name, affordance=vkc.affordance.name, functional=vkc.functional.name,
                        grasp_roll=grasp_roll, goal_mode="kinematic",
                        trajectory={"t": np.zeros(0), "q": empty, "qdot": empty, "u": empty},
                        cost={"C_u": np.nan, "C_qdot": np.nan, "T": np.nan, "total": np.nan},
                        status=ik.message, goal=None, vkc=vkc)
    s = np.linspace(0.0, 1.0, knots + 1)[:, None]
    q = robot.q0 + (ik.q - robot.q0) * (3 * s**2 - 2 * s**3)
    # fastest cubic within the speed limits: peak speed 1.5 |Δq| / T
    T = max(1.5 * float(np.max(np.abs(ik.q - robot.q0) / robot.v_max)), 1e-3)
    goal = GoalSpec(contact_point, down.v_tool, 0.0, meta={"kinematic": "no velocity goal"})
    return _timed_strategy(robot, tool, vkc, "kinematic", q, np.linspace(0.0, T, knots + 1), goal, planner, {})
