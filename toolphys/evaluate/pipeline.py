"""The end-to-end pipeline: demonstrations → simulation → PRG → goal → plan → execution.

`run_pipeline(out)` does, on built-in defaults (DESIGN §1):

1. **simulate** the first ``demos`` shipped walnut demonstrations (the resumable dataset batch,
   `toolphys.evaluate.dataset`) on the ``target`` mesh for ``steps`` steps → ``dataset.parquet``;
2. **learn** the PRG of the ``effect`` variable by IDSR (`toolphys.learn.iterative_deepening`, without
   units: with the registry's units, at this stage's search budget, the shipped walnut dataset's PRG
   stops at the Simulation level, so no goal could be sampled along it; the learn job and the physics
   app search with units) and sample the
   goal of a cracked walnut from it (`toolphys.learn.GoalSampler`; the desired effect is the
   median of that variable over the trials whose status is ``cracked``): ``v_tool`` and
   ``d_tool`` at the walnut's top centre in the robot's world (the mean of ``samples`` draws).
   The default effect is ``effect.broken_fraction``, the share of interior faces broken, which
   the status rule thresholds (`toolphys.sim.effect`): a struck walnut shell cracks through
   without falling apart, so ``effect.pieces`` is 1 in most cracked trials (37 of 40 trials on
   the coarse walnut) and carries little to learn from. ``simulation.broken_faces`` is left out
   of the inputs: it is the same count in other units, a tautology rather than a cause;
3. **plan** every strategy of the tool for the robot (`toolphys.plan.strategy_search`) → ranked table;
4. **execute** the best strategy in the simulator (`toolphys.evaluate.execution`) with a rerun
   recording of the trial, and write ``summary.json``.

When learning cannot give a goal (too few trials, no variable explains the effect, the
simulator did not record the variables), the pipeline says why and plans for the default strike
goal (`toolphys.evaluate.experiments.settings.strike_goal`) instead; ``summary["goal_source"]``
records which. Nothing computed is lost: each stage writes its outputs as it finishes.
"""

from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["PipelineSettings", "PipelineResult", "run_pipeline", "learn_goal", "status_goal", "task_with_target"]


@dataclass(frozen=True)
class PipelineSettings:
    """Sizes of a pipeline run (defaults: the ``python -m toolphys.run pipeline`` defaults).

    demos : walnut demonstrations simulated.  effect : the effect variable learned (module doc,
    step 2).  target : walnut mesh.  steps : simulated steps per
    trial.  robot, tool : names.  max_parts : parts tried as grasp and striking part (None: all).
    rolls : grasp rolls (rad).  knots : OCP intervals.  samples : goals drawn.  learn_time :
    seconds cap of one symbolic-regression search.  seed : seeds everything.
    """

    demos: int = 40
    effect: str = "effect.broken_fraction"
    target: str = "walnut_coarse"
    steps: int = 100
    robot: str = "ur5"
    tool: str = "hammer"
    max_parts: int | None = 4
    rolls: tuple = (0.0, 1.5707963267948966, 3.141592653589793, 4.71238898038469)
    knots: int = 40
    samples: int = 50
    learn_time: float = 5.0
    seed: int = 0


@dataclass
class PipelineResult:
    """What the pipeline produced: ``summary`` (JSON-ready), the ``goal``, the ranked ``plans``
    table, the executed `Trial`, and ``files`` (name → path)."""

    summary: dict
    goal: object
    plans: object
    trial: object
    prg: object = None
    files: dict = field(default_factory=dict)


def task_with_target(task: str, target: str, out: Path) -> Path:
    """A copy of the shipped task TOML with ``[task] target`` replaced, written to ``out``; its
    ``[material]`` table, calibrated for the task's own target, is left out when ``target`` is
    another mesh, whose own material then applies (`toolphys.assets.task.Task.on_target`)."""
    from toolphys.assets.task import MATERIAL_SECTION, load_task

    shipped = load_task(task)
    source = shipped.path
    text = source.read_text()
    text, n = re.subn(r'(?m)^(target\s*=\s*)"[^"]*"', rf'\g<1>"{target}"', text, count=1)
    if n != 1:
        from toolphys.errors import ConfigError

        raise ConfigError(f"{source}: no 'target = \"…\"' line in [task] to replace")
    if target != shipped.target:
        text = MATERIAL_SECTION.sub("", text)
    path = Path(out) / f"{task}-{target}.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path.resolve()


