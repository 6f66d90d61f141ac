"""A planned strategy as the tool motion the simulator follows: joint trajectory → tool poses.

The planner's trajectory ends at the goal instant ``T`` with the functional part at the contact
point moving at the planned tool velocity. The simulator takes a `Demonstration` (tool pose in
the task frame over time), so the plan is converted in three pieces:

1. **Approach** ``0 ≤ t ≤ T``: the joint path is the C² cubic spline through the knots'
   positions, clamped to the start and strike velocities (`toolphys.sim.joint_reference.joint_spline`:
   the reference the co-simulated controller tracks; a knot's planned velocity is its interval's
   mean), sampled at ``rate`` and at every knot; the tool pose is the VKC's forward kinematics of its
   ``tool`` frame, ``ᵂT_tool(q(t))``, taken to the task frame: ``ᵀT_tool = (ᵂT_T)⁻¹ ᵂT_tool``
   (``ᵂT_T = robot.workspace.task_to_world``).
2. **Follow-through** ``T < t ≤ T + t_f``: the tool keeps its orientation ``R_N`` and translates
   along the planned functional-point velocity ``v_N = J_f(q_N) q̇_N`` (task frame), decelerating
   as the second half of a minimum-jerk move, as the shipped demonstrations do::

       p(t) = p_N + v̂ D (2σ(½ + ½τ) − 1),   τ = (t − T)/t_f,   t_f = 15 D / (8 |v_N|),
       σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵

   so the speed at ``T`` is exactly ``|v_N|`` and the tool stops after ``D``: the distance along
   ``v̂`` at which the functional centre reaches the table plane (``z = 0``), or
   ``follow_through`` (m) when the velocity does not point down. A plan ending at rest (the
   kinematic baseline) has no follow-through.
3. **Hold**: the last pose for ``hold`` seconds, so the simulated window is covered.

The demonstration's ``meta["t_contact"]`` (the simulator starts ``lead_time`` before it) is the
first sample at which the tool comes within ``contact_margin`` of the target's bounding box
(tool surface points: its vertices and seeded samples on its faces), ``T`` when it never does.
"""

from __future__ import annotations

import numpy as np

from toolphys.assets.types import Demonstration
from toolphys.errors import EvaluationError
from toolphys.sim.joint_reference import joint_spline

__all__ = ["strategy_motion", "follow_through_profile", "first_contact_time", "strategy_vkc"]

#: below this speed (m/s) a plan is taken to end at rest: no follow-through
REST_SPEED = 1e-6
#: points sampled on the tool's faces for the contact search (besides its vertices)
SURFACE_SAMPLES = 2000


def strategy_vkc(strategy):
    """The strategy's VKC, rebuilt from its names when it was not kept (loaded or shipped back)."""
    if strategy.vkc is not None:
        return strategy.vkc
    from toolphys.assets import load_robot, load_tool
    from toolphys.plan.vkc import build_vkc

    return build_vkc(load_robot(strategy.robot), load_tool(strategy.tool), strategy.affordance,
                     strategy.functional, strategy.grasp_roll)


def follow_through_profile(tau_time, speed: float, distance: float) -> np.ndarray:
    """Distance travelled (m) ``D (2σ(½ + ½τ) − 1)``, ``τ = t/t_f``, ``t_f = 15D/(8·speed)``.

    Starts at ``speed`` (m/s), ends at rest after ``distance`` (m); constant beyond ``t_f``.
    """
    if not (speed > 0 and distance > 0):
        raise EvaluationError(f"follow-through needs a positive speed and distance, got {speed} m/s and {distance} m")
    t_f = 15.0 * distance / (8.0 * speed)
    tau = np.clip(0.5 + 0.5 * np.asarray(tau_time, float) / t_f, 0.5, 1.0)
    sigma = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    return distance * (2.0 * sigma - 1.0)


def _tool_points(tool) -> np.ndarray:
    import trimesh

    mesh = tool.mesh
    samples, _ = trimesh.sample.sample_surface(mesh, SURFACE_SAMPLES, seed=0)
    return np.vstack([np.asarray(mesh.vertices, float), samples])


def first_contact_time(t, position, rotation, tool, target, margin: float) -> float | None:
    """First time (s) the tool comes within ``margin`` (m) of the target's bounding box, or None.

    ``position`` (n, 3) and ``rotation`` (n, 3, 3) are the tool's poses in the task frame; the
    distance of a point ``p`` to the box of centre ``c`` and half-extents ``e`` is
    ``|max(|p − c| − e, 0)|``. The box contains the target, so this is never later than the
    first time the tool comes within ``margin`` of the target itself.
    """
    vertices = np.asarray(target.vertices, float)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo) + margin
    points = _tool_points(tool)
    for i in range(len(t)):
        world = points @ rotation[i].T + position[i]
        outside = np.maximum(np.abs(world - centre) - half, 0.0)
        if np.any(np.all(outside == 0.0, axis=1)):
            return float(t[i])
    return None


