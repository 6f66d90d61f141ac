"""The robot in the loop: an arm co-simulated with the FEM trial, holding the tool by the grip spring.

Without an arm the grip spring pulls the tool toward a prescribed pose (`toolphys.sim.grip`).
With an `ArmDrive` the spring's other end is the arm's *anchor* (the grasped tool's frame on the
gripper, `ArmDynamics`), and the arm feels the spring's reaction. Each FEM step ``[tₙ, tₙ₊₁]``
(length h) is a staggered pair:

1. **Arm**, in ``substeps`` substeps of ``h/substeps``: the tracking controller's torque
   (`TrackingController`, its own period and latency) and the grasp's reaction wrench act on the
   arm (`ArmDynamics.step`, ABA). The reaction is the spring between the anchor and the tool's
   pose predicted as ``qₙ + (t − tₙ) q̇ₙ``, so the arm feels its own motion against the spring in
   every substep (the stiff part of the coupling is resolved at the substep).
2. **FEM**: the grip pulls the tool toward the anchor's pose at ``tₙ₊₁`` (`advance` returns it
   with ``q̇* = (q*ₙ₊₁ − q*ₙ)/h``), implicitly with contact, as without an arm.
3. **Impulse matching** (`after_step`): the tool received ``h f(qₙ₊₁, q̇ₙ₊₁, q*ₙ₊₁, q̇*)`` from
   the grip; the arm is given the difference between minus that and what it received in step 1,
   as an impulse at the anchor (`ArmDynamics.apply_impulse`). Over the trial the grasp's impulses
   on arm and tool are then equal and opposite, so the momentum of arm + tool + target changes
   only by gravity, the table and the base's reaction (through the joints).

The arm's and the FEM's frames differ by the task frame's origin (``task_origin``, world ← task a
pure translation, `toolphys.assets.types.Workspace`). Gravity acts on the tool (the arm carries its
weight through the spring), so a scene with an arm needs ``grip_holds_weight = False``.

Columns added to each table row: ``arm.q.<joint>``, ``arm.qdot.<joint>``, ``arm.tau.<joint>``
(rad, rad/s, N m: the torque applied at the step's end), ``arm.tracking_error`` (rad, ‖q* ⊖ q‖), ``arm.saturated`` (1 when a joint's torque is at its limit),
``grasp.force.x|y|z`` and ``grasp.torque.x|y|z`` (the grasp's wrench on the tool over the step,
N and N m about the tool-frame origin, task frame), ``grasp.deflection`` (m, the distance of
the tool's centre of mass from where the anchor holds it).

A grasp whose force exceeds ``slip_force`` has slipped: `GraspSlipError` (a `SimulationError`)
naming the step's force and the limit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from toolphys.errors import SimulationError
from toolphys.sim.affine_tool import AffineTool
from toolphys.sim.affine_tool import pose_to_q as _pose_to_q

__all__ = ["ArmDrive", "ArmSetup", "GraspSlipError"]


class GraspSlipError(SimulationError):
    """The grasp spring's force exceeded what the grasp can hold: the tool slipped."""


@dataclass
class ArmSetup:
    """What `toolphys.sim.simulate` needs to put an arm into a trial.

    grasp_stiffness : k of the grip spring (N/m).  grasp_damping : its c (N s/m).
    build : ``(t0, dt) ↦ ArmDrive``: the arm at the trial's start time t0 (s), for FEM steps dt (s).
    meta : what the trace records about the arm and its controller.
    """

    grasp_stiffness: float
    grasp_damping: float
    build: Callable[[float, float], ArmDrive]
    meta: dict = field(default_factory=dict)


