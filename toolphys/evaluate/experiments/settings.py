"""Sizes of the experiments (full or quick) and the strike goal they plan for.

The full sizes follow the paper: every part of a tool as grasp and as striking part, four grasp
rolls, 40 knots, twelve objects, 50 trials per robot and planner of 200 steps on the 1229-vertex
walnut with fracture parameters randomised by ±10 %, and Fig. 4's 20 cheapest strategies executed
on that walnut (beyond the paper). The quick sizes keep every experiment and
every comparison but search fewer parts and rolls and run fewer, shorter trials on the coarse
walnut, and rank ten of the twelve objects (not the knife and the screwdriver), so that all five
finish in minutes.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from toolphys.errors import ConfigError

__all__ = ["ExperimentSize", "strike_goal", "candidate_parts", "target_top", "batch_subfolder", "DEFAULT_STRIKE_SPEED",
           "GOAL_SOURCES"]

#: m/s: the middle of the shipped walnut demonstrations' "cracked" band (1.5–3.5 m/s), used
#: when no learned goal is given
DEFAULT_STRIKE_SPEED = 2.5
#: where the walnut experiments' goal comes from (`ExperimentSize.goal`)
GOAL_SOURCES = ("learned", "default")


@dataclass(frozen=True)
class ExperimentSize:
    """How big a run of the experiments is.

    rolls : grasp rolls tried (rad).  max_parts : parts of a tool tried as grasp and as striking
    part (the largest by area, always with the person's parts), None for all.  knots : OCP
    intervals.  trials : Table I trials per robot and planner.  steps : simulated steps per
    trial.  target : the walnut mesh simulated.  variation : Table I's trial variation
    (`toolphys.evaluate.variation`: ``"default"``, the pre-registered file; a path; None: every
    trial the nominal scene).  robust, robust_top : Table I's "ours, robust" planner executes
    the ``robust_top`` cheapest of our strategies ``robust`` times each and keeps the most
    successful (`toolphys.evaluate.robust_ranking`).
    tools : the objects of Fig. 7.  robots : the robots of Fig. 6a, 7 and Table I.  verified :
    Fig. 4's cheapest strategies executed on the walnut (target, steps as above).  goal :
    ``"learned"`` (each task's PRG goal, learned from its shipped dataset,
    `toolphys.evaluate.experiments.learned_goal`) or ``"default"`` (the fixed goals, `strike_goal`:
    the ablation).  compile :
    solve compiled C (`toolphys.plan.compiled`: about 5x faster per solve after a one-off build
    of tens of seconds per robot, knots and goal mode, cached on disk).
    """

    rolls: tuple = (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)
    max_parts: int | None = None
    knots: int = 40
    trials: int = 50
    steps: int = 200
    target: str = "walnut"
    variation: str | None = "default"
    robust: int = 5
    robust_top: int = 5
    tools: tuple = ("axe", "frying_pan", "hammer", "knife", "mallet", "mug", "pliers", "rock", "screwdriver",
                    "spatula", "toy_duck", "wrench")
    robots: tuple = ("baxter_right", "ur5")
    verified: int = 20
    goal: str = "learned"
    compile: bool = True

    def __post_init__(self):
        if not self.rolls:
            raise ConfigError("ExperimentSize: rolls must name at least one grasp roll (rad)")
        if self.max_parts is not None and self.max_parts < 2:
            raise ConfigError(f"ExperimentSize: max_parts must be None or at least 2, got {self.max_parts}")
        for name in ("knots", "trials", "steps", "robust", "robust_top"):
            if int(getattr(self, name)) < 1:
                raise ConfigError(f"ExperimentSize: {name} must be at least 1, got {getattr(self, name)}")
        if self.goal not in GOAL_SOURCES:
            raise ConfigError(f"ExperimentSize: goal must be one of {', '.join(GOAL_SOURCES)}, got {self.goal!r}")
        if int(self.verified) < 0:
            raise ConfigError(f"ExperimentSize: verified must be at least 0, got {self.verified}")

    @classmethod
    def full(cls) -> ExperimentSize:
        """The paper's sizes."""
        return cls()

    @classmethod
    def quick(cls) -> ExperimentSize:
        """Every experiment at a size that runs in minutes (three parts per tool, coarse walnut,
        short trials), with the full run's four grasp rolls: the right hand's power grip on the
        hammer's handle is 3π/2 (Fig. 4's person), and the UR5's cheapest face strike (Table I's
        ours) is at π."""
        return cls(max_parts=3, knots=40, trials=4, steps=45, target="walnut_coarse", verified=6, robust=2, robust_top=2,
                   tools=("axe", "frying_pan", "hammer", "mallet", "mug", "pliers", "rock", "spatula", "toy_duck",
                          "wrench"))

    def to_dict(self) -> dict:
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


def batch_subfolder(out, *names: str):
    """``out/names…``, the folder of one of an experiment's batches; None (a temporary folder,
    `toolphys.batch.batch_folder`) when the experiment has no ``out``."""
    from pathlib import Path

    return None if out is None else Path(out).joinpath(*names)


def candidate_parts(tool, max_parts: int | None) -> list[str]:
    """Names of the parts tried: all, or the ``max_parts`` largest by area with the person's
    grasp and strike parts always among them (in the tool's part order)."""
    names = [p.name for p in tool.parts]
    if max_parts is None or max_parts >= len(names):
        return names
    keep = {n for n in (tool.human_grasp, tool.human_strike) if n is not None}
    for p in sorted(tool.parts, key=lambda p: (-p.area, p.index)):
        if len(keep) >= max_parts:
            break
        keep.add(p.name)
    return [n for n in names if n in keep]


def target_top(target) -> float:
    """Height (m) of the target's surface above the task-frame origin (its top centre)."""
    from toolphys.assets.demo_generator import surface_top

    return surface_top(np.asarray(target.vertices, float), np.asarray(target.surface), 0.0, 0.0)


def strike_goal(robot, target, *, speed: float = DEFAULT_STRIKE_SPEED, d_tool: float = 0.0, v_tool=None, meta=None,
                learned=None):
    """The goal of striking a target's top centre: contact point ``ᵂT_T (0, 0, z_top)`` (world),
    ``v_tool`` (default straight down at ``speed`` m/s), ``d_tool`` (rad); with ``learned`` (a
    `GoalSpec` learned in the task frame) that goal's direction, angle, quantity, value and
    tolerance at this robot's contact point: a learned goal carries across robots."""
    import dataclasses

    from toolphys.goal import GoalSpec

    contact = robot.workspace.target_position + np.array([0.0, 0.0, target_top(target)])
    if learned is not None:
        return dataclasses.replace(learned, contact_point=contact, meta={**learned.meta, **dict(meta or {})})
    v = np.array([0.0, 0.0, -float(speed)]) if v_tool is None else np.asarray(v_tool, float)
    return GoalSpec(contact, v, d_tool, meta=dict(meta or {}))