def learn_goal(frame, *, contact_point, samples: int, seed: int, max_time: float,
               effect: str = "effect.broken_fraction", status: str = "cracked"):
    """IDSR on the dataset and the goal of a target judged ``status`` (module docstring, step 2:
    a cracked walnut).

    Returns ``(goal, prg, desired effect value)``; raises `toolphys.errors.LearnError` when the
    data cannot explain ``effect`` or no trial has the status.
    """
    import polars as pl

    from toolphys.learn import OperonEngine, idsr

    ok = frame.filter(pl.col("status") == "ok")
    engine = OperonEngine(population_size=200, generations=100, max_evaluations=20_000, restarts=1)
    _check_status(ok, status)
    prg = idsr(ok, effect, seed=seed, max_time=max_time, engine=engine, exclude=("simulation.broken_faces",),
               drop_constant=True)
    goal, desired = status_goal(ok, prg, status, contact_point=contact_point, samples=samples, seed=seed)
    return goal, prg, desired


def _check_status(ok, status: str) -> None:
    import polars as pl

    from toolphys.errors import LearnError

    if not ok.filter(pl.col("effect") == status).height:
        raise LearnError(f"none of the {ok.height} simulated trials is {status}; there is no such effect to aim for")


def status_goal(ok, prg, status: str, *, contact_point, samples: int, seed: int):
    """The goal of a walnut judged ``status`` (``"cracked"``, ``"smashed"``, …) along a learned
    PRG: the desired effect is the median of the PRG's effect over the trials of ``ok`` with that
    status, the goal the mean of ``samples`` draws (`toolphys.learn.GoalSampler`).

    Returns ``(goal, desired effect value)``; `toolphys.errors.LearnError` when no trial has the status.
    """
    import numpy as np
    import polars as pl

    from toolphys.learn import GoalSampler
    from toolphys.learn.goal_explore import mean_goal

    _check_status(ok, status)
    chosen = ok.filter(pl.col("effect") == status)
    desired = float(np.median(chosen[prg.target].to_numpy()))
    sampler = GoalSampler(ok, prg, seed=seed)
    goals = sampler.sample(desired, n=samples, seed=seed, contact_point=contact_point)
    goal = mean_goal(goals, desired, target=prg.target, contact_point=contact_point,
                     meta={"source": "learned", "status": status, "v_tool": "sampled along the PRG" if sampler.action else
                           "the data mean: the PRG does not reach the Action level"})
    return goal, desired


