"""The resumable strategy store (`toolphys.plan.strategy_store`) and `Strategy` files (issue #23)."""

import math

import numpy as np

from toolphys.plan import Strategy, load_strategies, save_strategy


def _strategy(roll=0.0, affordance="p2", functional="p6") -> Strategy:
    """A valid strategy with a tiny synthetic trajectory: 3 intervals of a 2-joint arm."""
    t = np.linspace(0.0, 0.6, 4)
    q = np.column_stack([np.sin(t + roll), np.cos(t)])
    qdot = np.column_stack([np.cos(t + roll), -np.sin(t)])
    u = np.array([[1.0, -2.0], [0.5, 0.25], [-1.5, 3.0]]) + roll
    cost = {"C_u": 1.25 + roll, "C_qdot": 0.5, "T": 0.6, "total": 2.35 + roll}
    return Strategy(robot="ur5", tool="hammer", affordance=affordance, functional=functional, grasp_roll=roll,
                    goal_mode="in_ocp", trajectory={"t": t, "q": q, "qdot": qdot, "u": u}, cost=cost, status="ok",
                    meta={"knots": 3})


def _assert_same(a: Strategy, b: Strategy) -> None:
    for key in ("t", "q", "qdot", "u"):
        np.testing.assert_array_equal(a.trajectory[key], b.trajectory[key])
    assert (a.robot, a.tool, a.affordance, a.functional, a.grasp_roll, a.goal_mode, a.status, a.cost, a.meta) == (
        b.robot, b.tool, b.affordance, b.functional, b.grasp_roll, b.goal_mode, b.status, b.cost, b.meta)


def test_strategy_save_keeps_the_digits_of_a_stem(tmp_path):
    strategy = _strategy(0.785398)
    assert strategy.save(tmp_path / "p2__p6__0.785398") == tmp_path / "p2__p6__0.785398.json"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p2__p6__0.785398.json", "p2__p6__0.785398.parquet"]
    _assert_same(Strategy.load(tmp_path / "p2__p6__0.785398"), strategy)
    _assert_same(Strategy.load(tmp_path / "p2__p6__0.785398.json"), strategy)
    _assert_same(Strategy.load(tmp_path / "p2__p6__0.785398.parquet"), strategy)
    assert strategy.save(tmp_path / "p2__p6__0.785398.parquet") == tmp_path / "p2__p6__0.785398.json"
    assert len(list(tmp_path.iterdir())) == 2


def test_eight_rolls_over_a_turn_are_eight_strategies(tmp_path):
    rolls = [2 * math.pi * k / 8 for k in range(8)]
    paths = [save_strategy(_strategy(roll), tmp_path) for roll in rolls]
    assert len(set(paths)) == 8 and all(p.is_file() and p.suffix == ".json" for p in paths)
    assert len(list(tmp_path.glob("*.json"))) == 8 and len(list(tmp_path.glob("*.parquet"))) == 8
    loaded = load_strategies(tmp_path)
    assert set(loaded) == {("p2", "p6", roll) for roll in rolls}
    for (affordance, functional, roll), strategy in loaded.items():
        assert (strategy.affordance, strategy.functional, strategy.grasp_roll) == (affordance, functional, roll)


def test_saving_again_replaces_and_leaves_no_temporary_files(tmp_path):
    save_strategy(_strategy(0.5), tmp_path)
    again = _strategy(0.5)
    again.cost = {**again.cost, "total": 9.0}
    save_strategy(again, tmp_path)
    assert len(list(tmp_path.iterdir())) == 2 and not list(tmp_path.glob(".*"))
    assert load_strategies(tmp_path)[("p2", "p6", 0.5)].cost["total"] == 9.0


def test_leftover_temporary_files_and_a_json_without_its_parquet_are_ignored(tmp_path):
    kept = _strategy(0.0)
    save_strategy(kept, tmp_path)
    _strategy(1.0).save(tmp_path / ".tmp-p2__p6__1.0")  # an interrupted save, before its renames
    (tmp_path / ".tmp-p2__p6__2.0.json").write_text("{")  # a half-written one
    save_strategy(_strategy(3.0), tmp_path).with_suffix(".parquet").unlink()  # its parquet is gone
    loaded = load_strategies(tmp_path)
    assert list(loaded) == [("p2", "p6", 0.0)]
    _assert_same(loaded[("p2", "p6", 0.0)], kept)


def test_round_trip_keeps_trajectory_and_cost(tmp_path):
    strategy = _strategy(2 * math.pi / 3, affordance="p2_back", functional="p1")
    save_strategy(strategy, tmp_path / "strategies")  # the folder is created
    (loaded,) = load_strategies(tmp_path / "strategies").values()
    _assert_same(loaded, strategy)
    assert loaded.trajectory["u"].shape == (3, 2) and loaded.total == strategy.total


def test_a_missing_folder_holds_no_strategies(tmp_path):
    assert load_strategies(tmp_path / "nothing") == {}
