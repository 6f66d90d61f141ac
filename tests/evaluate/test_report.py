"""report.md: all five sections render, every number in it comes from the results given."""

import math
import re
from pathlib import Path

import numpy as np
import polars as pl

from toolphys.evaluate.experiments import (
    CarrotCutting,
    ExperimentSize,
    HumanStrategies,
    MimicVsBest,
    SuccessRates,
    UnconventionalTools,
)
from toolphys.evaluate.experiments.success_rates import PAPER
from toolphys.evaluate.report import SECTIONS, _cell, markdown_table, render_report, write_report
from toolphys.plan.strategy import Strategy


def _strategy(robot, total, status="ok"):
    return Strategy(robot=robot, tool="hammer", affordance="p2", functional="p6", grasp_roll=0.0, goal_mode="in_ocp",
                    trajectory={}, cost={"total": total}, status=status)


def _results(rng):
    """Results of every experiment built from random numbers (so that no number is a constant)."""
    r = lambda: float(rng.uniform(0.1, 9.9))  # noqa: E731
    human_table = pl.DataFrame({"rank": [0, 1], "affordance": ["p2", "p0"], "functional": ["p6", "p6"],
                                "grasp_roll": [r(), r()], "status": ["ok", "ok"], "C_u": [r(), r()],
                                "C_qdot": [r(), r()], "T": [r(), r()], "total": [1.5, 2.5], "human_like": [True, False]})
    human = HumanStrategies(table=human_table, shown=human_table, human_rank=0, robot="human_arm", tool="hammer", goal=None)
    mimic_table = pl.DataFrame({"robot": ["ur5", "ur5"], "planner": ["mimic", "best"], "affordance": ["p2", "p4"],
                                "functional": ["p6", "p5"], "grasp_roll": [0.0, r()], "status": ["ok", "ok"],
                                "C_u": [r(), r()], "C_qdot": [r(), r()], "T": [r(), r()], "total": [r(), r()]})
    mimic = MimicVsBest(table=mimic_table, strategies={("ur5", "mimic"): _strategy("ur5", 3.0),
                                                       ("ur5", "best"): _strategy("ur5", 2.0)},
                        demo="walnut-003", goals={}, searches={})
    tools_table = pl.DataFrame({"robot": ["ur5"] * 2, "tool": ["rock", "hammer"], "affordance": ["p1", "p2"],
                                "functional": ["p2", "p6"], "grasp_roll": [r(), r()], "status": ["ok", "ok"],
                                "C_u": [r(), r()], "C_qdot": [r(), r()], "T": [r(), r()], "total": [r(), r()],
                                "effective_mass": [r(), r()], "strike_speed": [r(), r()], "delivered": [r(), r()],
                                "valid": [int(rng.integers(1, 50)), int(rng.integers(1, 50))],
                                "searched": [int(rng.integers(50, 99)), int(rng.integers(50, 99))], "rank": [0, 1]})
    tools = UnconventionalTools(table=tools_table, searches={}, goals={})
    carrot_table = pl.DataFrame({"robot": ["ur5"], "variant": ["knife, with orientation"], "tool": ["knife"],
                                 "affordance": ["p0"], "functional": ["edge"], "grasp_roll": [r()], "status": ["ok"],
                                 "total": [r()], "d_tool": [r()], "blade_angle": [math.nan], "aligned": [False],
                                 "part_area": [r()], "median_part_area": [r()]})
    carrot = CarrotCutting(table=carrot_table, strategies={}, speed=r())
    rate_table = pl.DataFrame({"robot": ["ur5", "ur5"], "planner": ["kinematic", "in_ocp"], "strategy": ["p2→p6"] * 2,
                               "status": ["ok", "ok"], "trials": [7, 7], "simulated": [6, 7], "successes": [1, 5],
                               "failed": [1, 0], "not_executable": [0, 0], "slipped": [0, 0], "saturated": [0, 0],
                               "median_speed": [r(), r()], "mcnemar_p": [r() / 10, None],
                               "rate": [1 / 7, 5 / 7],
                               "ci_low": [r() / 10, r() / 10], "ci_high": [r() / 10, r() / 10],
                               "paper": [PAPER[("ur5", "kinematic")], None]})
    trials = pl.DataFrame({"robot": ["ur5"] * 14, "planner": ["kinematic"] * 7 + ["in_ocp"] * 7,
                           "trial": list(range(7)) * 2, "status": ["failed"] + ["ok"] * 13,
                           "error": ["SimulationError: step 12: Newton did not converge"] + [None] * 13})
    rates = SuccessRates(table=rate_table, trials=trials, out=Path("."), wall_time=r() * 100)
    return {"human_strategies": human, "mimic_vs_best": mimic, "unconventional_tools": tools, "carrot_cutting": carrot,
            "success_rates": rates}


NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e[+-]?\d+)?")


