"""The experiments' goals (issue 21 §3): learned along the PRG on the quantity it reaches,
carried to every robot's contact point, or the fixed goal as the ablation."""

import numpy as np
import polars as pl
import pytest

from toolphys import ConfigError, load_robot, load_target
from toolphys.evaluate.experiments.learned_goal import LearnedGoal, fixed_goal, learned_goal
from toolphys.evaluate.experiments.settings import target_top
from toolphys.goal import GoalSpec


def _planted_strikes(n=120, seed=4):
    """Strikes by tools of different effective masses whose force, and so the share of broken
    faces, follows the kinetic energy delivered; the status rule of the walnut task labels them."""
    rng = np.random.default_rng(seed)
    mass, speed = rng.uniform(0.3, 3.0, n), rng.uniform(0.5, 4.0, n)
    energy = 0.5 * mass * speed**2
    force = 300.0 * np.sqrt(energy) * (1 + 0.01 * rng.standard_normal(n))
    broken = 2e-4 * force
    effect = np.where(broken < 0.02, "uncracked", np.where(broken < 0.15, "cracked", "smashed"))
    return pl.DataFrame({"status": ["ok"] * n, "effect": effect, "action.effective_mass": mass,
                         "action.velocity.z": -speed, "action.kinetic_energy": energy,
                         "simulation.contact_force": force, "effect.broken_fraction": broken})


def test_the_goal_is_learned_on_the_energy_the_prg_reaches():
    planted = _planted_strikes()
    learned = learned_goal("walnut", dataset=planted)
    assert learned.source == "learned", learned.source
    assert learned.trials == planted.height
    goal = learned.goal
    assert goal.quantity == "action.kinetic_energy" and goal.unit == "J"
    cracked = planted.filter(pl.col("effect") == "cracked")
    energy = cracked["action.kinetic_energy"].to_numpy()
    assert energy.min() <= goal.value <= energy.max()  # a cracking energy
    assert goal.contact_point.tolist() == [0.0, 0.0, pytest.approx(target_top(load_target("walnut")))]
    assert "action.kinetic_energy" in learned.describe() and "J" in learned.describe()
    smashed, desired = learned.alternatives["smashed"]  # the desired effect is a choice: a harder strike
    assert desired > learned.effect and smashed.value > goal.value
    assert f"For a smashed walnut (effect.broken_fraction = {desired:.4g})" in learned.describe()


def test_without_a_trial_of_the_desired_status_the_fixed_goal_is_used_and_says_why():
    uncracked = _planted_strikes().with_columns(pl.lit("uncracked").alias("effect"))
    learned = learned_goal("walnut", dataset=uncracked)
    assert learned.goal is None and "none of the 120 simulated trials is cracked" in learned.source


def test_a_learned_goal_carries_to_each_robots_contact_point():
    goal = GoalSpec([0.0, 0.0, 0.03], [0.0, 0.0, -1.0], 0.2, quantity="action.momentum", value=2.0, tolerance=0.1)
    walnut = load_target("walnut")
    for name in ("ur5", "baxter_right", "human_arm"):
        robot = load_robot(name)
        placed = LearnedGoal("walnut", goal, "learned", {}, 0.05, 40).goal_for(robot, walnut)
        np.testing.assert_allclose(placed.contact_point, robot.workspace.target_position + [0, 0, target_top(walnut)])
        assert (placed.quantity, placed.value, placed.tolerance, placed.d_tool) == ("action.momentum", 2.0, 0.1, 0.2)
        assert placed.meta["source"] == "learned"


def test_the_ablation_plans_for_the_fixed_goal():
    ablation = fixed_goal("walnut", "the ablation (--goal default)")
    fixed = ablation.goal_for(load_robot("ur5"), load_target("walnut"))
    assert (fixed.quantity, fixed.value) == ("action.velocity", 2.5)
    assert fixed.direction.tolist() == [0.0, 0.0, -1.0]
    assert ablation.describe() == "Goal of the walnut experiments: the fixed goal: the ablation (--goal default)."
    cut = fixed_goal("carrot", "x").goal_for(load_robot("ur5"), load_target("carrot"), speed=1.0)
    assert cut.v_tool.tolist() == [0.0, 0.0, -1.0]
    with pytest.raises(ConfigError, match="tasks with one: walnut, carrot"):
        learned_goal("mug")


def test_the_best_strategy_is_planned_for_each_effect_the_prg_can_aim_for():
    """A cracked and a smashed walnut: two goals from one PRG, each with its own best strategy,
    striking at the speed its energy asks of the mass behind the face."""
    import dataclasses
    import math

    from toolphys.evaluate.experiments.effect_choice import effect_choice, effect_choice_lines
    from toolphys.evaluate.experiments.settings import ExperimentSize

    learned = learned_goal("walnut", dataset=_planted_strikes())
    size = dataclasses.replace(ExperimentSize.quick(), max_parts=2, rolls=(0.0, 0.5 * math.pi), robots=("ur5",),
                               compile=False, knots=12)
    result = effect_choice(learned, size)
    table = result.table
    assert table["effect"].to_list() == ["cracked", "smashed"]
    assert table["value"].to_list() == [learned.goal.value, learned.alternatives["smashed"][0].value]
    valid = table.filter(pl.col("status") == "ok")
    for row in valid.iter_rows(named=True):
        assert row["strike_speed"] == pytest.approx(math.sqrt(2.0 * row["value"] / row["effective_mass"]), rel=1e-4)
    assert "## The desired effect is a choice" in effect_choice_lines(result)
    assert effect_choice(fixed_goal("walnut", "none"), size) is None and effect_choice_lines(None) == []
