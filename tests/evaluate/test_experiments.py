"""The paper's experiments at reduced size: rankings, comparisons, Wilson intervals, Table I."""

import dataclasses
import math

import numpy as np
import polars as pl
import pytest

from toolphys import ConfigError, EvaluationError, load_tool
from toolphys.evaluate.experiments import (
    ExperimentSize,
    draw_carrot_cutting,
    draw_human_strategies,
    draw_mimic_vs_best,
    draw_success_rates,
    draw_unconventional_tools,
    wilson_interval,
)
from toolphys.evaluate.experiments.settings import candidate_parts

#: two parts, two rolls, one robot: each search is 4 strategies
TINY = dataclasses.replace(ExperimentSize.quick(), max_parts=2, rolls=(0.0, 0.5 * math.pi), robots=("ur5",), compile=False)


def _is_png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_wilson_interval_matches_the_closed_form_and_covers_the_rate():
    lo, hi = wilson_interval(31, 50)  # the paper's Baxter 62 %
    p, n, z = 0.62, 50, 1.959963984540054
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    assert lo == pytest.approx(centre - half) and hi == pytest.approx(centre + half)
    assert lo < p < hi and 0.47 < lo < 0.49 and 0.74 < hi < 0.76
    assert wilson_interval(0, 10)[0] == 0.0 and wilson_interval(10, 10)[1] == pytest.approx(1.0)
    assert wilson_interval(0, 0) == (0.0, 1.0)
    # coverage: for p = 0.3, n = 40 the interval holds the true p in ≈ 95 % of binomial draws
    k = np.arange(41)
    from scipy.stats import binom

    covered = sum(binom.pmf(j, 40, 0.3) for j in k if wilson_interval(int(j), 40)[0] <= 0.3 <= wilson_interval(int(j), 40)[1])
    assert 0.92 < covered < 0.98
    with pytest.raises(EvaluationError, match=r"successes must lie in \[0, n = 5\], got 6"):
        wilson_interval(6, 5)


def test_candidate_parts_keep_the_persons_parts_and_the_largest():
    hammer = load_tool("hammer")
    parts = candidate_parts(hammer, 3)
    assert len(parts) == 3 and {hammer.human_grasp, hammer.human_strike} <= set(parts)
    others = [p for p in hammer.parts if p.name not in (hammer.human_grasp, hammer.human_strike)]
    assert max(others, key=lambda p: p.area).name in parts
    assert candidate_parts(hammer, None) == [p.name for p in hammer.parts]
    with pytest.raises(ConfigError, match="max_parts must be None or at least 2"):
        ExperimentSize(max_parts=1)


def test_human_strategies_are_ranked_and_the_human_like_one_is_flagged(tmp_path):
    from toolphys.assets.types import Workspace
    from toolphys.evaluate.experiments import human_strategies

    # a high table 0.5 m ahead, where the face strike is reachable at two rolls (1.5π: the right
    # hand's power grip); the cheapest valid strategy is executed on the coarse walnut
    size = dataclasses.replace(TINY, rolls=(0.0, 1.5 * math.pi), knots=12, verified=1)
    r = human_strategies(size=size, n=3, workspace=Workspace(0.95, np.array([0.5, -0.25, 0.95])))
    hammer = load_tool("hammer")
    valid = r.table.filter(pl.col("status") == "ok")
    assert np.all(np.diff(valid["total"].to_numpy()) >= 0)  # cheapest first
    # the person holds the handle anywhere along it, from either side, and strikes with the face
    expected = [a.removesuffix("_back") in hammer.handle and f == hammer.human_strike
                for a, f in zip(r.table["affordance"], r.table["functional"], strict=True)]
    assert r.table["human_like"].to_list() == expected
    assert any(expected) and not all(expected)
    human = valid.with_row_index("i").filter(pl.col("human_like"))
    assert r.human_rank == (int(human["i"][0]) if human.height else None)
    assert r.shown.height <= 4 and r.shown["total"][0] == valid["total"][0] and valid.height >= 2
    assert r.verified == 1 and valid["effect"].null_count() == valid.height - 1
    # the person's face strike at 2.5 m/s cracks the walnut, as the demonstrations' do
    assert valid["human_like"][0] and (valid["effect"][0], valid["produces_effect"][0]) == ("cracked", True)
    assert (r.effective, r.effective_rank) == (1, 0)
    assert _is_png(draw_human_strategies(r, tmp_path / "fig4.png"))
    with pytest.raises(ConfigError, match="verified must be at least 0, got -1"):
        ExperimentSize(verified=-1)


