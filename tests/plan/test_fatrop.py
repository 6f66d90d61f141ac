"""Fatrop on the stage-ordered OCP: the same optimum as IPOPT, and a plan the robot can execute."""

import numpy as np
import pytest

from tests.plan.rollout import aba_rollout, functional_state
from toolphys.errors import PlanningError
from toolphys.plan import Planner
from toolphys.plan.ocp import OCP

KNOTS = 12


@pytest.fixture(scope="module")
def plans(ur5, hammer, goal):
    planners = {s: Planner(ur5, knots=KNOTS, solver=s) for s in ("ipopt", "fatrop")}
    return {(s, mode): planners[s].solve(hammer, "handle_side", "face", goal, grasp_roll=np.pi / 2, goal_mode=mode)
            for s in planners for mode in ("two_step", "in_ocp")}


def test_fatrop_finds_ipopts_optimum_of_the_two_step_problem(plans):
    ipopt, fatrop = plans[("ipopt", "two_step")], plans[("fatrop", "two_step")]
    assert ipopt.ok and fatrop.ok, (ipopt.status, fatrop.status)
    # both stop at a relative tolerance of 1e-6 on the KKT conditions of the same NLP
    assert fatrop.cost["total"] == pytest.approx(ipopt.cost["total"], rel=1e-5)
    np.testing.assert_allclose(fatrop.trajectory["q"], ipopt.trajectory["q"], atol=1e-3)


def test_fatrops_in_ocp_optimum_is_one_for_ipopt_too(plans, ur5, goal):
    """The in-OCP problem is not convex, so the two solvers may stop in different local optima;
    Fatrop's must then be a KKT point of the very NLP IPOPT solves: IPOPT started there stays."""
    from toolphys.plan.chain import functional_values

    s = plans[("fatrop", "in_ocp")]
    assert s.ok and "fallback" not in s.meta, s.status
    assert s.cost["total"] <= plans[("fatrop", "two_step")].cost["total"] * (1 + 1e-9)
    ocp = Planner(ur5, knots=KNOTS).ocp("in_ocp")
    tr = s.trajectory
    a = np.diff(tr["qdot"], axis=0) / np.diff(tr["t"])[:, None]
    again = ocp.solve(s.vkc.payload_values(), functional_values(s.vkc), s.vkc.box_values(), goal,
                      ocp.pack(tr["q"], tr["qdot"], a, tr["t"][-1]))
    assert again.success, again.status
    assert again.total == pytest.approx(s.cost["total"], rel=1e-5)


def test_fatrop_torques_integrated_by_pinocchio_reach_the_goal(plans, ur5, goal):
    s = plans[("fatrop", "in_ocp")]
    tr = s.trajectory
    position, velocity, _ = functional_state(s.vkc, *aba_rollout(s.vkc, ur5.q0, tr["t"], tr["u"]))
    np.testing.assert_allclose(position, goal.contact_point, atol=1e-5)
    np.testing.assert_allclose(velocity, goal.v_tool, atol=1e-4)


def test_stage_layout_round_trips(ur5):
    from toolphys.plan.chain import Chain

    ocp = OCP(Chain(ur5), knots=3, solver="fatrop")
    rng = np.random.default_rng(0)
    q, v, a = rng.normal(size=(4, 6)), rng.normal(size=(4, 6)), rng.normal(size=(3, 6))
    x = ocp.pack(q, v, a, 0.7, 0.2)
    assert x.size == 3 * (ocp.nx + ocp.nu) + ocp.nx
    q2, v2, a2, T = ocp.unpack(x)
    np.testing.assert_array_equal(q2, q)
    np.testing.assert_array_equal(v2, v)
    np.testing.assert_array_equal(a2, a)
    assert T == 0.7
    # the stage rows add up to every constraint but the dynamics
    assert sum(ocp.stage_constraints) + 3 * ocp.nx == ocp.lbg.size


def test_unknown_solver_is_refused_with_the_valid_ones(ur5):
    from toolphys.plan.chain import Chain

    with pytest.raises(PlanningError, match="'snopt' is not one of \\('ipopt', 'fatrop'\\)"):
        OCP(Chain(ur5), knots=3, solver="snopt")
