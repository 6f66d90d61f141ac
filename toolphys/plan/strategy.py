"""`Strategy`: one way of using a tool — grasp part, striking part, roll and trajectory (DESIGN §3).

Saved as two files side by side: ``<stem>.json`` (robot, tool, parts, roll, goal mode, cost,
status, goal) and ``<stem>.parquet`` (the trajectory: one row per knot, columns ``t``,
``q_i``, ``qdot_i`` and ``u_i``; ``u`` is held over each interval, so its last row is empty).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from toolphys.errors import PlanningError
from toolphys.json_file import read_json_file

__all__ = ["Strategy", "strategy_files"]


@dataclass
class Strategy:
    """A planned tool use.

    Attributes
    ----------
    robot, tool, affordance, functional : names.  grasp_roll : rad.
    goal_mode : ``"two_step"``, ``"in_ocp"``, or a baseline's name (``"mimic"``, ``"kinematic"``).
    trajectory : ``{"t": (N+1,), "q": (N+1, nv), "qdot": (N+1, nv), "u": (N, nv)}`` (s, rad, rad/s, N m).
    cost : ``{"C_u", "C_qdot", "T", "total"}`` (see `toolphys.plan.ocp`).
    status : ``"ok"`` or why the strategy is invalid.
    goal : the `GoalSpec` planned for (None for the kinematic baseline's own goal).
    vkc : the `VKC` it was planned with (not saved; `load` rebuilds it when given the robot and
        tool, else it is None).
    meta : solver details (transcription, knots, iterations, solve time).
    """

    robot: str
    tool: str
    affordance: str
    functional: str
    grasp_roll: float
    goal_mode: str
    trajectory: dict
    cost: dict
    status: str
    goal: object = None
    vkc: object = field(default=None, repr=False, compare=False)
    meta: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def total(self) -> float:
        """Total cost, +inf for an invalid strategy (so that sorting puts it last)."""
        return float(self.cost.get("total", math.inf)) if self.ok else math.inf

    def row(self) -> dict:
        """One row of a search table."""
        return {
            "robot": self.robot, "tool": self.tool, "affordance": self.affordance, "functional": self.functional,
            "grasp_roll": float(self.grasp_roll), "goal_mode": self.goal_mode, "status": self.status,
            "C_u": float(self.cost.get("C_u", math.nan)), "C_qdot": float(self.cost.get("C_qdot", math.nan)),
            "T": float(self.cost.get("T", math.nan)), "total": float(self.cost.get("total", math.nan)),
            "solve_time": float(self.meta.get("solve_time", math.nan)),
            "effective_mass": float(self.meta.get("effective_mass", math.nan)),
            "strike_speed": float(self.meta.get("strike_speed", math.nan)),
            "delivered": float(self.meta.get("delivered", math.nan)),
        }

    def save(self, path) -> Path:
        """Write ``<stem>.json`` and ``<stem>.parquet``; return the JSON's path.

        Parameters
        ----------
        path : the stem, or either file's path: only a ``.json`` or ``.parquet`` suffix is
            stripped, so ``p2__p6__0.785398`` keeps its digits.
        """
        import polars as pl

        js, pq = strategy_files(path)
        js.parent.mkdir(parents=True, exist_ok=True)
        tr = self.trajectory
        columns = {"t": np.asarray(tr["t"], float)}
        n = columns["t"].shape[0]
        q = np.asarray(tr["q"], float)
        dof = q.shape[1] if q.ndim == 2 else 0
        for key in ("q", "qdot", "u"):
            values = np.asarray(tr[key], float).reshape(-1, dof) if dof else np.zeros((0, 0))
            if key == "u":
                values = np.vstack([values, np.full((n - values.shape[0], values.shape[1]), np.nan)])
            for i in range(values.shape[1]):
                columns[f"{key}_{i}"] = values[:, i]
        pl.DataFrame(columns).write_parquet(pq)
        js.write_text(json.dumps(self._description(), indent=2, default=float))
        return js

    def _description(self) -> dict:
        """Everything but the trajectory and the VKC, as JSON values."""
        return {
            "robot": self.robot, "tool": self.tool, "affordance": self.affordance, "functional": self.functional,
            "grasp_roll": self.grasp_roll, "goal_mode": self.goal_mode, "cost": self.cost, "status": self.status,
            "goal": None if self.goal is None else self.goal.to_dict(), "meta": self.meta,
        }

    def to_dict(self) -> dict:
        """The strategy as JSON values, trajectory included (floats exact through ``json``), without
        its VKC; `from_dict` reads it back."""
        q = np.asarray(self.trajectory["q"], float)
        trajectory = {key: np.asarray(self.trajectory[key], float).tolist() for key in ("t", "q", "qdot", "u")}
        return {**self._description(), "dof": int(q.shape[1]) if q.ndim == 2 else 0, "trajectory": trajectory}

    @classmethod
    def from_dict(cls, data: dict, source: str = "strategy") -> Strategy:
        """The strategy `to_dict` wrote; `PlanningError` naming ``source`` when a field is missing."""
        missing = sorted({"robot", "tool", "affordance", "functional", "grasp_roll", "goal_mode", "cost", "status",
                          "dof", "trajectory"} - set(data))
        if missing:
            raise PlanningError(f"{source} is not a strategy: it lacks {', '.join(missing)}")
        dof = int(data["dof"])
        trajectory = {"t": np.asarray(data["trajectory"]["t"], float)}
        for key in ("q", "qdot", "u"):
            trajectory[key] = np.asarray(data["trajectory"][key], float).reshape(-1, dof)
        return cls._from_description(data, trajectory, source)

    @classmethod
    def _from_description(cls, meta: dict, trajectory: dict, source: str, vkc=None) -> Strategy:
        from toolphys.goal import GoalSpec

        goal = None if meta.get("goal") is None else GoalSpec.from_dict(meta["goal"], source=source)
        return cls(
            robot=meta["robot"], tool=meta["tool"], affordance=meta["affordance"], functional=meta["functional"],
            grasp_roll=float(meta["grasp_roll"]), goal_mode=meta["goal_mode"], trajectory=trajectory,
            cost=meta["cost"], status=meta["status"], goal=goal, vkc=vkc, meta=meta.get("meta", {}),
        )

    @classmethod
    def load(cls, path, *, robot=None, tool=None) -> Strategy:
        """Read a strategy written by `save`; `PlanningError` naming the missing or bad file.

        Parameters
        ----------
        path : the stem, or either file's path (only a ``.json`` or ``.parquet`` suffix is
            stripped, as in `save`).
        robot, tool : `Robot` / `Tool` objects, or names for `toolphys.assets.load_robot` /
            `load_tool`. With both, the VKC is rebuilt from the saved parts and roll
            (`toolphys.plan.build_vkc`); a robot or tool other than the saved one is a
            `PlanningError`.
        """
        import polars as pl

        js, pq = strategy_files(path)
        for f in (js, pq):
            if not f.is_file():
                raise PlanningError(f"strategy file {f} does not exist (a strategy is a .json and a .parquet)")
        meta = read_json_file(js, "strategy file", PlanningError)
        table = pl.read_parquet(pq)
        nv = sum(1 for c in table.columns if c.startswith("q_"))
        q = np.column_stack([table[f"q_{i}"].to_numpy() for i in range(nv)])
        qdot = np.column_stack([table[f"qdot_{i}"].to_numpy() for i in range(nv)])
        u = np.column_stack([table[f"u_{i}"].to_numpy() for i in range(nv)])[:-1]
        vkc = None
        if robot is not None and tool is not None:
            vkc = _rebuild_vkc(meta, robot, tool, js)
        trajectory = {"t": table["t"].to_numpy(), "q": q, "qdot": qdot, "u": u}
        return cls._from_description(meta, trajectory, str(js), vkc)


def strategy_files(path) -> tuple[Path, Path]:
    """The ``(<stem>.json, <stem>.parquet)`` of a strategy saved at ``path`` (see `Strategy.save`)."""
    path = Path(path)
    stem = path.with_suffix("") if path.suffix in (".json", ".parquet") else path
    return stem.with_name(f"{stem.name}.json"), stem.with_name(f"{stem.name}.parquet")


def _rebuild_vkc(meta: dict, robot, tool, source: Path):
    """The VKC of a saved strategy from its robot and tool (objects or names)."""
    from toolphys.assets import load_robot, load_tool
    from toolphys.plan.vkc import build_vkc

    robot = load_robot(robot) if isinstance(robot, str) else robot
    tool = load_tool(tool) if isinstance(tool, str) else tool
    for label, given in (("robot", robot.name), ("tool", tool.name)):
        if given != meta[label]:
            raise PlanningError(f"strategy {source} was planned for {label} {meta[label]!r}, not {given!r}")
    return build_vkc(robot, tool, meta["affordance"], meta["functional"], float(meta["grasp_roll"]))