class ArmDrive:
    """An arm holding the scene's tool (module docstring).

    Parameters
    ----------
    arm : `toolphys.sim.arm_dynamics.ArmDynamics` at its start state (the anchor's frame is the tool frame).
    controller : `toolphys.sim.tracking_controller.TrackingController`.
    task_origin : (3,) world position of the task frame's origin (m).
    substeps : arm substeps per FEM step.  slip_force : grasp force limit (N).
    chain_effective_mass : ``f(q, d) → kg``, the effective mass of the arm-and-tool chain at the
        tool's functional point along the world direction ``d`` at the arm's joints ``q``
        (`toolphys.plan.effective_mass` of the VKC); None: the drive reports none.
    """

    def __init__(self, arm, controller, task_origin, *, substeps: int = 10, slip_force: float = np.inf,
                 chain_effective_mass=None):
        if int(substeps) < 1:
            raise SimulationError(f"arm drive: substeps must be ≥ 1, got {substeps}")
        self.arm = arm
        self.controller = controller
        self.task_origin = np.asarray(task_origin, float)
        self.substeps = int(substeps)
        self.slip_force = float(slip_force)
        self.joint_names = [str(n) for n in arm.model.names[1:]]
        self.chain_effective_mass = chain_effective_mass
        self._received = None

    @property
    def strike_mass(self):
        """``f(sim, d) → kg`` for `toolphys.sim.property_observer.PropertyObserver`: the chain's
        effective mass at the arm's present joints (task-frame axes are the world's), or None."""
        if self.chain_effective_mass is None:
            return None
        return lambda sim, direction: self.chain_effective_mass(self.arm.q, direction)

    def anchor_q(self) -> np.ndarray:
        """The anchor's pose as affine DOF in the task frame (12,)."""
        R, p = self.arm.anchor_pose()
        return _pose_to_q(R, p - self.task_origin)

    def anchor_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The anchor's affine DOF in the task frame and their rates, ``(q, q̇)`` (12,) each."""
        R, p, v, w = self.arm.anchor_motion()
        return _pose_to_q(R, p - self.task_origin), AffineTool.rates(R, v, w)

    def tool_start(self, tool, stiffness: float, gravity) -> tuple[np.ndarray, np.ndarray]:
        """``(q0, q̇0)``: the tool's affine DOF and rates at the start, where the anchor holds it
        with the grasp spring already carrying the tool's weight and inertia: the anchor's pose
        translated by ``−m (a_c − g) / k`` (it lags the anchor as a loaded spring does; ``a_c`` the
        arm's acceleration of the tool's centre of mass, k the grasp stiffness), so that the spring
        does not ring from a sudden load when the trial starts."""
        q0, qdot0 = self.anchor_state()
        a_c = self.arm.anchor_point_acceleration(tool.center_of_mass)
        q0[:3] -= tool.mass * (a_c - np.asarray(gravity, float)) / stiffness
        return q0, qdot0

    def _grasp_wrench_on_tool(self, grip, q_tool, qdot_tool, q_anchor, qdot_anchor):
        f = grip.generalised_force(q_tool, qdot_tool, q_anchor, qdot_anchor)
        return AffineTool.wrench(f, q_tool)

    def advance(self, sim) -> tuple[np.ndarray, np.ndarray]:
        """Step 1 of the module docstring over ``[sim.time, sim.time + h]``; returns the grip's
        ``(q*ₙ₊₁, q̇*)`` for the FEM step."""
        h = sim.settings.dt
        dt = h / self.substeps
        grip = sim.scene.grip
        q_n, qdot_n = sim.q, sim.qdot
        start = self.anchor_q()
        received_force, received_torque = np.zeros(3), np.zeros(3)  # on the arm, torque about the world origin
        for s in range(self.substeps):
            t = sim.time + s * dt
            q_tool = q_n + (s * dt) * qdot_n
            F, T = self._grasp_wrench_on_tool(grip, q_tool, qdot_n, *self.anchor_state())
            point = q_tool[:3] + self.task_origin
            self.arm.step(dt, self.controller.torque(t, self.arm.q, self.arm.v), -F, -T, point)
            received_force -= dt * F
            received_torque -= dt * (T + np.cross(point, F))
        self._received = (received_force, received_torque)
        q_target = self.anchor_q()
        return q_target, (q_target - start) / h

    def after_step(self, sim, q_target, qdot_target) -> dict:
        """Step 3 of the module docstring, after the FEM step; returns the row's arm and grasp columns."""
        h = sim.settings.dt
        F, T = self._grasp_wrench_on_tool(sim.scene.grip, sim.q, sim.qdot, q_target, qdot_target)
        point = sim.q[:3] + self.task_origin
        force_error = -h * F - self._received[0]
        torque_error = -h * (T + np.cross(point, F)) - self._received[1]
        self.arm.apply_impulse(force_error, torque_error - np.cross(point, force_error), point)
        magnitude = float(np.linalg.norm(F))
        if magnitude > self.slip_force:
            raise GraspSlipError(
                f"grasp slipped: the grasp force reached {magnitude:.1f} N, above the {self.slip_force:.1f} N it can hold"
            )
        return self.columns(sim, F, T)

    def columns(self, sim, force, torque) -> dict:
        """The row's ``arm.*`` and ``grasp.*`` entries (module docstring)."""
        tool = sim.tool
        arm = self.arm
        row = {}
        applied = self.controller.applied
        for name, q, v, tau in zip(self.joint_names, arm.q, arm.v, applied, strict=True):
            row[f"arm.q.{name}"] = float(q)
            row[f"arm.qdot.{name}"] = float(v)
            row[f"arm.tau.{name}"] = float(tau)
        row["arm.tracking_error"] = arm.distance_to(self.controller.reference(sim.time)[0])
        row["arm.saturated"] = float(np.any(np.abs(applied) >= self.controller.tau_max))
        for axis, f, t in zip("xyz", force, torque, strict=True):
            row[f"grasp.force.{axis}"] = float(f)
            row[f"grasp.torque.{axis}"] = float(t)
        anchor = self.anchor_q()
        held = anchor[:3] + anchor[3:].reshape(3, 3) @ tool.center_of_mass
        com = sim.q[:3] + sim.q[3:].reshape(3, 3) @ tool.center_of_mass
        row["grasp.deflection"] = float(np.linalg.norm(com - held))
        return row