def run_pipeline(out, settings: PipelineSettings | None = None, *, executor: str = "local", workers=None,
                 address=None, recordings=None, progress: bool = True, log=print) -> PipelineResult:
    """Run the pipeline into the folder ``out`` (module docstring); ``log`` prints each stage.

    recordings : folder of the rerun recordings (default ``recordings/<out name>/``).
    """
    from toolphys.assets import load_robot, load_target, load_tool
    from toolphys.batch import run_batch
    from toolphys.errors import ToolphysError
    from toolphys.evaluate.dataset import dataset_specs, dataset_trial, load_dataset, write_dataset
    from toolphys.evaluate.execution import execute
    from toolphys.evaluate.experiments.settings import candidate_parts, strike_goal
    from toolphys.plan import build_vkc, search
    from toolphys.record.plan import record_strategy

    settings = settings or PipelineSettings()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    recordings = Path(recordings) if recordings is not None else Path("recordings") / out.name
    recordings.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    timings, files = {}, {}

    # 1. simulate demonstrations
    task_path = task_with_target("walnut", settings.target, out)
    specs = dataset_specs(task_path, seed=settings.seed, steps=settings.steps)[: settings.demos]
    data_dir = out / "dataset"
    batch = run_batch(dataset_trial(data_dir), specs, data_dir, executor=executor, workers=workers, address=address,
                      progress=progress, description="simulate demonstrations")
    files["dataset"] = str(write_dataset(data_dir))
    frame = load_dataset(data_dir, lazy=False)
    timings["simulate"] = time.perf_counter() - start
    log(f"[1/4] simulated {batch.ok} of {len(specs)} demonstrations ({len(batch.failures)} failed) "
        f"on {settings.target}, {settings.steps} steps: {files['dataset']}")

    # 2. learn the PRG and the goal
    robot, tool = load_robot(settings.robot), load_tool(settings.tool)
    default = strike_goal(robot, load_target(settings.target))
    t = time.perf_counter()
    prg, learned = None, {}
    try:
        goal, prg, effect = learn_goal(frame, contact_point=default.contact_point, samples=settings.samples,
                                       seed=settings.seed, max_time=settings.learn_time, effect=settings.effect)
        prg.save(out / "prg.json")
        files["prg"] = str(out / "prg.json")
        learned = {"expressions": {k: str(v) for k, v in prg.expressions.items()}, "effect": effect}
        goal_source = "learned"
        log(f"[2/4] learned the PRG of {settings.effect} from {frame.height} trials:")
        for law in prg.expressions.values():
            log(f"        {law}")
        log(f"      goal for {settings.effect} = {effect:.4g} (the cracked trials' median; v_tool "
            f"{goal.meta['v_tool']}): {goal.quantity} {goal.value:.4g} {goal.unit} (± {100 * goal.tolerance:.0f} %), "
            f"direction {[round(float(x), 3) for x in goal.direction]}, d_tool {goal.d_tool:.3f} rad")
    except ToolphysError as exc:
        goal = default
        goal_source = f"default strike goal ({goal.speed:g} m/s down): learning failed: {exc}"
        log(f"[2/4] could not learn a goal ({type(exc).__name__}: {exc}); planning for the default strike goal "
            f"{goal.speed:g} m/s straight down")
    goal.save(out / "goal.json")
    files["goal"] = str(out / "goal.json")
    timings["learn"] = time.perf_counter() - t

    # 3. plan
    t = time.perf_counter()
    parts = candidate_parts(tool, settings.max_parts)
    found = search(robot, tool, goal, out=out / "search", executor=executor, workers=workers, address=address,
                   affordances=parts, functionals=parts, rolls=settings.rolls, knots=settings.knots, seed=settings.seed,
                   progress=progress)
    found.table.write_parquet(out / "strategies.parquet")
    files["strategies"] = str(out / "strategies.parquet")
    best = found.strategies[0]
    valid = sum(s.ok for s in found.strategies)
    timings["plan"] = time.perf_counter() - t
    log(f"[3/4] planned {len(found.strategies)} strategies of {tool.name} for {robot.name}, {valid} valid; best: "
        f"grasp {best.affordance}, strike {best.functional}, roll {best.grasp_roll:.2f} rad, "
        f"cost {best.cost.get('total', float('nan')):.4g} ({best.status})")

    # 4. execute the best
    t = time.perf_counter()
    if best.ok:
        best.vkc = build_vkc(robot, tool, best.affordance, best.functional, best.grasp_roll)
        best.save(out / "best")
        files["best"] = str(out / "best.json")
        files["plan_recording"] = str(record_strategy(best, recordings / "plan.rrd"))
    trial = execute(best, task_path, seed=settings.seed, steps=settings.steps, out=out / "trial" if best.ok else None,
                    record=recordings / "trial.rrd" if best.ok else None, progress=progress)
    if trial.recording:
        files["trial_recording"] = trial.recording
    if trial.trace_path:
        files["trial_trace"] = trial.trace_path
    timings["execute"] = time.perf_counter() - t
    log(f"[4/4] executed the best strategy: {trial.status}"
        + (f", effect {trial.effect} ({trial.pieces} pieces), success {trial.success}" if trial.status == "ok" else
           f": {trial.error}"))

    summary = {
        "settings": {k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(settings).items()},
        "trials": {"simulated": batch.ok, "failed": len(batch.failures), "total": len(specs),
                   "skipped": batch.skipped},
        "goal": goal.to_dict(), "goal_source": goal_source, "learned": learned,
        "plans": {"searched": len(found.strategies), "valid": valid, "best": best.row()},
        "execution": trial.to_dict(), "timings": timings, "wall_time": time.perf_counter() - start,
        "files": files,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str))
    files["summary"] = str(out / "summary.json")
    return PipelineResult(summary=summary, goal=goal, plans=found.table, trial=trial, prg=prg, files=files)
