"""``python -m toolphys.run bench sim``: the speed of one walnut trial and of its parts.

The 1229-vertex walnut struck by the default hammer demonstration (the first walnut
demonstration) for the task's 200 steps of 1 ms; ``quick`` uses the coarse walnut and 30 steps.
Reports the wall and CPU time per trial (the machine is shared: CPU time is the cost without
the other jobs, with the 1-minute load average beside it), Newton iterations per step, the split between assembly
(gradients, Hessians, sparse assembly), linear solve, CCD and line search, the linear solvers
measured on one of the trial's own Newton matrices, and our contact kernels against ipctk on
the trial's collision set (`toolphys.sim.contact_benchmark`). A second run of the same trial
with fracture and property extraction on (`simulate`'s default observers) gives their cost: the
time spent in the observers themselves as a share of the bare trial, and the whole trial's
difference (which also holds the physics that fracture changes).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

__all__ = ["run"]


def _solver_times(sim, potential, y, repeats=3) -> dict:
    from toolphys.sim.newton import SPDSolver, available_linear_solvers

    _, H = potential.gradient_hessian(y)
    rhs = np.ones(H.shape[0])
    out = {"matrix_size": int(H.shape[0]), "matrix_nnz": int(H.nnz)}
    for kind in available_linear_solvers():
        solver = SPDSolver(kind)
        solver.factorize(H)(rhs)
        best = np.inf
        for _ in range(repeats):
            H2 = H.copy()
            t = time.perf_counter()
            solver.factorize(H2)(rhs)
            best = min(best, time.perf_counter() - t)
        out[f"{kind}_factor_solve_s"] = best
    return out


def run(quick: bool, out: Path) -> dict:
    """Run the benchmark; returns the figures (also written by the bench job)."""
    import toolphys
    from toolphys.assets.demos import list_demos
    from toolphys.assets.task import load_task
    from toolphys.sim.scene import build_scene
    from toolphys.sim.settings import SimSettings
    from toolphys.sim.simulation import Simulation, _StepPotential

    task = load_task("walnut")
    settings = SimSettings.from_dict(task.sim)
    target_name = "walnut_coarse" if quick else task.target
    steps = 30 if quick else settings.steps
    settings = settings.replace(steps=steps)
    demo = toolphys.load_demo(list_demos("walnut")[0])
    target = toolphys.load_target(target_name)
    tool = toolphys.load_tool(demo.tool)
    scene = build_scene(target, tool, demo, settings)

    t0 = time.perf_counter()
    cpu0 = time.process_time()
    sim = Simulation(scene)
    snapshots = []

    def keep_strike_state(s, row):
        if row["simulation.contact_force"] > 0 and not snapshots:
            snapshots.append((s.x.copy(), s.v.copy(), s.q.copy(), s.qdot.copy(), s.time))

    sim.observers.append(keep_strike_state)
    trace = sim.run(progress=False, out=out / "trace")
    wall = time.perf_counter() - t0
    cpu = time.process_time() - cpu0
    table = trace.table
    newton = table["newton_iterations"].to_numpy()[1:]
    figures = {
        "target": target_name,
        "vertices": int(target.vertices.shape[0]),
        "tets": int(target.tets.shape[0]),
        "tool_vertices": int(scene.tool.n_vertices),
        "demo": demo.name,
        "steps": int(steps),
        "dt_s": settings.dt,
        "wall_time_per_trial_s": round(wall, 2),
        "wall_time_per_step_ms": round(1e3 * wall / steps, 1),
        # CPU time of this process: what the trial costs without the other jobs sharing the cores
        "cpu_time_per_trial_s": round(cpu, 2),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "newton_factorizations_total": int(table["newton_factorizations"].sum()),
        "newton_iterations_per_step_mean": round(float(newton.mean()), 2),
        "newton_iterations_per_step_max": int(newton.max()),
        "newton_iterations_total": int(newton.sum()),
        "peak_contact_force_N": round(float(table["simulation.contact_force"].max()), 2),
    }
    for key, value in sim.timings.items():
        figures[f"time_{key}_s"] = round(value, 2)
    figures["time_other_s"] = round(wall - sum(sim.timings.values()), 2)
    figures["linear_solver"] = sim.solver.kind
    if snapshots:
        x, v, q, qdot, t = snapshots[0]
        sim.x, sim.v, sim.q, sim.qdot, sim.time = x, v, q, qdot, t
        potential = _StepPotential(sim)
        y = sim._y()
        figures.update({f"solver_{k}": v for k, v in _solver_times(sim, potential, y).items()})
        try:
            from toolphys.sim.contact_benchmark import compare_with_ipctk
        except ImportError as exc:
            figures["contact_vs_ipctk"] = f"unavailable: {exc}"
        else:
            X0 = sim.full_positions(x, q)
            X1 = sim.full_positions(x + settings.dt * v, q + settings.dt * qdot)
            ratios = compare_with_ipctk(sim.collision_mesh, X0, X1, settings.dhat)
            figures.update({f"contact_{k}": v for k, v in ratios.items()})
    figures.update(_observer_cost(scene, tool, demo, out, cpu))
    return figures


def _observer_cost(scene, tool, demo, out: Path, bare_cpu: float) -> dict:
    """CPU time of the trial with fracture and properties, and of the observers alone (s)."""
    from toolphys.sim.simulation import Simulation, default_observers

    spent = {}

    def timed(observer):
        name = type(observer).__name__

        def call(sim, row):
            t = time.process_time()
            observer(sim, row)
            spent[name] = spent.get(name, 0.0) + time.process_time() - t

        return call

    cpu0 = time.process_time()
    sim = Simulation(scene, [timed(o) for o in default_observers(scene, tool, demo)])
    trace = sim.run(progress=False, out=out / "trace-fracture")
    cpu = time.process_time() - cpu0
    observers = sum(spent.values())
    return {
        "with_fracture_cpu_time_per_trial_s": round(cpu, 2),
        "with_fracture_pieces": int(trace.table["effect.pieces"][-1]),
        **{f"observer_{name}_cpu_s": round(value, 2) for name, value in spent.items()},
        "fracture_and_properties_overhead_pct": round(100.0 * observers / bare_cpu, 1),
        "whole_trial_difference_pct": round(100.0 * (cpu - bare_cpu) / bare_cpu, 1),
    }