def test_fig4_under_an_energy_goal_ranks_the_person_by_planned_cost():
    """Fig. 4 for a goal on kinetic energy (the form the walnut PRG's goal takes when it reaches
    the energy): each strategy strikes at the speed its effective mass asks for, and the person's
    rank is their place by planned cost among the valid strategies."""
    from toolphys import load_robot, load_target
    from toolphys.assets.types import Workspace
    from toolphys.evaluate.experiments import human_strategies, strike_goal
    from toolphys.goal import GoalSpec

    workspace = Workspace(0.95, np.array([0.5, -0.25, 0.95]))
    arm = dataclasses.replace(load_robot("human_arm"), workspace=workspace)
    energy = GoalSpec([0, 0, 0], [0.0, 0.0, -1.0], quantity="action.kinetic_energy", value=1.0)
    goal = strike_goal(arm, load_target("walnut"), learned=energy)
    size = dataclasses.replace(TINY, rolls=(0.0, 1.5 * math.pi), knots=12, verified=0)
    r = human_strategies(size=size, n=3, workspace=workspace, goal=goal)
    valid = r.table.filter(pl.col("status") == "ok")
    assert valid.height >= 2
    for row in valid.iter_rows(named=True):
        assert row["strike_speed"] == pytest.approx(math.sqrt(2.0 * 1.0 / row["effective_mass"]), rel=1e-4)
    human = valid.with_row_index("i").filter(pl.col("human_like"))
    assert r.human_rank == (int(human["i"][0]) if human.height else None)
    assert np.all(np.diff(valid["total"].to_numpy()) >= 0)


def test_fig4_ranks_every_strategy_and_judges_the_cheapest_by_executing_them():
    """Fig. 4 at the paper's 40 knots, every part and grasp roll, the cheapest executed on the
    coarse walnut with the robot in the loop. The ranking by planned cost puts pounding with the
    butt first (the quickest way to 2.5 m/s); whether each executed strategy produces the effect is
    the simulator's finding, and the effective rank and margin follow from those findings."""
    from toolphys.evaluate.experiments import CHEAPEST_MARGIN, human_strategies

    size = dataclasses.replace(ExperimentSize.quick(), max_parts=None, verified=12)
    r = human_strategies(size=size, executor="local", workers=2)
    hammer = load_tool("hammer")
    valid = r.table.filter(pl.col("status") == "ok")
    assert valid.height >= 50 and r.verified == 12 and r.human_rank < r.verified
    cheapest = valid.row(0, named=True)
    butt = next(p.name for p in hammer.parts if p.normal[0] < -0.9)  # the handle's end, facing −x
    assert (cheapest["functional"], cheapest["human_like"]) == (butt, False)
    executed = valid.head(r.verified)
    assert executed["produces_effect"].null_count() == 0
    effective = executed.filter(pl.col("produces_effect"))
    assert r.effective == effective.height
    human = [i for i, row in enumerate(effective.iter_rows(named=True)) if row["human_like"]]
    assert r.effective_rank == (human[0] if human else None)
    if r.effective_rank is not None:
        assert r.among_the_cheapest == (0.0 <= r.effective_excess <= CHEAPEST_MARGIN)


def test_a_person_holds_a_tool_by_its_handle_or_else_by_its_grasp_part():
    from toolphys.evaluate.experiments import persons_grasps

    hammer, rock = load_tool("hammer"), load_tool("rock")
    assert persons_grasps(hammer) == hammer.handle and hammer.human_grasp in hammer.handle
    assert persons_grasps(rock) == (rock.human_grasp,)


