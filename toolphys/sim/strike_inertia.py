"""The mass behind a strike: the effective mass of what holds and swings the tool (issue 21 §1).

The effective mass of a body at a point ``x`` along a unit direction ``d`` is the mass that an
impulse ``p d`` applied there sees: it changes the point's velocity along ``d`` by ``p / m_eff``.
For a free rigid body of mass ``M``, centre of mass ``c`` and inertia ``I_c`` about it, with
``r = x − c`` (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §11: the apparent inertia)::

    1 / m_eff = 1/M + (r × d)ᵀ I_c⁻¹ (r × d)        (1/kg)

so a strike on the centre of mass feels the whole mass and one far from it, across the lever,
much less (a uniform rod of mass ``m`` struck at its end feels ``m/4``).

**Hand-held.** A person's strike is modelled as the tool and the hand holding it as one rigid
body, free at the instant of contact: the hand a point mass at the grip (the centre of the part
held), de Leva's 0.61 % of the body mass (P. de Leva, "Adjustments to Zatsiorsky–Seluyanov's
segment inertia parameters", J. Biomech. 29(9):1223–1230, 1996, doi:10.1016/0021-9290(95)00178-6,
Table 4, males; 75 kg body: 0.46 kg). The forearm behind the wrist is left out: during the
milliseconds of an impact a relaxed wrist transmits little of it, so this is the lower estimate
(the arm's share is what the robot's chain adds, `toolphys.plan.effective_mass`).
"""

from __future__ import annotations

import numpy as np

from toolphys.assets.human_arm import DE_LEVA_MALE
from toolphys.errors import SimulationError

__all__ = ["rigid_effective_mass", "held_inertia", "HAND_MASS", "BODY_MASS"]

#: body mass of the person (kg), as `toolphys.assets.human_arm.build_human_arm`'s default
BODY_MASS = 75.0
#: mass of the hand holding a tool (kg): de Leva 1996, Table 4, males, 0.61 % of the body mass
HAND_MASS = DE_LEVA_MALE["hand"][0] * BODY_MASS


def rigid_effective_mass(mass: float, center_of_mass, inertia, point, direction) -> float:
    """``m_eff`` (kg) of a free rigid body at ``point`` along ``direction`` (module docstring).

    Parameters
    ----------
    mass : M (kg).  center_of_mass, point : (3,) positions in one frame (m).
    inertia : (3, 3) inertia about the centre of mass in that frame's axes (kg m²).
    direction : (3,) nonzero direction in that frame (any length).
    """
    d = np.asarray(direction, float)
    norm = float(np.linalg.norm(d))
    if not (mass > 0.0 and np.isfinite(norm) and norm > 0.0):
        raise SimulationError(f"effective mass: needs a positive mass and a nonzero direction, got {mass!r} and {d.tolist()}")
    arm = np.cross(np.asarray(point, float) - np.asarray(center_of_mass, float), d / norm)
    return 1.0 / (1.0 / float(mass) + float(arm @ np.linalg.solve(np.asarray(inertia, float), arm)))


def held_inertia(tool, grip_point, hand_mass: float = HAND_MASS) -> tuple[float, np.ndarray, np.ndarray]:
    """``(M, c, I_c)`` of the tool with the hand as a point mass at ``grip_point`` (tool frame, m):
    the combined mass (kg), centre of mass (m) and inertia about it (kg m², parallel axes)."""
    m_t, c_t = float(tool.mass), np.asarray(tool.center_of_mass, float)
    g = np.asarray(grip_point, float)
    M = m_t + float(hand_mass)
    c = (m_t * c_t + hand_mass * g) / M

    def shifted(m, offset):
        return m * (offset @ offset * np.eye(3) - np.outer(offset, offset))

    return M, c, np.asarray(tool.inertia, float) + shifted(m_t, c_t - c) + shifted(float(hand_mass), g - c)
