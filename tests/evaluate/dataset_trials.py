"""Synthetic dataset trials for the dataset tests: a made-up trace in place of a simulation."""

import numpy as np

from tests.sim.tet_grids import box_tets
from toolphys.assets.tet_quality import boundary_faces
from toolphys.assets.types import Material
from toolphys.evaluate.dataset import fragment_fractions, randomize_material, trial_row, trial_seed
from toolphys.sim.effect import Effect, EffectRule
from toolphys.sim.properties import variable_names
from toolphys.sim.trace import Trace

NOMINAL = Material(E=1.0e7, nu=0.3, rho=1000.0, fracture_stretch=1.2, name="test")
#: a trial whose E is below this breaks into two blocks of 2 and 1 cubes
BREAKS_BELOW = 1.0e7


def specs(demos=("d0", "d1"), repeats=2, randomize=0.1, seed=0):
    """Specs shaped like `toolphys.evaluate.dataset.dataset_specs` for made-up demonstrations."""
    out = []
    for name in demos:
        for k in range(repeats):
            s = trial_seed(seed, name, k)
            out.append({
                "task": "synthetic", "task_name": "synthetic", "sim": {}, "effect_rule": {},
                "demo": name, "demo_name": name,
                "observed_effect": "cracked", "repeat": k, "seed": s, "randomize": randomize,
                "material": randomize_material(NOMINAL, randomize, s), "steps": 5, "dt": 1e-3,
            })
    return out


def two_blocks(h=0.01, gap=0.005):
    """A 2-cube and a 1-cube box side by side along x, sharing no vertex."""
    va, ta = box_tets(2, 1, 1, h)
    vb, tb = box_tets(1, 1, 1, h)
    vb = vb + [2 * h + gap, 0.0, 0.0]
    return np.vstack([va, vb]), np.vstack([ta, tb + len(va)]).astype(np.int32)


def synthetic_trace(spec, broken_fraction=0.0, rule=None):
    """``spec['steps']`` frames of every non-blade registry variable, a smooth function of time
    and the material; the block splits in the last frame when E < `BREAKS_BELOW`. Its effect is
    judged as the simulator does, by ``rule`` (default `EffectRule`) on the last frame's fragments
    with ``broken_fraction`` of the interior faces broken."""
    vertices, tets = box_tets(3, 1, 1)
    trace = Trace({"task": spec["task_name"], "seed": spec["seed"]})
    whole = trace.add_topology(tets, boundary_faces(tets))
    last = (vertices, whole)
    if spec["material"]["E"] < BREAKS_BELOW:
        x, split = two_blocks()
        last = (x, trace.add_topology(split, boundary_faces(split)))
    scale = spec["material"]["E"] / NOMINAL.E
    names = [n for n in variable_names(blade=False) if not n.startswith("effect.")]
    for k in range(spec["steps"]):
        t = k * spec["dt"]
        row = {"time": t}
        row.update({n: scale * (i + 1) * np.sin(40.0 * t + i) for i, n in enumerate(names)})
        row["simulation.contact_pairs"] = float(k >= 2)
        x, topology = last if k == spec["steps"] - 1 else (vertices, whole)
        trace.append(row, x, topology)
    trace.effect = Effect.judge(fragment_fractions(trace), rule or EffectRule(), broken_fraction)
    return trace


def synthetic_trial(spec):
    """The dataset row of `synthetic_trace` (judged by the default crack rule)."""
    return trial_row(spec, synthetic_trace(spec))


def sometimes_failing_trial(spec):
    """`synthetic_trial`, except that repeat 1 raises."""
    if spec["repeat"] == 1:
        raise FloatingPointError(f"repeat 1 of {spec['demo_name']} diverged")
    return synthetic_trial(spec)
