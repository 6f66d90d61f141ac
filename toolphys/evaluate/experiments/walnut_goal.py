"""The goal the walnut experiments plan for: the walnut PRG's, learned from simulated
demonstrations (issue 21 §3), or the fixed strike goal as the ablation.

`walnut_goal(out, size)` runs the pipeline's first two steps (`toolphys.evaluate.pipeline`):
``size.demos`` shipped walnut demonstrations simulated on ``size.target`` for ``size.steps``
steps, IDSR on ``effect.broken_fraction`` and the goal of a cracked walnut sampled along the PRG
(`toolphys.evaluate.pipeline.learn_goal`): on the quantity the PRG's Action level reaches
(kinetic energy, momentum, else the velocity), at the walnut's top centre in the task frame.
Each robot's goal is that goal at its own contact point (`strike_goal` with ``learned``), so
Fig. 4, 6a, 7 and Table I plan for one learned goal. When learning cannot give a goal (no
cracked trial, nothing explains the effect), the experiments plan for the fixed strike goal and
the result says why.

The desired effect is a choice: the same PRG gives the goal of a smashed walnut too (the median
effect of the smashed trials, `toolphys.evaluate.pipeline.status_goal`), which the report shows
beside the cracked one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["WalnutGoal", "walnut_goal", "GOAL_SAMPLES", "GOAL_LEARN_TIME"]

#: goals drawn along the PRG and averaged (as the pipeline's default)
GOAL_SAMPLES = 50
#: seconds cap of one symbolic-regression search (as the pipeline's default)
GOAL_LEARN_TIME = 5.0


@dataclass
class WalnutGoal:
    """``goal``: the learned `GoalSpec` in the task frame, or None (``source`` then says why the
    fixed goal is used); ``laws``: the PRG's laws with units; ``effect``: the desired value of
    ``effect.broken_fraction``; ``trials``: demonstrations simulated; ``alternatives``: ``{status:
    (goal, desired effect)}`` of the other effects the PRG can aim for (a smashed walnut)."""

    goal: object
    source: str
    laws: dict
    effect: float | None
    trials: int
    alternatives: dict = field(default_factory=dict)

    def goal_for(self, robot, target):
        """This robot's goal at its contact point on ``target`` (the fixed one without a learned goal)."""
        from toolphys.evaluate.experiments.settings import strike_goal

        return strike_goal(robot, target, learned=self.goal, meta={"source": self.source})

    def describe(self) -> str:
        """One paragraph for the report."""
        if self.goal is None:
            return f"Goal: the fixed strike goal (2.5 m/s straight down): {self.source}."
        g = self.goal
        laws = "; ".join(f"`{law}`" for law in self.laws.values())
        others = "".join(f" For a {status} walnut (effect.broken_fraction = {effect:.4g}) the same PRG asks for "
                         f"{other.quantity} = {other.value:.4g} {other.unit} (± {100 * other.tolerance:.0f} %)."
                         for status, (other, effect) in self.alternatives.items())
        return (f"Goal: learned from {self.trials} simulated walnut demonstrations: {g.quantity} = {g.value:.4g} {g.unit} "
                f"(± {100 * g.tolerance:.0f} %, the mixture's spread) along {[round(float(x), 3) for x in g.direction]}, "
                f"d_tool {g.d_tool:.3f} rad, for effect.broken_fraction = {self.effect:.4g} (the cracked trials' median). "
                f"PRG laws: {laws}.{others}")


def walnut_goal(out, size, *, seed: int = 0, executor: str = "local", workers=None, address=None,
                progress: bool = True) -> WalnutGoal:
    """The walnut experiments' goal (module docstring) for an `ExperimentSize`; ``size.goal ==
    "default"`` gives the fixed goal without simulating anything."""
    import numpy as np
    import polars as pl

    from toolphys.assets import load_target
    from toolphys.errors import LearnError
    from toolphys.evaluate.experiments.settings import target_top
    from toolphys.evaluate.pipeline import learn_goal, simulate_demonstrations, status_goal

    if size.goal == "default":
        return WalnutGoal(None, "the ablation (--goal default)", {}, None, 0)
    frame, batch, _, _ = simulate_demonstrations(Path(out), target=size.target, steps=size.steps, demos=size.demos,
                                                 seed=seed, executor=executor, workers=workers, address=address,
                                                 progress=progress)
    contact = np.array([0.0, 0.0, target_top(load_target(size.target))])
    try:
        goal, prg, effect = learn_goal(frame, contact_point=contact, samples=GOAL_SAMPLES, seed=seed,
                                       max_time=GOAL_LEARN_TIME)
    except LearnError as exc:
        return WalnutGoal(None, f"learning gave no goal: {exc}", {}, None, batch.ok)
    laws = {name: law.with_units() for name, law in prg.expressions.items()}
    ok = frame.filter(pl.col("status") == "ok")
    alternatives = {}
    try:
        alternatives["smashed"] = status_goal(ok, prg, "smashed", contact_point=contact, samples=GOAL_SAMPLES, seed=seed)
    except LearnError:
        pass  # no smashed trial: nothing to show beside the cracked goal
    return WalnutGoal(goal, "learned", laws, effect, batch.ok, alternatives)
