"""Material calibration: the Young's modulus and fracture stretch that reproduce observed effects.

The paper tunes the walnut's stiffness and fracture limit until simulated effects match the
observed ones. `calibrate` searches a grid of ``(E, fracture_stretch)``: for every candidate
material it finds which demonstrations the simulation labels as the people did, and keeps the
material that reproduces the most labels.

For an ordered rule (``crack``: uncracked < cracked < smashed) the status grows with the strike
speed, so the demonstrations are sorted by speed and the two label boundaries are found by
bisection (≈ 2 log₂ n simulations per material instead of n); a demonstration between two
simulated ones with the same status is predicted to have it too. A simulation that fails (its
error is kept) is labelled ``failed``, which matches no observation; the bisection ranks it with
the strongest status, the only place a diverging strike can sit in the order. For the ``cut``
rule every demonstration (or the first ``max_demos`` by name) is simulated. All simulations of a
round run in parallel through `toolphys.batch.run_batch`, so a calibration resumes
where it stopped.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from toolphys.errors import ConfigError

__all__ = ["CalibrationResult", "calibrate", "calibration_trial", "write_material", "plot_calibration"]


def calibration_trial(spec: dict) -> dict:
    """Simulate one demonstration with one material; its status and strike figures."""
    from toolphys.sim.simulation import simulate

    trace = simulate(spec["task"], spec["demo"], steps=spec["steps"], material=spec["material"],
                     target=spec["target"], progress=False)
    effect = trace.effect
    table = trace.table
    return {"status": effect.status, "pieces": effect.pieces, "broken_fraction": effect.broken_fraction,
            "peak_speed": float(table["action.velocity"].max()),
            "peak_force": float(table["simulation.contact_force"].max())}


@dataclass
class CalibrationResult:
    """Outcome of `calibrate`.

    materials : the candidates, dicts with ``E`` (Pa) and ``fracture_stretch``.
    accuracy : share of the demonstrations' labels each candidate reproduces.
    simulated : per candidate, ``{demo name: trial result}`` of the demonstrations simulated.
    predicted : per candidate, ``{demo name: label}`` for every demonstration.
    best : index of the best candidate.  observed : ``{demo name: label}``.  speeds : strike
    speeds (m/s) of the demonstrations.
    """

    task: str
    materials: list
    accuracy: list
    simulated: list
    predicted: list
    observed: dict
    speeds: dict
    best: int
    meta: dict = field(default_factory=dict)

    @property
    def best_material(self) -> dict:
        return self.materials[self.best]


def _levels(rule):
    return {label: i for i, label in enumerate(rule.statuses)}


def _bisection_queries(levels: dict[int, int], n: int) -> set[int]:
    """Next indices to simulate to locate the first index at level ≥ 1 and ≥ 2."""
    queries = set()
    for bound in (1, 2):
        below = [i for i, lv in levels.items() if lv < bound]
        lo = max(below, default=-1)
        above = [i for i, lv in levels.items() if lv >= bound and i > lo]
        hi = min(above, default=n)
        if hi - lo > 1:
            queries.add((lo + hi) // 2)
    return queries


def _predict(levels: dict[int, int], n: int) -> list[int]:
    out = []
    for i in range(n):
        if i in levels:
            out.append(levels[i])
            continue
        lower = max((j for j in levels if j < i), default=None)
        out.append(levels[lower] if lower is not None else 0)
    return out


def calibrate(task, *, E_values, stretch_values, target=None, steps=None, max_demos=None, out,
              executor="local", workers=None, address=None, progress=True) -> CalibrationResult:
    """Search the grid ``E_values × stretch_values`` (Pa × dimensionless) for the task's target.

    ``target`` simulates another target (e.g. a coarse mesh); ``steps`` shortens the trials;
    ``out`` holds the resumable trial records.
    """
    from toolphys.assets import list_demos, load_demo
    from toolphys.assets.task import load_task
    from toolphys.batch import run_batch
    from toolphys.sim.effect import effect_rule

    task_obj = load_task(task)
    rule = effect_rule(task_obj)
    if not E_values or not stretch_values:
        raise ConfigError("calibrate needs at least one E value and one fracture stretch value")
    if any(e <= 0 for e in E_values) or any(s <= 1 for s in stretch_values):
        raise ConfigError(f"E must be > 0 Pa and fracture stretch > 1; got E {E_values}, stretch {stretch_values}")
    demos = [load_demo(name) for name in list_demos(task_obj.name)]
    ordered = rule.kind == "crack"
    demos = sorted(demos, key=lambda d: d.meta.get("strike_speed", 0.0)) if ordered else demos[:max_demos]
    names = [d.name for d in demos]
    levels_of = _levels(rule)
    unknown = sorted({d.effect for d in demos} - set(levels_of))
    if unknown:
        raise ConfigError(f"demonstration labels {unknown} are not statuses of the task's rule {rule.statuses}")
    materials = [{"E": float(e), "fracture_stretch": float(s)} for e in E_values for s in stretch_values]
    known: list[dict[int, dict]] = [{} for _ in materials]

    def spec(m, i):
        return {"task": task_obj.name, "demo": names[i], "material": materials[m], "steps": steps,
                "target": target or task_obj.target}

    rounds = 0
    while True:
        wanted = []
        for m in range(len(materials)):
            if ordered:
                levels = {i: levels_of[r["status"]] for i, r in known[m].items()}
                queries = _bisection_queries(levels, len(names))
            else:
                queries = set(range(len(names))) - set(known[m])
            wanted += [(m, i) for i in sorted(queries)]
        if not wanted:
            break
        rounds += 1
        report = run_batch(calibration_trial, [spec(m, i) for m, i in wanted], Path(out), executor=executor,
                           workers=workers, address=address, progress=progress,
                           description=f"calibrate round {rounds}")
        for (m, i), record in zip(wanted, report.records, strict=True):
            known[m][i] = record.result if record.status == "ok" else {"status": rule.statuses[-1],
                                                                       "error": record.error}
    observed = {d.name: d.effect for d in demos}
    accuracy, predicted = [], []
    for m in range(len(materials)):
        levels = {i: levels_of[r["status"]] for i, r in known[m].items()}
        labels = ([rule.statuses[lv] for lv in _predict(levels, len(names))] if ordered
                  else [known[m][i]["status"] for i in range(len(names))])
        labels = ["failed" if "error" in known[m].get(i, {}) else label for i, label in enumerate(labels)]
        predicted.append(dict(zip(names, labels, strict=True)))
        accuracy.append(float(np.mean([labels[i] == demos[i].effect for i in range(len(names))])))
    best = int(np.argmax(accuracy))
    return CalibrationResult(
        task=task_obj.name, materials=materials, accuracy=accuracy,
        simulated=[{names[i]: r for i, r in k.items()} for k in known], predicted=predicted,
        observed=observed, speeds={d.name: float(d.meta.get("strike_speed", np.nan)) for d in demos}, best=best,
        meta={"rounds": rounds, "target": target or task_obj.target, "steps": steps,
              "simulations": sum(len(k) for k in known)},
    )


def write_material(task, material: dict, *, comment: str = "", target: str | None = None) -> Path:
    """Write ``material`` (E, fracture_stretch; ν and ρ kept from the target) as the task TOML's
    ``[material]`` table, replacing any previous one; with ``target`` (another mesh than the
    task's), as that target's own ``material.toml`` instead."""
    from toolphys.assets.targets import load_target, save_material, targets_dir
    from toolphys.assets.task import MATERIAL_SECTION, load_task

    task_obj = load_task(task)
    if target is not None and target != task_obj.target:
        base = load_target(target).material
        mat = dataclasses.replace(base, E=material["E"], fracture_stretch=material["fracture_stretch"],
                                  name=f"{target} (calibrated)")
        return save_material(mat, targets_dir() / target / "material.toml", comment=comment,
                             source="python -m toolphys.run calibrate")
    base = task_obj.material or load_target(task_obj.target).material
    mat = dataclasses.replace(base, E=material["E"], fracture_stretch=material["fracture_stretch"],
                              name=f"{task_obj.target} (calibrated)")
    table = (f"[material]  # {comment}\n" if comment else "[material]\n") + (
        f"E = {mat.E!r}                # Pa\nnu = {mat.nu!r}\nrho = {mat.rho!r}             # kg/m³\n"
        f"fracture_stretch = {mat.fracture_stretch!r}\nname = \"{mat.name}\"\n")
    text = task_obj.path.read_text()
    text = (MATERIAL_SECTION.sub(table, text) if MATERIAL_SECTION.search(text)
            else text.rstrip("\n") + "\n\n" + table)
    task_obj.path.write_text(text)
    return task_obj.path


def plot_calibration(result: CalibrationResult, path) -> Path:
    """PNG: simulated status against the strike speed for every tried material, observed labels
    on top; the legend gives each material's accuracy."""
    from matplotlib.figure import Figure

    from toolphys.figure_file import save_figure

    statuses = list(dict.fromkeys([*result.observed.values(), *(r["status"] for s in result.simulated for r in s.values())]))
    fig = Figure(figsize=(8, 4.5))
    ax = fig.subplots()
    speeds = result.speeds
    names = list(result.observed)
    ax.scatter([speeds[n] for n in names], [statuses.index(result.observed[n]) + 0.25 for n in names],
               marker="|", s=200, color="k", label="observed label")
    offsets = np.linspace(-0.2, 0.2, len(result.materials))
    for m, (material, accuracy) in enumerate(zip(result.materials, result.accuracy, strict=True)):
        sim = result.simulated[m]
        ax.scatter([speeds[n] for n in sim], [statuses.index(r["status"]) + offsets[m] for r in sim.values()],
                   s=18, label=f"E={material['E']:.1e} Pa, s={material['fracture_stretch']:.3f}: {accuracy:.0%}"
                   + (" (best)" if m == result.best else ""))
    ax.set_yticks(range(len(statuses)), statuses)
    ax.set_xlabel("peak tool speed of the demonstration (m/s)")
    ax.set_title(f"{result.task}: simulated effect by material")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    return save_figure(fig, path)
