"""The reproduction report: ``report.md`` with the five experiments, each beside the paper's.

Every number in the report is read from the results of the run it describes (tables formatted
from the result objects, counts and durations from the run); the paper's findings are quoted in
a separate "paper" line of each section (Table I's rates from `success_rates.PAPER`). A section
whose experiment did not run says so and why.

The strategy tables (Fig. 4, 6a, 7, 8) name each row's grasp and striking parts by title
(``handle (p3)``, `toolphys.record.strategy_parts.with_part_titles`) and show beside it a
thumbnail of the tool with those two parts highlighted (grasp blue, strike red), linked from
`PICTURES` beside ``report.md``; `write_report` draws the thumbnails the report links
(`strategy_pictures`).
"""

from __future__ import annotations

import math
from pathlib import Path

__all__ = ["render_report", "write_report", "markdown_table", "strategy_pictures", "SECTIONS", "PICTURES"]

#: the folder, beside ``report.md``, of the strategy thumbnails the report links
PICTURES = "parts"

SECTIONS = (
    ("human_strategies", "1. Human arm with the hammer (Fig. 4)"),
    ("mimic_vs_best", "2. Mimicking the person versus the best strategy (Fig. 6a)"),
    ("unconventional_tools", "3. Unconventional tools (Fig. 7)"),
    ("carrot_cutting", "4. Cutting the carrot (Fig. 8)"),
    ("success_rates", "5. Success in simulation (Table I)"),
)

PAPER_FINDINGS = {
    "human_strategies": "the human-like strategy (grasp the handle, strike with the head's face) is the cheapest "
                        "of the ten shown (Strategy 1).",
    "mimic_vs_best": "for both Baxter and the UR5 the best strategy found costs less than mimicking the person, "
                     "and uses different parts.",
    "unconventional_tools": "pliers and wrench (Baxter), axe and pan (UR5) cost less than the hammer; rock and toy "
                            "cost about the same for both robots.",
    "carrot_cutting": "without the orientation goal the blade does not align and the cut fails; with it the knife "
                      "cuts; the hammer used as a knife strikes with a sharp edge.",
}


def _cell(value) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if math.isnan(value):
            return "—"
        if math.isinf(value):
            return "∞"
        return f"{value:.4g}"
    return str(value).replace("|", "\\|")


def markdown_table(frame, columns=None) -> str:
    """A polars DataFrame as a GitHub markdown table (floats to 4 significant digits)."""
    columns = list(columns or frame.columns)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for row in frame.select(columns).iter_rows():
        lines.append("| " + " | ".join(_cell(v) for v in row) + " |")
    return "\n".join(lines)


def _figure(figures: dict, key: str) -> list[str]:
    path = figures.get(key)
    return [f"![{key}]({Path(path).name})", ""] if path else []


def _tool_of(r) -> str | None:
    """The tool of a result whose table has no ``tool`` column (Fig. 4's, Fig. 6a's)."""
    if getattr(r, "tool", None):
        return r.tool
    return next((s.tool for s in getattr(r, "strategies", {}).values() if s is not None), None)


def _strategy_rows(frame, tool):
    """``frame`` with its ``tool`` column (``tool`` on every row when it has none)."""
    import polars as pl

    if "tool" not in frame.columns:
        frame = frame.with_columns(pl.lit(tool, dtype=pl.String).alias("tool"))
    return frame


def _with_parts(frame, tool=None):
    """``frame`` with ``grasp`` and ``strike`` (the parts' titles) and ``picture`` (a link to
    the thumbnail of its two parts in `PICTURES`, "—" for a row without parts)."""
    import polars as pl

    from toolphys.record.strategy_parts import thumbnail_name, with_part_titles

    frame = with_part_titles(_strategy_rows(frame, tool))
    links = [f"![grasp {g}, strike {s}]({PICTURES}/{thumbnail_name(t, a, f)})" if a and f else None
             for t, a, f, g, s in frame.select("tool", "affordance", "functional", "grasp", "strike").iter_rows()]
    return frame.with_columns(pl.Series("picture", links, dtype=pl.String))


def strategy_pictures(results: dict) -> set[tuple[str, str, str]]:
    """``(tool, grasp part, striking part)`` of every row the report's strategy tables link a
    thumbnail for."""
    frames = []
    for key, attribute in (("human_strategies", "shown"), ("mimic_vs_best", "table"),
                           ("unconventional_tools", "table"), ("carrot_cutting", "table")):
        r = results.get(key)
        if r is not None:
            frames.append(_strategy_rows(getattr(r, attribute), _tool_of(r)))
    return {(t, a, f) for frame in frames for t, a, f in frame.select("tool", "affordance", "functional").iter_rows()
            if t and a and f}


