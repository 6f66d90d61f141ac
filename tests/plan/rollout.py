"""An independent check of planned torques: integrate them with pinocchio's ABA."""

import numpy as np
import pinocchio as pin


def aba_rollout(vkc, q0, t, u):
    """Integrate the torques with pinocchio.aba, the transcription's symplectic Euler scheme:
    ``v ← v + h·aba(q, v, u_k)``, ``q ← q + h·v``; returns the final ``(q, v)``."""
    model, data = vkc.model, vkc.model.createData()
    q, v = q0.copy(), np.zeros(model.nv)
    for k in range(len(u)):
        h = t[k + 1] - t[k]
        v = v + h * pin.aba(model, data, q, v, u[k])
        q = q + h * v
    return q, v


def functional_state(vkc, q, v):
    """The functional frame's world position, linear velocity and normal (its z axis) at
    ``(q, v)``, from pinocchio's kinematics and frame Jacobian."""
    model, data = vkc.model, vkc.model.createData()
    fid = model.getFrameId(vkc.functional_frame)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
    frame = data.oMf[fid]
    return frame.translation.copy(), J @ v, frame.rotation[:, 2].copy()
