import marimo

__generated_with = "0.26.0"
app = marimo.App(width="medium", app_title="toolphys · simulate a trial")


@app.cell
def _():
    from pathlib import Path

    import marimo as mo

    from toolphys.assets import list_demos, list_targets, list_tasks, load_task
    from toolphys.evaluate.explore import (
        CONTACT_FORCE,
        TRACE_COLUMNS,
        find_traces,
        frame_figure,
        frame_summary,
        material_choices,
        run_trial,
        trace_figure,
        trial_outcome,
    )
    from toolphys.record.trace import record_trace
    from toolphys.sim import Trace

    RUNS = Path("runs")
    #: run as a script (`python notebooks/NAME.py`, `app.run()`): compute what the buttons start
    SCRIPT = mo.app_meta().mode == "script"
    return (
        CONTACT_FORCE,
        Path,
        RUNS,
        SCRIPT,
        TRACE_COLUMNS,
        Trace,
        find_traces,
        frame_figure,
        frame_summary,
        list_demos,
        list_targets,
        list_tasks,
        load_task,
        material_choices,
        mo,
        record_trace,
        run_trial,
        trace_figure,
        trial_outcome,
    )


@app.cell
def _(mo):
    mo.md("""
    # Simulate a tool-use trial

    A demonstration's tool strikes the task's target in the FEM + IPC simulator. The coarse
    walnut and a few tens of steps answer in seconds; press **Run trial**, or reload a trace
    saved under `runs/`.
    """)
    return


@app.cell
def _(RUNS, find_traces, list_tasks, mo):
    traces = find_traces(RUNS)
    source = mo.ui.radio(
        options={"run a new trial": "run", **{f"saved: {k}": str(v) for k, v in traces.items()}},
        value="run a new trial",
        label="trace",
    )
    task_choice = mo.ui.dropdown(options=list_tasks(), value="walnut", label="task")
    return source, task_choice


@app.cell
def _(list_demos, list_targets, load_task, material_choices, mo, task_choice):
    task = load_task(task_choice.value)
    demos = list_demos(task.name)
    targets = list_targets()
    coarse = f"{task.target}_coarse"
    demo_choice = mo.ui.dropdown(options=demos, value=demos[0], label="demonstration")
    target_choice = mo.ui.dropdown(options=targets, value=coarse if coarse in targets else task.target, label="target")
    materials = {"the task's material": None, **material_choices()}
    material_choice = mo.ui.dropdown(options=list(materials), value="the task's material", label="material")
    steps = mo.ui.slider(5, 200, value=30, step=5, label="steps (1 ms each)", show_value=True)
    run = mo.ui.run_button(label="Run trial", kind="success")
    return demo_choice, material_choice, materials, run, steps, target_choice, task


@app.cell
def _(demo_choice, material_choice, mo, run, source, steps, target_choice, task_choice):
    mo.vstack(
        [
            source,
            mo.hstack([task_choice, demo_choice, target_choice, material_choice], justify="start", wrap=True),
            mo.hstack([steps, run], justify="start"),
        ]
    )
    return


@app.cell
def _(
    Path,
    RUNS,
    SCRIPT,
    Trace,
    demo_choice,
    material_choice,
    materials,
    mo,
    record_trace,
    run,
    run_trial,
    source,
    steps,
    target_choice,
    task,
):
    if source.value == "run":
        mo.stop(not (run.value or SCRIPT), mo.callout(mo.md("Press **Run trial** to simulate, or pick a saved trace."), kind="info"))
        folder = RUNS / "notebooks" / "simulate" / f"{task.name}-{demo_choice.value}-{target_choice.value}-{steps.value}"
        with mo.status.spinner(title=f"simulating {steps.value} steps of {demo_choice.value} on {target_choice.value} …"):
            trace = run_trial(
                task, demo_choice.value, target=target_choice.value, steps=steps.value,
                material=materials[material_choice.value], out=folder,
            )
    else:
        folder = Path(source.value)
        trace = Trace.load(folder)
    return folder, trace


@app.cell
def _(folder, mo, trace, trial_outcome):
    outcome = trial_outcome(trace)
    mo.vstack(
        [
            mo.hstack(
                [
                    mo.stat(
                        outcome["effect"], label="effect",
                        caption=f"{outcome['rule']} rule: {outcome['broken_fraction']:.1%} of the faces broke",
                    ),
                    mo.stat(str(outcome["pieces"]), label="pieces", caption=f"largest {outcome['largest_fragment']:.0%} of the volume"),
                    mo.stat(f"{outcome['peak_contact_force']:.1f} N", label="peak contact force"),
                    mo.stat(f"{outcome['steps']}", label="steps", caption=f"{outcome['duration'] * 1e3:.0f} ms simulated"),
                ],
                justify="start",
            ),
            mo.md(
                f"Simulated without error; the minimum distance stayed at or above {outcome['min_distance']:.2e} m. "
                f"Trace folder: `{folder}`"
            ),
            mo.download(data=trace.table.write_csv().encode(), filename="trace_table.csv", label="Download the table (CSV)"),
        ]
    )
    return


@app.cell
def _(mo, trace):
    record = mo.ui.run_button(label="Write the rerun recording")
    record
    return (record,)


@app.cell
def _(folder, mo, record, record_trace, trace):
    mo.stop(not record.value)
    recording = record_trace(trace, folder / "trial.rrd")
    mo.md(f"Recording written; open it with `rerun {recording}`")
    return


@app.cell
def _(TRACE_COLUMNS, mo, trace):
    columns = mo.ui.multiselect(
        options=list(trace.table.columns[1:]),
        value=[c for c in TRACE_COLUMNS if c in trace.table.columns][:4],
        label="variables",
    )
    frame = mo.ui.slider(0, trace.n_frames - 1, value=trace.n_frames - 1, label="frame", show_value=True)
    return columns, frame


@app.cell
def _(CONTACT_FORCE, columns, frame, frame_figure, frame_summary, mo, trace, trace_figure):
    row = frame_summary(trace, frame.value)
    mo.hstack(
        [
            mo.vstack([columns, trace_figure(trace, columns.value)]),
            mo.vstack(
                [
                    frame,
                    mo.md(f"**Frame {frame.value}**: t = {row['time']:.4f} s, contact force {row.get(CONTACT_FORCE, float('nan')):.2f} N"),
                    frame_figure(trace, frame.value),
                ]
            ),
        ],
        widths=[3, 2],
    )
    return


if __name__ == "__main__":
    app.run()
