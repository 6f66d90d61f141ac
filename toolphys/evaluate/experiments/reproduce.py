"""All five experiments into one folder, resumably, with ``report.md`` and the PNG figures.

``reproduce(out, size)`` runs experiments 1–5 in order. Each finished experiment's result is
cached as ``out/<experiment>.pkl`` (strategies without their pinocchio models) and loaded instead
of recomputed when the same folder is run again with the same sizes; Table I's trials are
resumable one by one (its batch folder ``out/success_rates/``). The searches of the hammer are
shared: Fig. 6a's best strategy is Fig. 7's hammer entry and Table I's in-OCP strategy.

A full run takes hours and may be resumed several times, so ``out/timings.json`` keeps the wall
time (s) each experiment took to compute: set when an experiment is computed, added to across
invocations for Table I (whose trials resume one by one; an interrupted invocation adds its time
too, unless it is killed outright). The report shows them and their sum,
the run's duration over all its invocations.
"""

from __future__ import annotations

import dataclasses
import json
import pickle
import time
from dataclasses import dataclass
from pathlib import Path

from toolphys.errors import ConfigError
from toolphys.evaluate.experiments.settings import ExperimentSize

__all__ = ["Reproduction", "reproduce", "record_timing", "stored_timings", "EXPERIMENTS"]

EXPERIMENTS = ("human_strategies", "mimic_vs_best", "unconventional_tools", "carrot_cutting", "success_rates")
_SIZE_FILE = "size.json"
_TIMINGS_FILE = "timings.json"


@dataclass
class Reproduction:
    """``results`` and ``figures`` by experiment, the ``report`` path, wall ``duration`` (s) of
    this invocation, ``resumed`` (experiments loaded from an earlier run) and ``timings``
    (``{experiment: s}`` spent computing each, over every invocation; `record_timing`)."""

    results: dict
    figures: dict
    report: Path
    duration: float
    resumed: tuple
    timings: dict


def _strip(result):
    """The result without pinocchio models (VKCs), so that it pickles compactly."""
    strategies = []
    for value in vars(result).values():
        if isinstance(value, dict):
            for v in value.values():
                strategies += [v] if hasattr(v, "vkc") else [s for s in getattr(v, "strategies", [])]
    for s in strategies:
        s.vkc = None
    return result


def stored_timings(out) -> dict:
    """``{experiment: s}`` from ``out/timings.json`` (empty when none was recorded)."""
    path = Path(out) / _TIMINGS_FILE
    return json.loads(path.read_text()) if path.is_file() else {}


def record_timing(out, key: str, seconds: float, *, accumulate: bool) -> dict:
    """Store the wall time ``seconds`` an experiment ``key`` took in ``out/timings.json``, added to
    the stored value when ``accumulate`` (an experiment resumed across invocations), replacing it
    otherwise; return every stored timing ``{experiment: s}``."""
    timings = stored_timings(out)
    timings[key] = float(seconds) + (float(timings.get(key, 0.0)) if accumulate else 0.0)
    (Path(out) / _TIMINGS_FILE).write_text(json.dumps(timings, indent=2))
    return timings


def _check_size(out: Path, size: ExperimentSize) -> None:
    path = out / _SIZE_FILE
    if path.is_file():
        before = json.loads(path.read_text())
        if before != size.to_dict():
            raise ConfigError(
                f"{out} holds a reproduction with other sizes ({path}); resume it with the same sizes or write "
                "into a new folder"
            )
    else:
        out.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(size.to_dict(), indent=2))


def _learned_goals(out: Path, size: ExperimentSize, seed: int, log) -> dict:
    """``{task: LearnedGoal}`` of the walnut and the carrot, learned once per folder (cached as
    ``goals.pkl``); the fixed goals for ``size.goal == "default"``."""
    from toolphys.batch import write_atomic
    from toolphys.evaluate.experiments.learned_goal import LEARNED_TASKS, fixed_goal, learned_goal

    if size.goal == "default":
        return {task: fixed_goal(task, "the ablation (--goal default)") for task in LEARNED_TASKS}
    cache = out / "goals.pkl"
    if cache.is_file():
        log(f"[0/5] goals: loaded from {cache}")
        return pickle.loads(cache.read_bytes())
    t = time.perf_counter()
    goals = {task: learned_goal(task, seed=seed) for task in LEARNED_TASKS}
    record_timing(out, "goals", time.perf_counter() - t, accumulate=False)
    write_atomic(cache, pickle.dumps(goals))
    for learned in goals.values():
        log(f"[0/5] {learned.describe()}")
    return goals


def _effect_choice(out: Path, size: ExperimentSize, learned, searches: dict, seed: int, batches: dict, progress: bool,
                   log) -> list[str]:
    """The report's lines of `toolphys.evaluate.experiments.effect_choice` (cached as
    ``effect_choice.pkl``; none without a learned walnut goal); ``searches``: Fig. 6a's, by robot,
    made for the desired status's goal."""
    from toolphys.batch import write_atomic
    from toolphys.evaluate.experiments.effect_choice import effect_choice, effect_choice_lines
    from toolphys.evaluate.experiments.learned_goal import LEARNED_TASKS

    cache = out / "effect_choice.pkl"
    if cache.is_file():
        return effect_choice_lines(pickle.loads(cache.read_bytes()))
    t = time.perf_counter()
    done = {LEARNED_TASKS["walnut"][1]: searches[size.robots[0]]} if size.robots[0] in searches else {}
    result = effect_choice(learned, size, out=out / "effect_choice", seed=seed, progress=progress, searches=done,
                           **batches)
    if result is not None:
        record_timing(out, "effect_choice", time.perf_counter() - t, accumulate=False)
        write_atomic(cache, pickle.dumps(result))
        log(f"[+] effect choice: the best strategy for each effect the walnut PRG can aim for, in {time.perf_counter() - t:.1f} s")
    return effect_choice_lines(result)


