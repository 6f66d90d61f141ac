"""CasADi functions of a robot holding a *parametric* tool, shared by IK and optimal control.

A grasp changes only two things in the chain: the tool body on the end-effector joint and the
placement of the functional frame on that joint. Both enter here as parameters, so one set of
functions (and one NLP built from them) serves every (affordance, functional, roll) combination:

* ``payload`` (10,): ``[m, c_x, c_y, c_z, I_xx, I_yy, I_zz, I_xy, I_xz, I_yz]`` of the tool in the
  joint frame (kg, m, kg m²), as `toolphys.plan.vkc.VKC.payload_values` gives it;
* ``functional`` (12,): the joint ← functional placement, rotation column-major then
  translation, as `functional_values` gives it;
* ``box`` (24,): the corners of the tool's box aligned with the striking part, joint frame (m),
  corner by corner, as `toolphys.plan.vkc.VKC.box_values` gives it.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from toolphys.plan.dynamics import Dynamics, Payload

__all__ = ["Chain", "functional_values"]


def functional_values(vkc) -> np.ndarray:
    """The (12,) parameter vector of ``vkc``'s functional frame (R column-major, then p)."""
    T = vkc.joint_T_functional
    return np.concatenate([T[:3, :3].reshape(-1, order="F"), T[:3, 3]])


class Chain:
    """Parametric kinematics and dynamics of ``robot`` with a tool on its end-effector joint.

    Attributes (all ``casadi.Function``)
    ------------------------------------
    functional_pose : ``(q, functional) → (p_f, n_f)``: world position (m) and outward normal
        (z axis) of the functional frame.
    functional_jacobian : ``(q, functional) → J`` (3×nv): ``ṗ_f = J q̇`` (m/s per rad/s).
    ee_position : ``q → p_ee`` (m), the end-effector (gripper) origin.
    box_heights : ``(q, box) → z`` (8,): world heights of the tool's box corners (m),
        ``z_i = p_j,z + (R_j c_i)_z`` with ``(R_j, p_j)`` the joint's world placement.
    rnea : ``(q, v, a, payload) → τ``;  aba : ``(q, v, τ, payload) → a``.
    mobility : ``(q, functional, payload, d) → μ = d̂ᵀ J M⁻¹ Jᵀ d̂`` (1/kg), ``d̂ = d/|d|``: the
        inverse of the effective mass at the functional frame along ``d``
        (`toolphys.plan.operational_inertia`), tool included; ``M⁻¹ Jᵀ d̂`` is the difference of
        two articulated-body solves at zero velocity, under ``Jᵀ d̂`` and under no torque, in which
        gravity cancels.
    """

    def __init__(self, robot):
        self.robot = robot
        self.dynamics = Dynamics(robot.model)
        self.nv = self.dynamics.nv
        dyn = self.dynamics
        self.joint, R_ee, p_ee = dyn.frame_offset(robot.ee_frame)
        q = ca.SX.sym("q", self.nv)
        v, a = ca.SX.sym("v", self.nv), ca.SX.sym("a", self.nv)
        functional = ca.SX.sym("functional", 12)
        payload = ca.SX.sym("payload", 10)
        R_f = ca.reshape(functional[0:9], 3, 3)
        p_f = functional[9:12]
        p, R = dyn.placement_expr(q, self.joint, R_f, p_f)
        self.functional_pose = ca.Function("functional_pose", [q, functional], [p, R[:, 2]])
        J = dyn.jacobian_expr(q, self.joint, p_f)[0:3, :]
        self.functional_jacobian = ca.Function("functional_jacobian", [q, functional], [J])
        pe, _ = dyn.placement_expr(q, self.joint, ca.DM(R_ee), ca.DM(p_ee))
        self.ee_position = ca.Function("ee_position", [q], [pe])
        box = ca.SX.sym("box", 24)
        p_j, R_j = dyn.placement_expr(q, self.joint, ca.DM.eye(3), ca.DM.zeros(3))
        self.box_heights = ca.Function("box_heights", [q, box], [(p_j[2] + R_j[2, :] @ ca.reshape(box, 3, 8)).T])
        body = self._payload(payload)
        self.rnea = ca.Function("rnea_payload", [q, v, a, payload], [dyn.rnea_expr(q, v, a, body)])
        self.aba = ca.Function("aba_payload", [q, v, a, payload], [dyn.aba_expr(q, v, a, body)])
        d = ca.SX.sym("d", 3)
        u = d / ca.norm_2(d)
        zero = ca.SX.zeros(self.nv)
        x = dyn.aba_expr(q, zero, J.T @ u, body) - dyn.aba_expr(q, zero, zero, body)
        self.mobility = ca.Function("mobility", [q, functional, payload, d], [u.T @ (J @ x)])

    def _payload(self, w) -> Payload:
        inertia = ca.vertcat(
            ca.horzcat(w[4], w[7], w[8]),
            ca.horzcat(w[7], w[5], w[9]),
            ca.horzcat(w[8], w[9], w[6]),
        )
        return Payload(joint=self.joint, mass=w[0], com=w[1:4], inertia=inertia)
