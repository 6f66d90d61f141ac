import marimo

__generated_with = "0.26.0"
app = marimo.App(width="medium", app_title="toolphys · strategies")


@app.cell
def _():
    import math
    from pathlib import Path

    import marimo as mo

    from toolphys.assets import list_robots, list_tools, load_robot, load_tool
    from toolphys.goal import GoalSpec
    from toolphys.plan import build_vkc, search
    from toolphys.plan.explore import (
        configuration_at,
        cost_figure,
        find_goals,
        strike_goal,
        trajectory_figure,
    )
    from toolphys.plan.strategy_search import strategy_combinations
    from toolphys.record.strategy_view import link_hulls, scene_figure

    RUNS = Path("runs")
    #: run as a script (`python notebooks/NAME.py`, `app.run()`): compute what the buttons start
    SCRIPT = mo.app_meta().mode == "script"
    return (
        GoalSpec,
        RUNS,
        SCRIPT,
        build_vkc,
        configuration_at,
        cost_figure,
        find_goals,
        link_hulls,
        list_robots,
        list_tools,
        load_robot,
        load_tool,
        math,
        mo,
        scene_figure,
        search,
        strategy_combinations,
        strike_goal,
        trajectory_figure,
    )


@app.cell
def _(mo):
    mo.md("""
    # Which strategy uses the tool with the least effort?

    Every (grasp part, striking part, grasp roll) of the tool is planned by free-time optimal
    control on the Virtual Kinematic Chain (robot + tool) to reach the goal, and ranked by
    `total = C_u + C_qdot + T`. The defaults try a few combinations with few knots so the search
    answers in seconds; widen them for the full search.
    """)
    return


@app.cell
def _(RUNS, find_goals, list_robots, list_tools, mo):
    robot_choice = mo.ui.dropdown(options=list_robots(), value="ur5", label="robot")
    tool_choice = mo.ui.dropdown(options=list_tools(), value="hammer", label="tool")
    goal_choice = mo.ui.dropdown(
        options={"strike the target straight down": "", **{f"runs/{k}": str(v) for k, v in find_goals(RUNS).items()}},
        value="strike the target straight down",
        label="goal",
    )
    speed = mo.ui.slider(0.5, 5.0, value=3.0, step=0.5, label="strike speed (m/s)", show_value=True)
    mo.hstack([robot_choice, tool_choice, goal_choice, speed], justify="start", wrap=True)
    return goal_choice, robot_choice, speed, tool_choice


@app.cell
def _(GoalSpec, goal_choice, load_robot, load_tool, mo, robot_choice, speed, strike_goal, tool_choice):
    robot = load_robot(robot_choice.value)
    tool = load_tool(tool_choice.value)
    goal = GoalSpec.load(goal_choice.value) if goal_choice.value else strike_goal(robot, speed=speed.value)
    parts = [p.name for p in tool.parts]
    affordances = mo.ui.multiselect(options=parts, value=[parts[0], parts[-1]], label="grasp parts")
    functionals = mo.ui.multiselect(options=parts, value=parts[:1] + parts[-2:], label="striking parts")
    rolls = mo.ui.slider(1, 4, value=1, label="grasp rolls per turn", show_value=True)
    knots = mo.ui.slider(10, 60, value=15, step=5, label="knots", show_value=True)
    goal_mode = mo.ui.dropdown(options=["in_ocp", "two_step"], value="in_ocp", label="goal mode")
    run = mo.ui.run_button(label="Run the search", kind="success")
    mo.vstack(
        [
            mo.md(
                f"Goal: contact point {tuple(round(float(c), 3) for c in goal.contact_point)} m, "
                f"v_tool {tuple(round(float(v), 3) for v in goal.v_tool)} m/s, d_tool {goal.d_tool:.3f} rad"
            ),
            mo.hstack([affordances, functionals], justify="start", wrap=True),
            mo.hstack([rolls, knots, goal_mode, run], justify="start", wrap=True),
        ]
    )
    return affordances, functionals, goal, goal_mode, knots, robot, rolls, run, tool


@app.cell
def _(
    SCRIPT,
    affordances,
    functionals,
    goal,
    goal_mode,
    knots,
    math,
    mo,
    robot,
    rolls,
    run,
    search,
    strategy_combinations,
    tool,
):
    mo.stop(not (run.value or SCRIPT), mo.callout(mo.md("Press **Run the search** to plan every combination."), kind="info"))
    roll_values = tuple(2 * math.pi * k / rolls.value for k in range(rolls.value))
    total = len(strategy_combinations(tool, affordances=affordances.value, functionals=functionals.value, rolls=roll_values))
    with mo.status.progress_bar(total=max(total, 1), title=f"{robot.name} + {tool.name}", subtitle="solving strategies") as bar:
        done = [0]

        def progress(n_done, n_total):
            bar.update(increment=n_done - done[0])
            done[0] = n_done

        result = search(
            robot, tool, goal, affordances=affordances.value, functionals=functionals.value, rolls=roll_values,
            goal_mode=goal_mode.value, knots=knots.value, progress=progress,
        )
    return (result,)


@app.cell
def _(cost_figure, mo, result):
    ranked = result.table.select("rank", "affordance", "functional", "grasp_roll", "status", "C_u", "C_qdot", "T", "total", "solve_time")
    table = mo.ui.table(ranked, selection="single", initial_selection=[0], page_size=10, label="ranked strategies (select one)")
    mo.vstack(
        [
            mo.md(f"## Ranked strategies\n\n{(ranked['status'] == 'ok').sum()} of {ranked.height} valid."),
            table,
            cost_figure(ranked),
            mo.download(data=ranked.write_csv().encode(), filename="strategies.csv", label="Download the ranked table (CSV)"),
        ]
    )
    return (table,)


@app.cell
def _(build_vkc, link_hulls, mo, result, robot, table, tool):
    chosen = table.value
    rank = int(chosen["rank"][0]) if chosen is not None and chosen.height else 0
    strategy = result.strategies[rank]
    mo.stop(not strategy.ok, mo.callout(mo.md(f"Strategy #{rank} is invalid: {strategy.status}"), kind="warn"))
    vkc = build_vkc(robot, tool, strategy.affordance, strategy.functional, strategy.grasp_roll)
    hulls = link_hulls(robot)
    duration = float(strategy.trajectory["t"][-1])
    time_slider = mo.ui.slider(0.0, duration, value=duration, step=duration / 50, label="time (s)", show_value=True, full_width=True)
    return hulls, rank, strategy, time_slider, vkc


@app.cell
def _(configuration_at, goal, hulls, mo, rank, scene_figure, strategy, time_slider, trajectory_figure, vkc):
    q, qdot = configuration_at(strategy, time_slider.value)
    mo.vstack(
        [
            mo.md(f"## Strategy #{rank}: grasp {strategy.affordance}, strike {strategy.functional}, roll {strategy.grasp_roll:.2f} rad"),
            time_slider,
            mo.md(f"**At t = {time_slider.value:.3f} s**: q = {[round(float(v), 3) for v in q]} rad"),
            mo.hstack(
                [
                    trajectory_figure(strategy, marker=time_slider.value),
                    scene_figure(vkc, q, qdot, hulls=hulls, goal=goal, title=f"t = {time_slider.value:.3f} s"),
                ],
                widths=[1, 1],
            ),
        ]
    )
    return


if __name__ == "__main__":
    app.run()