def reproduce(out, size: ExperimentSize | None = None, *, executor: str = "local", workers: int | None = None,
              address: str | None = None, seed: int = 0, goals: dict | None = None, progress: bool = True,
              log=print, ablation: bool = False) -> Reproduction:
    """Run (or resume) the five experiments into ``out`` and write ``out/report.md``.

    goals : ``{robot: GoalSpec}`` for the walnut experiments; default: the goal ``size.goal`` says
    (`toolphys.evaluate.experiments.learned_goal`: the walnut PRG's, learned first from the
    shipped dataset and cached as ``out/goals.pkl``, or the fixed strike goal), at each robot's
    contact point, the person of Fig. 4 included; Fig. 8 plans for the carrot PRG's goal.
    ablation : with the learned goals, also run the experiments for the fixed goals into
        ``out/ablation/`` (resumable likewise) and add the two side by side to the report
        (`toolphys.evaluate.goal_ablation`).
    """
    from toolphys.assets import load_robot, load_target
    from toolphys.batch import write_atomic
    from toolphys.evaluate import experiments as ex
    from toolphys.evaluate.report import write_report

    start = time.perf_counter()
    size = size or ExperimentSize.full()
    out = Path(out)
    _check_size(out, size)
    results, figures, resumed = {}, {}, []
    draw = {"human_strategies": ex.draw_human_strategies, "mimic_vs_best": ex.draw_mimic_vs_best,
            "unconventional_tools": ex.draw_unconventional_tools, "carrot_cutting": ex.draw_carrot_cutting,
            "success_rates": ex.draw_success_rates}
    batches = {"executor": executor, "workers": workers, "address": address}
    learned = _learned_goals(out, size, seed, log)
    walnut = load_target("walnut")
    if goals is None:
        goals = {name: learned["walnut"].goal_for(load_robot(name), walnut) for name in size.robots}

    def run(key):
        where = {"out": out / key, **batches}
        if key == "human_strategies":
            return ex.human_strategies(size=size, seed=seed, progress=progress,
                                       goal=learned["walnut"].goal_for(load_robot("human_arm"), walnut), **where)
        if key == "mimic_vs_best":
            return ex.mimic_vs_best(goals=goals, size=size, seed=seed, progress=progress, **where)
        if key == "unconventional_tools":
            best = results["mimic_vs_best"]
            searches = {(r, "hammer"): found for r, found in best.searches.items() if "hammer" in size.tools}
            return ex.unconventional_tools(goals=best.goals, size=size, seed=seed, searches=searches,
                                           progress=progress, **where)
        if key == "carrot_cutting":
            return ex.carrot_cutting(size=size, seed=seed, goal=learned["carrot"], **where)
        best = results["mimic_vs_best"]
        given = {(r, "in_ocp"): best.strategies[(r, "best")] for r in size.robots}
        return ex.success_rates(goals=best.goals, size=size, seed=seed, strategies=given, progress=progress, **where)

    for i, key in enumerate(EXPERIMENTS, 1):
        cache = out / f"{key}.pkl"
        t = time.perf_counter()
        if cache.is_file() and key != "success_rates":
            results[key] = pickle.loads(cache.read_bytes())
            resumed.append(key)
            log(f"[{i}/5] {key}: loaded from {cache}")
        else:
            resumable = key == "success_rates"
            try:
                results[key] = run(key)
            finally:
                if resumable or key in results:
                    elapsed = time.perf_counter() - t
                    record_timing(out, key, elapsed, accumulate=resumable)
            write_atomic(cache, pickle.dumps(_strip(results[key])))
            log(f"[{i}/5] {key}: done in {elapsed:.1f} s")
        figures[key] = draw[key](results[key], out / f"{key}.png")
    appendix = _effect_choice(out, size, learned["walnut"], getattr(results["mimic_vs_best"], "searches", {}), seed,
                              batches, progress, log)
    if ablation and size.goal == "learned":
        from toolphys.evaluate.goal_ablation import ablation_section

        fixed = reproduce(out / "ablation", dataclasses.replace(size, goal="default"), executor=executor,
                          workers=workers, address=address, seed=seed, progress=progress, log=log)
        appendix += ablation_section(results, fixed.results)
    duration = time.perf_counter() - start
    timings = stored_timings(out)
    report = write_report(out, results, figures=figures, duration=duration, timings=timings, size=size,
                          goal="\n\n".join(g.describe() for g in learned.values()), appendix=appendix,
                          notes={"success_rates": "Table I's trials resume one by one from "
                                                  f"{out / 'success_rates' / 'trials'}."})
    return Reproduction(results=results, figures=figures, report=report, duration=duration, resumed=tuple(resumed),
                        timings=timings)