def _allowed(results, duration, size, timings) -> set[str]:
    """Every number the report may print: the results' cells and counts, the run's sizes,
    duration and timings, the paper's figures, and the section numbers and names in the headings."""
    total = sum(timings.values())
    allowed = {n for v in [*timings.values(), total, total / 3600] for n in NUMBER.findall(_cell(v))}
    for value in results.values():
        for frame in (v for v in vars(value).values() if isinstance(v, pl.DataFrame)):
            for row in frame.iter_rows():
                for cell in row:
                    allowed |= set(NUMBER.findall(_cell(cell)))
            allowed.add(str(frame.height))
        for name in ("human_rank", "speed", "wall_time"):
            v = getattr(value, name, None)
            if v is not None:
                allowed |= set(NUMBER.findall(_cell(v))) | {str(v + 1) if name == "human_rank" else ""}
    trials = results["success_rates"].trials
    allowed |= {str(int((trials["status"] == s).sum())) for s in ("ok", "failed", "not_executable")}
    allowed |= set(NUMBER.findall(_cell(duration))) | set(NUMBER.findall(_cell(duration / 60)))
    allowed |= {n for v in size.to_dict().values() for n in NUMBER.findall(str(v))}
    allowed |= {n for rate in PAPER.values() for n in NUMBER.findall(_cell(rate))}
    allowed |= {"200", "77.08", "95"}  # the paper's Table I (200 trials of 77.08 min) and the interval level
    for _, heading in SECTIONS:
        allowed |= set(NUMBER.findall(heading))
    allowed |= {"5", "6", "8", "003"}  # heading figure numbers (Fig. 6a), the demonstration's name
    return allowed


def test_report_renders_every_section_and_only_numbers_from_the_run(tmp_path):
    rng = np.random.default_rng(7)
    results = _results(rng)
    size = ExperimentSize.quick()
    duration = float(rng.uniform(100, 900))
    timings = {key: float(rng.uniform(10, 5000)) for key, _ in SECTIONS}
    figures = {key: tmp_path / f"{key}.png" for key, _ in SECTIONS}
    text = render_report(results, figures=figures, duration=duration, timings=timings, size=size)
    for key, heading in SECTIONS:
        assert f"## {heading}" in text
        assert f"![{key}]({key}.png)" in text
    assert text.count("Paper:") == 5
    assert "Not run" not in text
    stray = sorted(set(NUMBER.findall(text)) - _allowed(results, duration, size, timings))
    assert not stray, f"numbers in the report that no result holds: {stray}"
    assert "SimulationError: step 12" in text  # the failed trial is listed with its error
    assert "1 failed" in text


def test_a_resumed_run_reports_each_experiments_time_over_all_its_invocations(tmp_path):
    from toolphys.evaluate.experiments.reproduce import record_timing, stored_timings

    assert stored_timings(tmp_path) == {}
    record_timing(tmp_path, "human_strategies", 40.0, accumulate=False)
    record_timing(tmp_path, "success_rates", 1000.0, accumulate=True)
    record_timing(tmp_path, "human_strategies", 37.5, accumulate=False)  # recomputed: replaces
    timings = record_timing(tmp_path, "success_rates", 250.25, accumulate=True)  # resumed: adds
    assert timings == stored_timings(tmp_path) == {"human_strategies": 37.5, "success_rates": 1250.25}
    text = render_report({}, duration=12.0, timings=timings)
    assert "Run time of this invocation: 12 s" in text
    assert "1. 37.5 s; 5. 1250 s; total 1288 s (0.3577 h)" in text


def test_numbers_follow_the_results():
    rng = np.random.default_rng(1)
    results = _results(rng)
    before = render_report(results)
    results["success_rates"].table = results["success_rates"].table.with_columns(pl.lit(0.123456).alias("rate"))
    after = render_report(results)
    assert "0.1235" in after and "0.1235" not in before


def test_missing_experiments_render_as_not_run(tmp_path):
    path = write_report(tmp_path, {}, notes={"success_rates": "skipped: no fracture"})
    text = path.read_text()
    assert path == tmp_path / "report.md"
    assert text.count("Not run in this reproduction.") == 5 and "skipped: no fracture" in text


def test_markdown_table_formats_cells():
    frame = pl.DataFrame({"a": [1.23456789, math.nan], "b": ["x|y", None], "c": [True, False]})
    assert markdown_table(frame).splitlines() == ["| a | b | c |", "|---|---|---|", "| 1.235 | x\\|y | yes |",
                                                  "| — | — | no |"]


def test_strategy_rows_name_their_parts_and_link_a_picture_of_them(tmp_path):
    """Fig. 4, 6a, 7 and 8's rows show the grasp and striking parts by title, with a thumbnail
    of the tool with those parts highlighted, which `write_report` draws beside the report."""
    from matplotlib.image import imread

    from toolphys.assets import load_tool
    from toolphys.evaluate.report import PICTURES, strategy_pictures

    results = _results(np.random.default_rng(3))
    path = write_report(tmp_path, results)
    text = path.read_text()
    for tool, grasp, strike in (("hammer", "p2", "p6"), ("hammer", "p4", "p5"), ("rock", "p1", "p2"),
                                ("knife", "p0", "edge")):
        parts = load_tool(tool)
        link = f"![grasp {parts.part(grasp).title}, strike {parts.part(strike).title}]({PICTURES}/{tool}-{grasp}-{strike}.png)"
        assert link in text
        assert (tool, grasp, strike) in strategy_pictures(results)
        pixels = imread(tmp_path / PICTURES / f"{tool}-{grasp}-{strike}.png")[..., :3]
        assert pixels.std() > 0.05  # a picture, not a blank
    assert "| lower_handle (p2) | face (p6) |" in text  # Fig. 4's first row, by title
    assert sorted(p.name for p in (tmp_path / PICTURES).iterdir()) == sorted(
        f"{t}-{a}-{f}.png" for t, a, f in strategy_pictures(results))
