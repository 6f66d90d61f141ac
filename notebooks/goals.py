import marimo

__generated_with = "0.26.0"
app = marimo.App(width="medium", app_title="toolphys · goals from a desired effect")


@app.cell
def _():
    import json
    from pathlib import Path

    import marimo as mo
    import numpy as np
    import polars as pl

    from toolphys.evaluate import load_dataset
    from toolphys.learn import PRG, GoalSampler
    from toolphys.learn.explore import (
        SYNTHETIC,
        explore_dataset,
        find_datasets,
        find_prgs,
        search_engine,
        timed_idsr,
    )
    from toolphys.learn.goal_explore import effect_range, goal_figure, goal_table, mean_goal

    RUNS = Path("runs")
    return (
        GoalSampler,
        PRG,
        RUNS,
        SYNTHETIC,
        effect_range,
        explore_dataset,
        find_datasets,
        find_prgs,
        goal_figure,
        goal_table,
        json,
        load_dataset,
        mean_goal,
        mo,
        np,
        pl,
        search_engine,
        timed_idsr,
    )


@app.cell
def _(mo):
    mo.md("""
    # From a desired effect to a goal

    Gaussian mixtures over consecutive pairs of the PRG's chain, (effect, Simulation variables)
    and (Simulation, Action variables), conditioned in closed form: choose the effect you want
    and read off the tool velocity `v_tool` and orientation `d_tool` that produce it: the goal
    for the dataset's median effect first, the desired effect and the PRG's source below.
    """)
    return


@app.cell
def _(RUNS, SYNTHETIC, find_datasets, find_prgs, mo):
    datasets = {"synthetic planted chain (200 trials)": SYNTHETIC, **{f"runs/{k}": str(v) for k, v in find_datasets(RUNS).items()}}
    dataset_choice = mo.ui.dropdown(options=datasets, value="synthetic planted chain (200 trials)", label="dataset")
    prg_choice = mo.ui.dropdown(
        options={"learn it now (IDSR, fast budget)": "", **{f"runs/{k}": str(v) for k, v in find_prgs(RUNS).items()}},
        value="learn it now (IDSR, fast budget)",
        label="PRG",
    )
    return dataset_choice, prg_choice


@app.cell
def _(PRG, explore_dataset, load_dataset, mo, search_engine, timed_idsr):
    @mo.cache
    def learned(source, prg_file):
        """The dataset and its PRG: loaded from ``prg_file``, or learned by IDSR when it is empty."""
        frame = explore_dataset(source, load=load_dataset)
        if prg_file:
            return frame, PRG.load(prg_file)
        return frame, timed_idsr(frame, "effect.pieces", max_time=5.0, engine=search_engine("fast"))[0]

    return (learned,)


@app.cell
def _(GoalSampler, dataset_choice, learned, mo, prg_choice):
    with mo.status.spinner(title="learning the PRG and fitting the mixtures …"):
        frame, prg = learned(dataset_choice.value, prg_choice.value)
        sampler = GoalSampler(frame, prg, seed=0)
    return frame, prg, sampler


@app.cell
def _(effect_range, frame, mo, np, sampler):
    low, high, median = effect_range(frame, sampler.effect)
    step = 10.0 ** np.floor(np.log10((high - low) / 100.0))
    effect = mo.ui.slider(
        float(np.ceil(low / step) * step), float(np.floor(high / step) * step), value=float(np.round(median / step) * step),
        step=float(step), label=f"desired {sampler.effect}", show_value=True, full_width=True,
    )
    n = mo.ui.slider(20, 1000, value=200, step=20, label="goals sampled", show_value=True)
    seed = mo.ui.number(start=0, stop=10_000, value=0, label="seed")
    contact = mo.ui.array([mo.ui.number(value=0.0, step=0.01, label=f"contact {axis} (m)") for axis in "xyz"])
    return contact, effect, n, seed


@app.cell
def _(contact, effect, frame, goal_figure, goal_table, mean_goal, mo, n, pl, sampler, seed):
    draws = sampler.sample_variables(effect.value, n.value, int(seed.value))
    goals = sampler.sample(effect.value, n=n.value, seed=int(seed.value), contact_point=tuple(contact.value))
    samples = goal_table(goals)
    goal = mean_goal(goals, effect.value, target=sampler.effect, contact_point=tuple(contact.value))
    mo.vstack(
        [
            goal_figure(sampler, frame, effect.value, draws),
            mo.md(
                f"**Goal for {sampler.effect} = {effect.value:.3g}**: v_tool = ({goal.v_tool[0]:.3f}, {goal.v_tool[1]:.3f}, "
                f"{goal.v_tool[2]:.3f}) m/s (speed {samples['speed'].mean():.3f} ± {samples['speed'].std():.3f}), "
                f"d_tool = {goal.d_tool:.3f} rad, mean of {len(goals)} samples; the goal is on {goal.quantity} = "
                f"{goal.value:.4g} {goal.unit} (± {100 * goal.tolerance:.0f} %, the samples' spread), the quantity "
                f"the PRG reaches among those the planner can express"
            ),
            mo.ui.table(samples.describe().with_columns(pl.col(pl.Float64).round(4)), selection=None),
        ]
    )
    return goal, samples


@app.cell
def _(goal, json, mo, samples):
    mo.hstack(
        [
            mo.download(data=json.dumps(goal.to_dict(), indent=2).encode(), filename="goal.json", mimetype="application/json", label="Download goal.json"),
            mo.download(data=samples.write_csv().encode(), filename="goal_samples.csv", label="Download the sampled goals (CSV)"),
        ],
        justify="start",
    )
    return


@app.cell
def _(contact, dataset_choice, effect, mo, n, prg, prg_choice, sampler, seed):
    mo.vstack(
        [
            mo.md("## Settings"),
            effect,
            mo.hstack([n, seed, *contact], justify="start", wrap=True),
            mo.hstack([dataset_choice, prg_choice], justify="start", wrap=True),
            mo.md(
                "**Chain**: " + " → ".join(", ".join(f"`{v}`" for v in level) for level in prg.path())
                + f"  \nMixture components: (effect, Simulation) {len(sampler.effect_mixture.weights)}"
                + (f", (Simulation, Action) {len(sampler.action_mixture.weights)}" if sampler.action_mixture is not None else "")
            ),
        ]
    )
    return


if __name__ == "__main__":
    app.run()