def _quaternions(R: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    xyzw = Rotation.from_matrix(R).as_quat()
    wxyz = xyzw[:, [3, 0, 1, 2]]
    # one hemisphere along the path, so that interpolation between samples takes the short arc
    for i in range(1, len(wxyz)):
        if wxyz[i] @ wxyz[i - 1] < 0:
            wxyz[i] = -wxyz[i]
    return wxyz


def strategy_motion(strategy, *, target=None, vkc=None, workspace=None, rate: float = 1000.0,
                    follow_through: float = 0.03, hold: float = 0.25, contact_margin: float = 0.002,
                    name: str | None = None) -> Demonstration:
    """The tool motion of a planned strategy, in the task frame (module docstring).

    Parameters
    ----------
    strategy : `toolphys.plan.Strategy` with status ``ok`` and a trajectory of ≥ 2 knots.
    target : the task's `Target` (task frame), used for the contact time; None: ``T``.
    vkc : the strategy's VKC (default ``strategy.vkc``, rebuilt from the names when None).
    workspace : where the task frame sits in the robot's world (default the robot's).
    rate : samples per second of the approach (Hz).
    follow_through : distance (m) of the follow-through when the velocity does not point down.
    hold : seconds the last pose is held.  contact_margin : see `first_contact_time` (m).
    name : the demonstration's name (default ``plan-ROBOT-TOOL-AFFORDANCE-FUNCTIONAL``).

    Returns
    -------
    Demonstration with ``meta``: ``t_contact``, ``t_goal`` (``T``, s), ``contact_point`` and
    ``v_tool`` (planned functional centre and its velocity at ``T``, task frame), ``reaches_target``,
    ``strategy`` (robot, tool, parts, roll, goal mode, status).

    Raises
    ------
    EvaluationError : a strategy whose status is not ``ok`` or whose trajectory is empty.
    """
    import pinocchio as pin

    if not strategy.ok:
        raise EvaluationError(
            f"strategy {strategy.robot}/{strategy.tool} ({strategy.affordance} → {strategy.functional}) is not "
            f"executable: status '{strategy.status}'"
        )
    tr = strategy.trajectory
    t_knots = np.asarray(tr["t"], float)
    if t_knots.size < 2:
        raise EvaluationError(f"strategy {strategy.robot}/{strategy.tool}: its trajectory has {t_knots.size} knots, needs ≥ 2")
    if not (rate > 0 and hold >= 0 and follow_through > 0 and contact_margin >= 0):
        raise EvaluationError(
            f"strategy_motion: rate {rate} Hz, follow_through {follow_through} m must be > 0; hold {hold} s, "
            f"contact_margin {contact_margin} m must be >= 0"
        )
    vkc = vkc or strategy_vkc(strategy)
    workspace = workspace or vkc.robot.workspace
    task_T_world = np.linalg.inv(workspace.task_to_world)
    R_tw, p_tw = task_T_world[:3, :3], task_T_world[:3, 3]
    model = vkc.model
    data = model.createData()
    tool_id, fun_id = model.getFrameId(vkc.tool_frame), model.getFrameId(vkc.functional_frame)

    T0, T = float(t_knots[0]), float(t_knots[-1])
    n = max(int(np.ceil((T - T0) * rate)), 1)
    grid = np.linspace(T0, T, n + 1)
    near = np.abs(grid[:, None] - t_knots[None, :]).min(axis=1) < 1e-9
    t = np.union1d(grid[~near], t_knots)  # every knot is a sample
    q = joint_spline(t_knots, tr["q"], tr["qdot"])(t)
    position, rotation = np.empty((len(t), 3)), np.empty((len(t), 3, 3))
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(model, data, qi)
        M = data.oMf[tool_id]
        rotation[i] = R_tw @ M.rotation
        position[i] = R_tw @ M.translation + p_tw
    q_N, v_N = np.asarray(tr["q"][-1], float), np.asarray(tr["qdot"][-1], float)
    pin.forwardKinematics(model, data, q_N, v_N)
    pin.updateFramePlacements(model, data)
    functional = R_tw @ data.oMf[fun_id].translation + p_tw
    v_tool = R_tw @ pin.getFrameVelocity(model, data, fun_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
    speed = float(np.linalg.norm(v_tool))

    t_parts, p_parts, R_parts = [t], [position], [rotation]
    if speed > REST_SPEED:
        direction = v_tool / speed
        distance = functional[2] / -direction[2] if direction[2] < -0.1 and functional[2] > 0 else follow_through
        t_f = 15.0 * distance / (8.0 * speed)
        m = max(int(np.ceil(t_f * rate)), 1)
        t_after = T + np.linspace(0.0, t_f, m + 1)[1:]
        travelled = follow_through_profile(t_after - T, speed, distance)
        t_parts.append(t_after)
        p_parts.append(position[-1] + travelled[:, None] * direction)
        R_parts.append(np.repeat(rotation[-1:], m, axis=0))
    if hold > 0:
        end = t_parts[-1][-1]
        m = max(int(np.ceil(hold * rate)), 1)
        t_parts.append(end + np.linspace(0.0, hold, m + 1)[1:])
        p_parts.append(np.repeat(p_parts[-1][-1:], m, axis=0))
        R_parts.append(np.repeat(R_parts[-1][-1:], m, axis=0))
    t_all, p_all, R_all = np.concatenate(t_parts), np.concatenate(p_parts), np.concatenate(R_parts)

    t_contact = None if target is None else first_contact_time(t_all, p_all, R_all, vkc.tool, target, contact_margin)
    meta = {
        "t_contact": T if t_contact is None else t_contact,
        "t_goal": T,
        "reaches_target": t_contact is not None,
        "contact_point": functional.tolist(),
        "v_tool": v_tool.tolist(),
        "strike_speed": speed,
        "strategy": {"robot": strategy.robot, "tool": strategy.tool, "affordance": strategy.affordance,
                     "functional": strategy.functional, "grasp_roll": float(strategy.grasp_roll),
                     "goal_mode": strategy.goal_mode, "status": strategy.status},
    }
    return Demonstration(
        name=name or f"plan-{strategy.robot}-{strategy.tool}-{strategy.affordance}-{strategy.functional}",
        tool=strategy.tool,
        target=getattr(target, "name", "") if target is not None else "",
        t=t_all - T0,
        position=p_all,
        quaternion=_quaternions(R_all),
        affordance_part=strategy.affordance,
        functional_part=strategy.functional,
        meta={**meta, "t_contact": meta["t_contact"] - T0, "t_goal": T - T0},
    )
