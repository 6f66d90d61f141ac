"""The goal explorer's computations (``notebooks/goals.py``): the mixtures a `GoalSampler` fits,
their closed-form conditionals for a desired effect, the sampled goals, and the goal to export.

With the effect ``E``, the PRG's Simulation variables ``S`` and Action variables ``A``
(`toolphys.learn.goal_sampler`):

* ``p(E, S_j)`` is the marginal of the ``(E, S)`` mixture over ``(E, S_j)``;
* ``p(S_j | E = e*)`` is the closed-form conditional of the ``(E, S)`` mixture, marginalised to
  ``S_j``;
* ``p(A_j | S = ŝ)`` is the closed-form conditional of the ``(S, A)`` mixture at
  ``ŝ = E[S | E = e*]``, marginalised to ``A_j``: the Action distribution at the most expected
  Simulation state (the sampled goals also carry the spread of ``S``).

The exported goal is the mean of the sampled goals: ``v_tool = mean(v_tool_i)`` (m/s),
``d_tool = mean(d_tool_i)`` (rad), with their standard deviations in ``meta``, and on the
quantity they share (`toolphys.goal`) ``value = mean(value_i)`` (for a velocity goal the speed
of the mean velocity) with ``tolerance = std / mean`` of the values, and the mean
``max_part_area`` of those that bound it, as the learn job and the pipeline write it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import polars as pl

from toolphys.errors import LearnError
from toolphys.goal import GoalSpec
from toolphys.learn.gmm import GaussianMixture
from toolphys.learn.goal_sampler import GoalSampler

__all__ = [
    "effect_range",
    "density",
    "joint_density",
    "effect_conditional",
    "action_conditional",
    "goal_table",
    "mean_goal",
    "goal_figure",
]


def effect_range(frame: pl.DataFrame, effect: str = "effect.pieces") -> tuple[float, float, float]:
    """``(min, max, median)`` of the column ``effect`` of a dataset."""
    if effect not in frame.columns:
        raise LearnError(f"effect '{effect}' is not a column of the dataset; columns: {frame.columns}")
    values = frame[effect].to_numpy()
    return float(values.min()), float(values.max()), float(np.median(values))


def density(mixture: GaussianMixture, index: int, grid) -> np.ndarray:
    """``p(z_index)`` of a mixture at the points ``grid`` (1-D marginal density)."""
    grid = np.asarray(grid, dtype=float).reshape(-1, 1)
    return np.exp(mixture.marginal([index]).log_pdf(grid))


def joint_density(mixture: GaussianMixture, indices: Sequence[int], x, y) -> np.ndarray:
    """``p(z_i, z_j)`` of a mixture on the grid ``x × y``; shape ``(len(y), len(x))``."""
    X, Y = np.meshgrid(np.asarray(x, float), np.asarray(y, float))
    points = np.column_stack([X.ravel(), Y.ravel()])
    return np.exp(mixture.marginal(list(indices)).log_pdf(points)).reshape(X.shape)


def effect_conditional(sampler: GoalSampler, effect: float) -> GaussianMixture:
    """``p(S | E = effect)`` in closed form, over the sampler's Simulation variables in order."""
    if not np.isfinite(effect):
        raise LearnError(f"desired effect '{sampler.effect}' must be finite, got {effect}")
    return sampler.effect_mixture.condition([0], [float(effect)])


def action_conditional(sampler: GoalSampler, effect: float) -> GaussianMixture:
    """``p(A | S = E[S | E = effect])`` in closed form, over the sampler's Action variables.

    Raises `LearnError` when the PRG reaches no Action variable.
    """
    if sampler.action_mixture is None:
        raise LearnError(f"the PRG of '{sampler.effect}' reaches no Action variable; its chain is {sampler.prg.path()}")
    expected = effect_conditional(sampler, effect).mean()
    return sampler.action_mixture.condition(range(len(sampler.simulation)), expected)


def goal_table(goals: Sequence[GoalSpec]) -> pl.DataFrame:
    """One row per sampled goal: ``v_x, v_y, v_z, speed`` (m/s), ``d_tool`` (rad) and ``value``,
    the goal's quantity in its unit (the speed for a velocity goal)."""
    v = np.array([g.v_tool for g in goals], dtype=float).reshape(-1, 3)
    return pl.DataFrame(
        {
            "v_x": v[:, 0],
            "v_y": v[:, 1],
            "v_z": v[:, 2],
            "speed": np.linalg.norm(v, axis=1),
            "d_tool": np.array([g.d_tool for g in goals], dtype=float),
            "value": np.array([g.value for g in goals], dtype=float),
        }
    )