def _human(r) -> list[str]:
    from toolphys.evaluate.experiments.human_strategies import CHEAPEST_MARGIN

    rank = "no human-like strategy is valid" if r.human_rank is None else \
        f"the cheapest human-like strategy ranks {r.human_rank + 1} of {r.valid} valid"
    cols = ["rank", "picture", "grasp", "strike", "grasp_roll", "C_qdot", "C_u", "T", "total", "human_like"]
    lines = [f"{r.robot} + {r.tool}, {r.table.height} strategies planned, {r.valid} valid; {rank} by planned "
             "cost (the paper's Fig. 4 question)."]
    if r.verified:
        among = "none of them is human-like" if r.effective_rank is None else \
            (f"among those the cheapest human-like strategy ranks {r.effective_rank + 1}, "
             f"{100 * r.effective_excess:.1f} % above the cheapest of them, "
             f"{'within' if r.among_the_cheapest else 'beyond'} the {100 * CHEAPEST_MARGIN:.0f} % that counts as "
             "among the cheapest")
        lines.append(f"Secondary reading: executed in the simulator, the robot in the loop, {r.effective} of the "
                     f"{r.verified} cheapest valid strategies produce the effect; {among}.")
        cols.append("effect")
    return [*lines, "", markdown_table(_with_parts(r.shown, r.tool), cols)]


def _mimic(r) -> list[str]:
    cheaper = ", ".join(f"{robot}: {_cell(r.cheaper(robot))}" for robot in r.table["robot"].unique(maintain_order=True))
    cols = ["robot", "planner", "picture", "grasp", "strike", "status", "C_u", "C_qdot", "T", "total"]
    return [f"Mimicked demonstration: {r.demo}. Best cheaper than mimic — {cheaper}.", "",
            markdown_table(_with_parts(r.table, _tool_of(r)), cols)]


def _tools(r) -> list[str]:
    out = []
    for robot in r.table["robot"].unique(maintain_order=True):
        cheaper = r.cheaper_than(robot)
        rows = r.table.filter(r.table["robot"] == robot)
        reach = rows.filter(rows["status"] == "ok")["tool"].to_list()
        miss = rows.filter(rows["status"] != "ok")["tool"].to_list()
        goal = r.goals.get(robot)
        asked = f"{goal.quantity} = {_cell(goal.value)} {goal.unit}" if goal is not None else "the goal"
        out.append(f"{robot}: ranking {' < '.join(r.ranking(robot))}; cheaper than the hammer: "
                   f"{', '.join(cheaper) if cheaper else 'none'}. Reach {asked}: {', '.join(reach) or 'none'}; "
                   f"cannot: {', '.join(miss) or 'none'}.")
    out.append("")
    out.append("Each object's strike speed follows from the effective mass behind its striking part "
               "(`effective_mass`, kg, robot and object together; `strike_speed`, m/s).")
    cols = ["robot", "rank", "tool", "picture", "grasp", "strike", "status", "total", "effective_mass", "strike_speed",
            "valid", "searched"]
    return [*out, "", markdown_table(_with_parts(r.table), cols)]


def _carrot(r) -> list[str]:
    cols = ["robot", "variant", "tool", "picture", "grasp", "strike", "status", "total", "d_tool", "blade_angle",
            "aligned", "part_area", "median_part_area"]
    return [f"Cut planned for {r.asked(_cell)}; angles in rad, areas in m².", "",
            markdown_table(_with_parts(r.table), cols)]


