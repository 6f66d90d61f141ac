"""The learned goal against the fixed goal, side by side: every reading from both reproductions."""

from types import SimpleNamespace

import polars as pl

from toolphys.evaluate.goal_ablation import ablation_section


def _results(rank, best, mimic, ranking, reached, successes):
    human = SimpleNamespace(human_rank=rank, valid=7, shown=pl.DataFrame({"affordance": ["p3"], "functional": ["p6"]}))
    costs = SimpleNamespace(table=pl.DataFrame({"robot": ["ur5", "ur5"], "planner": ["mimic", "best"],
                                                "total": [mimic, best]}))
    tools = SimpleNamespace(table=pl.DataFrame({"robot": ["ur5"] * 3, "tool": ranking,
                                                "status": ["ok" if t in reached else "infeasible" for t in ranking]}),
                            ranking=lambda robot: ranking)
    table = SimpleNamespace(table=pl.DataFrame({"robot": ["ur5"], "planner": ["in_ocp"], "successes": [successes],
                                                "trials": [50]}))
    return {"human_strategies": human, "mimic_vs_best": costs, "unconventional_tools": tools, "success_rates": table}


def test_each_reading_shows_the_learned_and_the_fixed_goal():
    learned = _results(2, 1.25, 1.5, ["hammer", "rock", "toy_duck"], {"hammer", "rock"}, 31)
    fixed = _results(None, 1.0, 1.75, ["toy_duck", "hammer", "rock"], {"toy_duck", "hammer", "rock"}, 44)
    text = "\n".join(ablation_section(learned, fixed))
    assert "| learned | 3 of 7 | 7 | p3, p6 |" in text and "| fixed | none valid | 7 | p3, p6 |" in text
    assert "| ur5 | best | 1.25 | 1 |" in text and "| ur5 | mimic | 1.5 | 1.75 |" in text
    assert "| ur5 | learned | hammer < rock < toy_duck | hammer, rock |" in text
    assert "| ur5 | fixed | toy_duck < hammer < rock | toy_duck, hammer, rock |" in text
    assert "| ur5 | in_ocp | 31/50 | 44/50 |" in text


def test_an_experiment_missing_on_either_side_is_left_out():
    learned = _results(0, 1.0, 1.0, ["hammer", "rock", "mug"], {"hammer"}, 1)
    text = "\n".join(ablation_section(learned, {"success_rates": learned["success_rates"]}))
    assert "Table I" in text and "Fig. 4" not in text and "Fig. 6a" not in text and "Fig. 7" not in text
