"""Compiled NLP functions (`toolphys.plan.compiled`): the same optimum as the interpreted problem,
one library per problem, reused."""

import casadi as ca
import numpy as np
import pytest

from toolphys.assets.robots import load_robot
from toolphys.errors import PlanningError
from toolphys.goal import GoalSpec
from toolphys.plan import Planner
from toolphys.plan.compiled import compiled_nlpsol

QUIET = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False}


def _rosenbrock(a: float):
    """min (a − x)² + 100 (y − x²)² s.t. x² + y² ≤ p: a small MX problem with curvature in f and g."""
    x, p = ca.MX.sym("x", 2), ca.MX.sym("p")
    return {"x": x, "p": p, "f": (a - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2, "g": ca.sumsqr(x) - p}


def test_compiled_solver_matches_the_interpreted_one_and_is_cached(tmp_path):
    nlp = _rosenbrock(1.0)
    solver, library = compiled_nlpsol("toy", nlp, QUIET, folder=tmp_path)
    assert library.is_file() and library.parent == tmp_path
    args = {"x0": [-1.2, 1.0], "p": 0.5, "lbg": -np.inf, "ubg": 0.0}
    compiled = solver(**args)
    interpreted = ca.nlpsol("toy", "ipopt", nlp, QUIET)(**args)
    np.testing.assert_allclose(np.array(compiled["x"]), np.array(interpreted["x"]), rtol=1e-10, atol=1e-12)
    # the constraint is active: the optimum lies on the circle x² + y² = 0.5
    assert float(ca.sumsqr(compiled["x"])) == pytest.approx(0.5, abs=1e-7)
    stamp = library.stat().st_mtime_ns
    again, same = compiled_nlpsol("toy", _rosenbrock(1.0), QUIET, folder=tmp_path)
    assert same == library and library.stat().st_mtime_ns == stamp
    _, other = compiled_nlpsol("toy", _rosenbrock(0.5), QUIET, folder=tmp_path)
    assert other != library
    assert not list(tmp_path.glob(".build-*"))


def test_missing_compiler_is_a_planning_error(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(PlanningError, match="gcc"):
        compiled_nlpsol("toy", _rosenbrock(1.0), QUIET, folder=tmp_path / "cache")


@pytest.mark.parametrize("evaluation", [{"compile": True}, {"inline": False}])
def test_compiled_or_mapped_ocp_plans_the_same_strategy(hammer, evaluation):
    """Compiled C and the interpreted mapped MX problem evaluate the inlined SX problem's functions."""
    ur5 = load_robot("ur5")
    goal = GoalSpec(ur5.workspace.target_position + [0.0, 0.0, 0.03], [0.0, 0.0, -1.5], 0.0)
    plans = [Planner(ur5, knots=6, **options).solve(hammer, "handle_side", "face", goal, grasp_roll=np.pi / 2)
             for options in ({}, evaluation)]
    assert plans[0].ok and plans[1].ok
    assert plans[1].cost["total"] == pytest.approx(plans[0].cost["total"], rel=1e-8)
    for key in ("q", "qdot", "u"):
        np.testing.assert_allclose(plans[1].trajectory[key], plans[0].trajectory[key], atol=1e-6)
