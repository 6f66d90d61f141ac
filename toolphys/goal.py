"""`GoalSpec`: the value learning produces and planning consumes (DESIGN §3).

A goal is where the tool meets the target and how: the contact point ``p_g`` (m, world frame),
the tool velocity at contact ``v_tool`` (m/s, world frame) and ``d_tool``, the angle (rad) between
the functional part's outward normal ``n_f`` and ``v_tool``, so that
``cos d_tool = n_f · v_tool / |v_tool|``.

**The quantity delivered.** A goal asks for one Action-level quantity at contact (issue 21):

* ``action.velocity`` (m/s, the plain form): the speed ``|v_tool|`` itself;
* ``action.momentum`` (N s): ``p* = m_eff s``;
* ``action.kinetic_energy`` (J): ``E* = ½ m_eff s²``;

with ``s`` the speed along ``v̂ = v_tool / |v_tool|`` and ``m_eff`` the effective mass of
whatever strikes, along ``v̂`` at the contact point (`toolphys.plan.effective_mass` for a robot's
chain). ``v_tool`` then gives the direction only, and the speed a strike needs follows from the
mass behind it (:meth:`GoalSpec.speed_at`)::

    s = a · μ^b,   μ = 1 / m_eff (1/kg):   velocity a = v*, b = 0;
                                           momentum a = p*, b = 1;   energy a = √(2E*), b = ½

so a grasp with less mass behind the contact must strike faster. ``tolerance`` is the relative
spread within which the delivered quantity meets the goal (from the mixture's conditional spread
when the goal is learned; ``0``: exactly); the planner aims at ``value`` itself.

``max_part_area`` (m², optional) bounds the striking part: a pressure needs the force through a
small enough area, so the planner rules out a part whose patch (``Part.area``) is larger
("kinetic energy ≥ E* along −z through a part of area ≤ A").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from toolphys.errors import PlanningError
from toolphys.json_file import read_json_file, write_json_file

__all__ = ["GoalSpec", "GOAL_QUANTITIES"]

#: quantity -> (unit, exponent b of the speed law ``s = a μ^b``)
GOAL_QUANTITIES = {"action.velocity": ("m/s", 0.0), "action.momentum": ("N s", 1.0),
                   "action.kinetic_energy": ("J", 0.5)}


def _vector3(value, name: str, source: str) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float).reshape(3)
    except (TypeError, ValueError) as exc:
        raise PlanningError(f"{source}: field '{name}' must be 3 numbers, got {value!r}") from exc
    if not np.all(np.isfinite(v)):
        raise PlanningError(f"{source}: field '{name}' must be finite, got {v.tolist()}")
    return v


@dataclass(frozen=True)
class GoalSpec:
    """Contact point (m), tool velocity at contact (m/s), normal–velocity angle (rad), and the
    quantity delivered at contact with its value and relative tolerance (module docstring).

    ``value`` is ``|v_tool|`` for the velocity form (given or not) and is required for the others.
    """

    contact_point: np.ndarray
    v_tool: np.ndarray
    d_tool: float = 0.0
    meta: dict = field(default_factory=dict, compare=False)
    quantity: str = "action.velocity"
    value: float | None = None
    tolerance: float = 0.0
    max_part_area: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "contact_point", _vector3(self.contact_point, "contact_point", "GoalSpec"))
        object.__setattr__(self, "v_tool", _vector3(self.v_tool, "v_tool", "GoalSpec"))
        d = float(self.d_tool)
        if not (0.0 <= d <= math.pi):
            raise PlanningError(f"GoalSpec: field 'd_tool' must lie in [0, pi] rad, got {d}")
        object.__setattr__(self, "d_tool", d)
        if self.quantity not in GOAL_QUANTITIES:
            raise PlanningError(
                f"GoalSpec: the planner cannot express a goal on {self.quantity!r}; expressible quantities: "
                f"{', '.join(GOAL_QUANTITIES)}"
            )
        speed = float(np.linalg.norm(self.v_tool))
        if self.quantity == "action.velocity":
            if self.value is not None and not math.isclose(float(self.value), speed, rel_tol=1e-9):
                raise PlanningError(f"GoalSpec: a velocity goal's value is the speed |v_tool| = {speed} m/s, got {self.value!r}")
            object.__setattr__(self, "value", speed)
        elif self.value is None:
            raise PlanningError(f"GoalSpec: a goal on {self.quantity} needs its value ({self.unit})")
        value = float(self.value)
        if not (math.isfinite(value) and value > 0.0):
            raise PlanningError(f"GoalSpec: value of {self.quantity} must be a positive number ({self.unit}), got {self.value!r}")
        object.__setattr__(self, "value", value)
        if not (math.isfinite(float(self.tolerance)) and float(self.tolerance) >= 0.0):
            raise PlanningError(f"GoalSpec: tolerance must be a relative spread ≥ 0, got {self.tolerance!r}")
        object.__setattr__(self, "tolerance", float(self.tolerance))
        if self.max_part_area is not None:
            area = float(self.max_part_area)
            if not (math.isfinite(area) and area > 0.0):
                raise PlanningError(f"GoalSpec: max_part_area must be a positive area (m²) or None, got {self.max_part_area!r}")
            object.__setattr__(self, "max_part_area", area)

    @property
    def unit(self) -> str:
        """The unit string of ``quantity``."""
        return GOAL_QUANTITIES[self.quantity][0]

    @property
    def direction(self) -> np.ndarray:
        """The unit strike direction ``v̂ = v_tool / |v_tool|``; `PlanningError` when ``v_tool`` is zero."""
        norm = float(np.linalg.norm(self.v_tool))
        if norm <= 0.0:
            raise PlanningError("GoalSpec.v_tool must be non-zero to define the strike direction (d_tool is measured from it)")
        return self.v_tool / norm

    @property
    def speed_law(self) -> tuple[float, float]:
        """``(a, b)`` of the speed the goal needs, ``s = a μ^b`` with ``μ = 1/m_eff`` (module docstring)."""
        b = GOAL_QUANTITIES[self.quantity][1]
        a = math.sqrt(2.0 * self.value) if b == 0.5 else self.value
        return a, b

    @property
    def speed(self) -> float:
        """Tool speed at contact |v_tool| (m/s): for the velocity form the goal's speed, for the
        others the nominal speed ``v_tool`` was stored with (use :meth:`speed_at`)."""
        return float(np.linalg.norm(self.v_tool))

    def speed_at(self, effective_mass: float) -> float:
        """The speed (m/s) at which a strike with ``effective_mass`` (kg) behind the contact
        delivers the goal: ``v*``, ``p*/m_eff`` or ``√(2E*/m_eff)``."""
        m = float(effective_mass)
        if not m > 0.0:
            raise PlanningError(f"GoalSpec.speed_at: the effective mass must be positive (kg), got {effective_mass!r}")
        a, b = self.speed_law
        return a * m ** (-b) if math.isfinite(m) else (a if b == 0.0 else 0.0)

    def velocity_at(self, effective_mass: float) -> np.ndarray:
        """The tool velocity (m/s) that delivers the goal with ``effective_mass`` (kg): ``speed_at · v̂``."""
        return self.speed_at(effective_mass) * self.direction

    def delivered(self, effective_mass: float, speed: float) -> float:
        """The goal's quantity delivered by a strike at ``speed`` (m/s) with ``effective_mass``
        (kg): ``s``, ``m_eff s`` or ``½ m_eff s²`` in the goal's unit."""
        b = GOAL_QUANTITIES[self.quantity][1]
        if b == 0.0:
            return float(speed)
        return float(effective_mass) * float(speed) if b == 1.0 else 0.5 * float(effective_mass) * float(speed) ** 2

    def to_dict(self) -> dict:
        return {
            "contact_point": self.contact_point.tolist(),
            "v_tool": self.v_tool.tolist(),
            "d_tool": self.d_tool,
            "quantity": self.quantity,
            "value": self.value,
            "tolerance": self.tolerance,
            "max_part_area": self.max_part_area,
            "meta": self.meta,
        }

    @classmethod
    def from_dict(cls, data: dict, source: str = "GoalSpec") -> GoalSpec:
        if not isinstance(data, dict):
            raise PlanningError(f"{source}: expected a JSON object, got {type(data).__name__}")
        missing = [k for k in ("contact_point", "v_tool") if k not in data]
        if missing:
            raise PlanningError(
                f"{source}: missing field(s) {missing}; a goal needs contact_point, v_tool and d_tool"
            )
        return cls(
            contact_point=_vector3(data["contact_point"], "contact_point", source),
            v_tool=_vector3(data["v_tool"], "v_tool", source),
            d_tool=data.get("d_tool", 0.0),
            meta=dict(data.get("meta", {})),
            quantity=data.get("quantity", "action.velocity"),
            value=data.get("value"),
            tolerance=data.get("tolerance", 0.0),
            max_part_area=data.get("max_part_area"),
        )

    def save(self, path) -> Path:
        return write_json_file(path, self.to_dict())

    @classmethod
    def load(cls, path) -> GoalSpec:
        return cls.from_dict(read_json_file(path, "goal file", PlanningError), source=f"goal file {path}")