def _success(r) -> list[str]:
    import polars as pl

    cols = ["robot", "planner", "strategy", "trials", "simulated", "successes", "failed", "not_executable",
            "slipped", "saturated", "rate", "ci_low", "ci_high", "paper", "median_speed", "mcnemar_p"]
    failures = r.trials.filter(pl.col("status") == "failed")
    lines = [f"{r.trials.height} trials, {int((r.trials['status'] == 'ok').sum())} simulated, "
             f"{failures.height} failed, {int((r.trials['status'] == 'not_executable').sum())} not executable; "
             f"{_cell(r.wall_time)} s. Every trial executed with the robot in the loop under a paired draw of "
             "the pre-registered variation (data/configs/variation.toml); slipped = the grasp slipped, "
             "saturated = a joint at its torque limit in more than a quarter of the steps. Rates with Wilson "
             "95 % intervals; median_speed = the median speed the striking part delivered at contact (m/s); "
             "mcnemar_p = McNemar's exact test of ours (in_ocp) against the row's planner on the paired trials; "
             "paper = the paper's Table I (its baseline is our kinematic planner, its proposed planner our "
             "two-step goal).", "",
            markdown_table(r.table, cols)]
    if failures.height:
        lines += ["", "Failed trials:", ""]
        lines += [f"- {row['robot']}/{row['planner']} trial {row['trial']}: {row['error']}"
                  for row in failures.iter_rows(named=True)]
    return lines


_RENDER = {"human_strategies": _human, "mimic_vs_best": _mimic, "unconventional_tools": _tools,
           "carrot_cutting": _carrot, "success_rates": _success}


def _timings(timings: dict) -> str:
    """One line: the wall time of each experiment over every invocation of the run, and their sum."""
    numbers = {key: heading.split(".", 1)[0] for key, heading in SECTIONS}
    total = sum(float(v) for v in timings.values())
    parts = "; ".join(f"{numbers.get(k, k)}. {_cell(float(v))} s" for k, v in timings.items())
    return (f"Wall time per experiment, summed over every invocation of this run: {parts}; "
            f"total {_cell(total)} s ({_cell(total / 3600.0)} h).")


def render_report(results: dict, *, figures: dict | None = None, duration: float | None = None,
                  timings: dict | None = None, size=None, notes: dict | None = None, goal: str | None = None,
                  appendix: list[str] | None = None, title: str = "toolphys reproduction report") -> str:
    """The report's markdown.

    Parameters
    ----------
    results : ``{section key: result}`` for the keys of `SECTIONS` (a missing key renders as
        "not run").  figures : ``{section key: PNG path}`` (linked by file name, so the report
        sits beside them).  duration : this invocation's wall time (s).
    timings : ``{section key: s}`` each experiment took to compute, summed over the invocations
        of a resumed run (`toolphys.evaluate.experiments.reproduce.record_timing`).
    size : the `ExperimentSize`.
    notes : ``{section key: text}`` (e.g. why a section did not run).
    goal : the paragraphs saying which goals the experiments planned for
        (`toolphys.evaluate.experiments.learned_goal.LearnedGoal.describe`).
    appendix : markdown lines after the sections (`toolphys.evaluate.goal_ablation.ablation_section`).
    """
    from toolphys.evaluate.experiments.success_rates import PAPER

    figures, notes = figures or {}, notes or {}
    lines = [f"# {title}", ""]
    if duration is not None:
        lines.append(f"Run time of this invocation: {_cell(duration)} s ({_cell(duration / 60.0)} min).")
    if timings:
        lines.append(_timings(timings))
    if size is not None:
        lines.append("Sizes: " + ", ".join(f"{k} = {v}" for k, v in size.to_dict().items()) + ".")
    lines.append("")
    if goal:
        lines += [goal, ""]
    for key, heading in SECTIONS:
        lines += [f"## {heading}", ""]
        if key in notes:
            lines += [notes[key], ""]
        result = results.get(key)
        if result is None:
            lines += ["Not run in this reproduction.", ""]
        else:
            lines += [*_RENDER[key](result), ""]
            lines += _figure(figures, key)
        if key == "success_rates":
            paper = "; ".join(f"{robot} {planner} {_cell(rate)}" for (robot, planner), rate in PAPER.items())
            lines += [f"Paper: {paper} (200 trials of 77.08 min each).", ""]
        else:
            lines += [f"Paper: {PAPER_FINDINGS[key]}", ""]
    lines += appendix or []
    return "\n".join(lines)


def write_report(out, results: dict, **kwargs) -> Path:
    """Write `render_report` to ``out/report.md``, and the thumbnails its strategy tables link
    to ``out/`` `PICTURES` (`strategy_pictures`); return the report's path."""
    from toolphys.record.strategy_parts import draw_strategy_thumbnail, thumbnail_name

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "report.md"
    path.write_text(render_report(results, **kwargs))
    for tool, grasp, strike in sorted(strategy_pictures(results)):
        picture = out / PICTURES / thumbnail_name(tool, grasp, strike)
        if not picture.is_file():
            draw_strategy_thumbnail(tool, grasp, strike, picture)
    return path