def test_human_placement_ranks_the_person_where_fig4_does_and_finds_nothing_out_of_reach(tmp_path):
    from toolphys.evaluate.experiments import (
        draw_human_placement,
        human_placement,
        human_strategies,
    )

    size = dataclasses.replace(TINY, rolls=(1.5 * math.pi,), knots=12)
    r = human_placement(heights=(0.80,), distances=(0.40, 1.50), size=size)
    assert r.table.height == 2 and r.default == pytest.approx((0.80, 0.40))
    own, far = r.table.row(0, named=True), r.table.row(1, named=True)
    fig4 = human_strategies(size=size)  # the arm's own workspace: the same search
    assert (own["valid"], own["human_rank"]) == (fig4.valid, fig4.human_rank) and own["valid"] > 0
    assert own["best_total"] == pytest.approx(fig4.shown["total"][0])
    # 1.5 m in front of the pelvis is beyond the arm (0.63 m) and the hammer (0.33 m) from the shoulder
    assert (far["valid"], far["human_rank"], far["best"]) == (0, None, None)
    assert _is_png(draw_human_placement(r, tmp_path / "placement.png"))
    with pytest.raises(ConfigError, match=r"distances must be one or more positive lengths \(m\), got \[\]"):
        human_placement(distances=())
    with pytest.raises(ConfigError, match="verified must be at least 0 strategies, got -1"):
        human_placement(heights=(0.80,), distances=(0.40,), size=size, verified=-1)


@pytest.fixture(scope="module")
def mimic():
    from toolphys.evaluate.experiments import mimic_vs_best

    return mimic_vs_best(size=TINY)


def test_best_found_is_no_dearer_than_mimicking_the_person(mimic, tmp_path):
    table = mimic.table
    assert table["planner"].to_list() == ["mimic", "best"]
    mimic_s, best = mimic.strategies[("ur5", "mimic")], mimic.strategies[("ur5", "best")]
    assert mimic_s.goal_mode == "mimic" and best.goal_mode == "in_ocp"
    hammer = load_tool("hammer")
    assert (mimic_s.affordance, mimic_s.functional) == (hammer.human_grasp, hammer.human_strike)
    if mimic_s.ok and best.ok:
        assert mimic.cheaper("ur5") == (best.total < mimic_s.total)
    assert mimic.searches["ur5"].strategies[0] is best
    assert _is_png(draw_mimic_vs_best(mimic, tmp_path / "fig6a.png"))


def test_unconventional_tools_rank_every_object_and_reuse_searches(mimic, tmp_path):
    from toolphys.evaluate.experiments import unconventional_tools

    size = dataclasses.replace(TINY, tools=("hammer", "mallet", "rock"))
    r = unconventional_tools(goals=mimic.goals, size=size, searches={("ur5", "hammer"): mimic.searches["ur5"]})
    assert r.searches[("ur5", "hammer")] is mimic.searches["ur5"]  # not searched again
    ranked = r.table.sort("rank")
    assert sorted(ranked["tool"].to_list()) == ["hammer", "mallet", "rock"]
    valid = ranked.filter(pl.col("status") == "ok")
    assert np.all(np.diff(valid["total"].to_numpy()) >= 0)
    assert ranked["status"].to_list().index("ok") == 0 if valid.height else True
    ranking = r.ranking("ur5")
    assert r.cheaper_than("ur5") == ranking[: ranking.index("hammer")]
    assert _is_png(draw_unconventional_tools(r, tmp_path / "fig7.png"))


def test_under_an_energy_goal_each_objects_speed_follows_from_its_effective_mass(tmp_path):
    """Fig. 7 for a goal on kinetic energy: every object that reaches it strikes at the speed
    ``√(2E*/m_eff)`` of the mass behind its striking part, and delivers E*; the report says which
    objects reach it."""
    from toolphys import load_robot, load_target
    from toolphys.evaluate.experiments import strike_goal, unconventional_tools
    from toolphys.evaluate.report import render_report
    from toolphys.goal import GoalSpec

    ur5 = load_robot("ur5")
    energy = GoalSpec([0, 0, 0], [0.0, 0.0, -1.0], quantity="action.kinetic_energy", value=2.0)
    goal = strike_goal(ur5, load_target("walnut"), learned=energy)
    r = unconventional_tools(goals={"ur5": goal}, size=dataclasses.replace(TINY, tools=("hammer", "rock"), rolls=(0.0,)))
    reached = r.table.filter(pl.col("status") == "ok")
    assert reached.height >= 1
    for row in reached.iter_rows(named=True):
        assert row["strike_speed"] == pytest.approx(math.sqrt(2.0 * 2.0 / row["effective_mass"]), rel=1e-4)
        assert row["delivered"] == pytest.approx(2.0, rel=1e-4)
    text = render_report({"unconventional_tools": r})
    assert "Reach action.kinetic_energy = 2 J: " + ", ".join(reached["tool"].to_list()) in text
    assert _is_png(draw_unconventional_tools(r, tmp_path / "fig7.png"))


