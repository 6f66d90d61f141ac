"""The learned goal against the fixed goal, side by side (issue 21 §3): what planning for the
PRG's goal changes in each experiment.

`ablation_section(learned, fixed)` takes the results of two reproductions (``{experiment:
result}``, `toolphys.evaluate.experiments.reproduce`), one planned for the learned goals and one
for the fixed goals (``--goal default``), and writes one markdown table per reading:

* Fig. 4: the person's rank by planned cost among the valid strategies, and how many are valid;
* Fig. 6a: the best and the mimicked strategy's total cost per robot;
* Fig. 7: each robot's ranking of the objects, and which reach the goal at all;
* Table I: each planner's success rate per robot.

An experiment missing from either side is left out.
"""

from __future__ import annotations

__all__ = ["ablation_section"]


def _rank(r) -> str:
    return "none valid" if r.human_rank is None else f"{r.human_rank + 1} of {r.valid}"


def _costs(r) -> dict:
    return {(row["robot"], row["planner"]): row["total"] for row in r.table.iter_rows(named=True)}


def _reach(r, robot) -> str:
    rows = r.table.filter(r.table["robot"] == robot)
    return ", ".join(rows.filter(rows["status"] == "ok")["tool"].to_list()) or "none"


def _rates(r) -> dict:
    return {(row["robot"], row["planner"]): (row["successes"], row["trials"]) for row in r.table.iter_rows(named=True)}


def _table(header: list[str], rows: list[list]) -> list[str]:
    from toolphys.evaluate.report import _cell

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_cell(v) if isinstance(v, float) else str(v) for v in row) + " |" for row in rows]
    return lines


def ablation_section(learned: dict, fixed: dict) -> list[str]:
    """Markdown lines comparing the two reproductions' results (module docstring)."""
    lines = ["## The learned goal against the fixed goal", "",
             "The same experiments planned for the fixed goals (`--goal default`: 2.5 m/s straight down on the walnut, "
             "1 m/s on the carrot) beside the learned goals above.", ""]
    both = {key for key in learned if key in fixed}
    if "human_strategies" in both:
        a, b = learned["human_strategies"], fixed["human_strategies"]
        lines += ["Fig. 4, the person's rank by planned cost:", "",
                  *_table(["goal", "person's rank", "valid strategies", "cheapest (grasp, strike)"],
                          [[name, _rank(r), r.valid, f"{r.shown['affordance'][0]}, {r.shown['functional'][0]}"
                            if r.shown.height else "none"] for name, r in (("learned", a), ("fixed", b))]), ""]
    if "mimic_vs_best" in both:
        a, b = _costs(learned["mimic_vs_best"]), _costs(fixed["mimic_vs_best"])
        lines += ["Fig. 6a, total cost:", "",
                  *_table(["robot", "planner", "learned goal", "fixed goal"],
                          [[robot, planner, a[(robot, planner)], b.get((robot, planner), float("nan"))]
                           for robot, planner in a]), ""]
    if "unconventional_tools" in both:
        a, b = learned["unconventional_tools"], fixed["unconventional_tools"]
        robots = a.table["robot"].unique(maintain_order=True).to_list()
        lines += ["Fig. 7, the objects by cost and which reach the goal:", "",
                  *_table(["robot", "goal", "ranking", "reach the goal"],
                          [[robot, name, " < ".join(r.ranking(robot)), _reach(r, robot)]
                           for robot in robots for name, r in (("learned", a), ("fixed", b))]), ""]
    if "success_rates" in both:
        a, b = _rates(learned["success_rates"]), _rates(fixed["success_rates"])

        def cell(counts):
            return "–" if counts is None else f"{counts[0]}/{counts[1]}"

        lines += ["Table I, cracked walnuts:", "",
                  *_table(["robot", "planner", "learned goal", "fixed goal"],
                          [[robot, planner, cell(a[(robot, planner)]), cell(b.get((robot, planner)))]
                           for robot, planner in a]), ""]
    return lines