def mean_goal(goals: Sequence[GoalSpec], effect: float, *, target: str = "effect.pieces", contact_point=(0.0, 0.0, 0.0),
              meta: dict | None = None) -> GoalSpec:
    """The goal to export: the mean of ``goals`` (module doc), for the desired ``effect``;
    ``meta`` adds to what it records (effect, samples, spreads)."""
    if not goals:
        raise LearnError("no sampled goals to average; sample at least one")
    quantities = {g.quantity for g in goals}
    if len(quantities) != 1:
        raise LearnError(f"goals on different quantities cannot be averaged: {sorted(quantities)}")
    v = np.array([g.v_tool for g in goals], dtype=float)
    d = np.array([g.d_tool for g in goals], dtype=float)
    values = np.array([g.value for g in goals], dtype=float)
    quantity = quantities.pop()
    areas = [g.max_part_area for g in goals if g.max_part_area is not None]
    return GoalSpec(
        contact_point=contact_point,
        v_tool=v.mean(axis=0),
        d_tool=float(d.mean()),
        meta={"effect": {target: float(effect)}, "samples": len(goals), "v_tool_std": v.std(axis=0).tolist(),
              "d_tool_std": float(d.std()), **(meta or {})},
        quantity=quantity,
        value=None if quantity == "action.velocity" else float(values.mean()),
        tolerance=float(values.std() / values.mean()),
        max_part_area=float(np.mean(areas)) if areas else None,
    )


def _histogram_with_density(ax, values, mixture, index, name, colour):
    lo, hi = np.percentile(values, [0.5, 99.5])
    pad = 0.25 * (hi - lo) + 1e-9
    grid = np.linspace(lo - pad, hi + pad, 200)
    ax.hist(values, bins=30, density=True, color=colour, alpha=0.35, label="samples")
    ax.plot(grid, density(mixture, index, grid), color=colour, lw=2, label="closed form")
    ax.set_xlabel(name)
    ax.set_ylabel("density")
    ax.legend(fontsize=7)


def goal_figure(sampler: GoalSampler, frame: pl.DataFrame, effect: float, draws: pl.DataFrame):
    """The mixture over (effect, first Simulation variable) with the trials of ``frame`` (the
    sampler's dataset) and the desired ``effect`` marked;
    ``p(S_1 | E = effect)`` and, when learned, ``p(A_1 | S = ŝ)`` (closed form) over the histograms
    of the chain's ``draws`` (`GoalSampler.sample_variables`). A matplotlib Figure."""
    from matplotlib.figure import Figure

    s_name = sampler.simulation[0]
    panels = 3 if sampler.action else 2
    fig = Figure(figsize=(4.2 * panels, 3.6), layout="constrained")
    axes = fig.subplots(1, panels)
    e_data = frame[sampler.effect].to_numpy()
    s_data = frame[s_name].to_numpy()
    x = np.linspace(e_data.min(), e_data.max(), 80)
    y = np.linspace(s_data.min(), s_data.max(), 80)
    ax = axes[0]
    log_p = np.log(joint_density(sampler.effect_mixture, [0, 1], x, y) + 1e-300)
    ax.contourf(x, y, log_p, levels=np.linspace(log_p.max() - 12.0, log_p.max(), 13), cmap="Greens", extend="neither")
    ax.scatter(e_data, s_data, s=6, color="k", alpha=0.5, label="trials")
    ax.axvline(effect, color="#DB4437", lw=2, label=f"desired {effect:.3g}")
    ax.set_xlabel(sampler.effect)
    ax.set_ylabel(s_name)
    ax.set_title(f"ln p({sampler.effect}, {s_name}) and the trials", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    _histogram_with_density(axes[1], draws[s_name].to_numpy(), effect_conditional(sampler, effect), 0, s_name, "#0F9D58")
    axes[1].set_title(f"p({s_name} | {sampler.effect} = {effect:.3g})", fontsize=9)
    if sampler.action:
        a_name = sampler.action[0]
        _histogram_with_density(axes[2], draws[a_name].to_numpy(), action_conditional(sampler, effect), 0, a_name, "#4285F4")
        axes[2].set_title(f"p({a_name} | S = E[S | effect])", fontsize=9)
    return fig