def test_carrot_cutting_reports_angles_at_contact(tmp_path):
    from toolphys.evaluate.experiments import carrot_cutting
    from toolphys.evaluate.experiments.carrot_cutting import VARIANTS, contact_angles

    r = carrot_cutting(size=TINY, free_angles=(0.0, 0.5 * math.pi))
    assert r.table["variant"].to_list() == list(VARIANTS)
    knife = load_tool("knife")
    oriented = r.table.row(1, named=True)
    assert oriented["functional"] == knife.human_strike
    for (robot, variant), s in r.strategies.items():
        row = r.table.filter((pl.col("robot") == robot) & (pl.col("variant") == variant)).row(0, named=True)
        if s.ok:
            d_tool, blade = contact_angles(s)
            assert row["d_tool"] == pytest.approx(d_tool)
            if variant != VARIANTS[0]:
                assert d_tool < 1e-3  # the goal's d_tool = 0 holds at contact
            assert math.isnan(blade) == (s.tool == "hammer")
    assert _is_png(draw_carrot_cutting(r, tmp_path / "fig8.png"))


def test_small_table_one_counts_every_trial_with_its_interval_and_figure(tmp_path):
    from toolphys.batch import load_records
    from toolphys.evaluate.experiments import success_rates

    # which planner succeeds is the measurement (issue #20), not asserted here: with the robot in the
    # loop the small table's cells are reported by the report and the closing notes
    size = dataclasses.replace(ExperimentSize.quick(), max_parts=2, rolls=(0.5 * math.pi, math.pi), trials=2,
                               steps=45, robust=1, robust_top=2)
    r = success_rates(out=tmp_path / "t1", size=size, executor="local", workers=2, progress=False,
                      planners=("kinematic", "in_ocp", "robust"))
    table = r.table
    assert table.height == 6 and set(table["robot"]) == {"baxter_right", "ur5"}
    assert (table["trials"] == 2).all()
    assert (table["simulated"] + table["failed"] + table["not_executable"] == table["trials"]).all()
    assert len(load_records(tmp_path / "t1")) == int((table["trials"] - table["not_executable"]).sum())
    for row in table.iter_rows(named=True):
        assert row["ci_low"] <= row["rate"] <= row["ci_high"]
        if row["status"] != "ok":
            assert row["not_executable"] == row["trials"] and row["simulated"] == 0
    ours = table.filter(table["planner"].is_in(["in_ocp", "robust"]))
    assert set(ours["strategy"].str.split("→").list.get(1)) == {load_tool("hammer").human_strike}  # the learned part
    for robot in ("baxter_right", "ur5"):  # the robust one was chosen among our two cheapest, one execution each
        executed = list((tmp_path / "t1" / "searches" / robot / "robust" / "trials").glob("*.json"))
        assert 1 <= len(executed) <= 2
    for row in table.iter_rows(named=True):
        assert r.rate(row["robot"], row["planner"]) == row["rate"]
        if row["planner"] == "in_ocp":
            assert row["mcnemar_p"] is None
        elif row["mcnemar_p"] is not None:
            assert 0.0 <= row["mcnemar_p"] <= 1.0 and row["mcnemar_b"] + row["mcnemar_c"] <= row["trials"]
    simulated = r.trials.filter(pl.col("status") == "ok")
    assert (simulated["delivered_speed"].drop_nulls() >= 0).all()
    seeded = r.trials.filter(pl.col("seed").is_not_null())
    assert (seeded.group_by("trial").agg(pl.col("seed").n_unique())["seed"] == 1).all()  # paired: one seed per trial
    assert _is_png(draw_success_rates(r, tmp_path / "table1.png"))
    with pytest.raises(ConfigError, match="must be a non-empty subset"):
        success_rates(out=tmp_path / "t2", size=size, planners=("random",))
