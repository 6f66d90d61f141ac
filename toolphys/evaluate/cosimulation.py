"""A planned strategy's robot put into the trial: the arm that executes the plan, co-simulated.

`arm_setup` builds, for `toolphys.sim.simulate`, the robot of a strategy as the real one would
run the plan (`toolphys.sim.arm_drive`):

* **Reference** (`joint_reference`): the plan's knots, its torques as feed-forward, and after the
  planned strike the last planned configuration held at rest with the gravity torque of arm and
  tool (`pinocchio.rnea` of the VKC at ``q_N``, zero velocity and acceleration).
* **Controller** (`tracking_controller`): feed-forward + PD at the robot's control period and
  latency, gains by the inertia rule about the VKC's joint-space inertia at the plan's first knot
  (`toolphys.sim.tracking_controller.inertia_scaled_gains`), the robot's values from
  ``data/configs/controllers.toml`` (`toolphys.assets.controllers`), saturated at its torque limits.
* **Approach**: the FEM trial starts ``lead_time`` before contact, but the arm starts the plan at
  its first knot. Until the trial starts the arm swings in free space holding the tool rigidly
  (the VKC: arm + tool as one chain, no contact to resolve) under the same controller, substep
  by substep; the state it reaches is where the trial begins, so tracking errors of the swing
  arrive at the strike.
* **Trial**: the arm alone (the robot's model; the tool is the FEM's affine body, held by the grasp
  spring at the VKC's tool frame), ``substeps`` arm steps per FEM step. ``substeps = 10`` (0.1 ms
  at the tasks' 1 ms step) keeps ``ω Δt ≤ 0.3`` for the stiffest arm–grasp mode at hand (a 5e4 N/m
  grasp on a wrist link of ~0.2 kg, ω ≈ 500 rad/s; rotational modes of the lightest wrist about
  3000 rad/s), inside symplectic Euler's stability bound ``ω Δt < 2`` with margin.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from toolphys.errors import EvaluationError

__all__ = ["joint_reference", "tracking_controller", "arm_setup", "SUBSTEPS", "FEEDFORWARDS"]

#: the feed-forward torques a controller can add (`toolphys.sim.joint_reference`)
FEEDFORWARDS = ("inverse_dynamics", "planned")

#: arm substeps per FEM step (module docstring)
SUBSTEPS = 10


def joint_reference(strategy, vkc, feedforward: str = "inverse_dynamics"):
    """The strategy's plan as a `toolphys.sim.joint_reference.JointReference` (times from its
    first knot, the demonstration's clock), with the feed-forward ``"inverse_dynamics"`` (RNEA of
    the VKC, arm and tool, along the interpolant; the default) or ``"planned"`` (the plan's
    torques); `toolphys.sim.joint_reference` says why the default is the first."""
    import pinocchio as pin

    from toolphys.sim.joint_reference import JointReference

    tr = strategy.trajectory
    t = np.asarray(tr["t"], float)
    q = np.asarray(tr["q"], float)
    data = vkc.model.createData()
    zero = np.zeros(vkc.model.nv)
    hold = np.array(pin.rnea(vkc.model, data, q[-1], zero, zero))
    if feedforward not in FEEDFORWARDS:
        raise EvaluationError(f"feed-forward {feedforward!r} is not one of {list(FEEDFORWARDS)}")

    def inverse_dynamics(qi, vi, ai):
        return pin.rnea(vkc.model, data, qi, vi, ai)

    return JointReference(t - t[0], q, tr["qdot"], tr["u"], hold,
                          inverse_dynamics=inverse_dynamics if feedforward == "inverse_dynamics" else None)


def tracking_controller(vkc, reference, spec, *, start: float = 0.0, draw=None):
    """The robot's `toolphys.sim.tracking_controller.TrackingController` on ``reference``, from the
    `toolphys.assets.controllers.ControllerSpec` ``spec``; a `toolphys.evaluate.variation.VariationDraw`
    scales the gains by ``1 + gain_error``, adds its latency and its per-tick torque noise (SD
    ``torque_noise · τ_max``, seeded by ``draw.seed``)."""
    import pinocchio as pin

    from toolphys.sim.tracking_controller import TrackingController, inertia_scaled_gains

    data = vkc.model.createData()
    M = np.array(pin.crba(vkc.model, data, reference.q[0]))
    kp, kd = inertia_scaled_gains(np.triu(M) + np.triu(M, 1).T, spec.natural_frequency, spec.damping_ratio)
    gain = 1.0 if draw is None else 1.0 + draw.gain_error
    extra = 0.0 if draw is None else draw.latency
    noise = draw.torque_noise * np.asarray(vkc.robot.tau_max, float) if draw is not None and draw.torque_noise > 0 else None
    return TrackingController(vkc.robot.model, reference, gain * kp, gain * kd, vkc.robot.tau_max,
                              period=spec.period, latency=spec.latency + extra, start=start,
                              torque_noise=noise, seed=0 if draw is None else draw.seed)


def arm_setup(strategy, vkc, *, workspace=None, spec=None, substeps: int = SUBSTEPS, draw=None):
    """The `toolphys.sim.arm_drive.ArmSetup` of a strategy's robot (module docstring).

    Parameters
    ----------
    strategy : a `toolphys.plan.Strategy` with status ``ok``.  vkc : its VKC.
    workspace : where the task frame sits (default the robot's).
    spec : a `toolphys.assets.controllers.ControllerSpec` (default the robot's shipped one).
    substeps : arm steps per FEM step.
    draw : a `toolphys.evaluate.variation.VariationDraw`, or None (the nominal robot): besides
        the controller's errors (`tracking_controller`), the gripper holds the tool off the planned
        grasp by ``grasp_offset`` (affordance part's frame) and ``grasp_roll_error`` — the arm
        carries the tool where it really holds it, while its controller still follows the plan
        made for the planned grasp.
    """
    from toolphys.assets.controllers import load_controller
    from toolphys.plan.operational_inertia import effective_mass
    from toolphys.plan.vkc import build_vkc
    from toolphys.sim.arm_drive import ArmDrive, ArmSetup
    from toolphys.sim.arm_dynamics import ArmDynamics

    spec = spec or load_controller(strategy.robot)
    workspace = workspace or vkc.robot.workspace
    reference = joint_reference(strategy, vkc)
    held = vkc if draw is None else build_vkc(vkc.robot, vkc.tool, vkc.affordance, vkc.functional,
                                              vkc.grasp_roll + draw.grasp_roll_error, draw.grasp_offset)

    def build(t0: float, dt: float) -> ArmDrive:
        controller = tracking_controller(vkc, reference, spec, draw=draw)
        swing = ArmDynamics(held.model, held.joint, held.joint_T_tool, reference.q[0], reference.qdot[0])
        swing.follow(controller, 0.0, t0, dt / substeps)
        arm = ArmDynamics(held.robot.model, held.joint, held.joint_T_tool, swing.q, swing.v)
        return ArmDrive(arm, controller, workspace.target_position, substeps=substeps, slip_force=spec.slip_force,
                        chain_effective_mass=partial(effective_mass, held))

    return ArmSetup(grasp_stiffness=spec.grasp_stiffness, grasp_damping=spec.grasp_damping(vkc.tool.mass),
                    build=build, meta={"robot": strategy.robot, "controller": spec.to_dict(), "substeps": int(substeps),
                                       "task_origin": [float(v) for v in workspace.target_position],
                                       "feedforward": reference.feedforward})
