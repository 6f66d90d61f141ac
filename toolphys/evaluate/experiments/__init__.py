"""The paper's experiments (§IV), each a function returning a result and a function drawing it.

* `human_strategies` — Fig. 4: the human arm's hammer strategies, cheapest first;
* `mimic_vs_best` — Fig. 6a: robots mimicking the person versus the best strategy found;
* `unconventional_tools` — Fig. 7: the best cost of every object for each robot, ranked;
* `carrot_cutting` — Fig. 8: the knife with and without the orientation goal, the hammer as a knife;
* `success_rates` — Table I: execution in simulation, success rates with Wilson 95 % intervals;
* `human_placement` — beyond the paper: Fig. 4's ranking over where the walnut lies for the person.

`reproduce` runs all five into one folder with ``report.md``; `ExperimentSize` holds the sizes (grasp rolls, parts, trials, steps, mesh) of a full or quick run.
The modules import their heavy dependencies (casadi, pinocchio, the simulator) inside the
functions, so importing the package is cheap; the functions are imported eagerly because most
share their module's name.
"""

from __future__ import annotations

from toolphys.evaluate.experiments.carrot_cutting import (
    CarrotCutting,
    carrot_cutting,
    draw_carrot_cutting,
)
from toolphys.evaluate.experiments.human_placement import (
    HumanPlacement,
    draw_human_placement,
    human_placement,
)
from toolphys.evaluate.experiments.human_strategies import (
    CHEAPEST_MARGIN,
    HumanStrategies,
    draw_human_strategies,
    human_strategies,
    persons_grasps,
)
from toolphys.evaluate.experiments.mimic_vs_best import (
    MimicVsBest,
    draw_mimic_vs_best,
    mimic_vs_best,
)
from toolphys.evaluate.experiments.reproduce import Reproduction, reproduce
from toolphys.evaluate.experiments.settings import ExperimentSize, strike_goal
from toolphys.evaluate.experiments.success_rates import (
    SuccessRates,
    draw_success_rates,
    success_rates,
    wilson_interval,
)
from toolphys.evaluate.experiments.unconventional_tools import (
    UnconventionalTools,
    draw_unconventional_tools,
    unconventional_tools,
)

__all__ = [
    "ExperimentSize",
    "strike_goal",
    "HumanStrategies",
    "human_strategies",
    "draw_human_strategies",
    "persons_grasps",
    "CHEAPEST_MARGIN",
    "HumanPlacement",
    "human_placement",
    "draw_human_placement",
    "MimicVsBest",
    "mimic_vs_best",
    "draw_mimic_vs_best",
    "UnconventionalTools",
    "unconventional_tools",
    "draw_unconventional_tools",
    "CarrotCutting",
    "carrot_cutting",
    "draw_carrot_cutting",
    "SuccessRates",
    "success_rates",
    "draw_success_rates",
    "wilson_interval",
    "Reproduction",
    "reproduce",
]
