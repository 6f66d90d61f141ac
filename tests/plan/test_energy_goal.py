"""Goals on momentum and kinetic energy (issue 21 §3): the speed follows from the chain's
effective mass, checked against pinocchio (the mass) and a pinocchio rollout of the planned
torques (what the strike delivers)."""

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from tests.plan.rollout import aba_rollout
from toolphys.errors import PlanningError
from toolphys.goal import GOAL_QUANTITIES, GoalSpec
from toolphys.plan import Planner
from toolphys.plan.chain import functional_values
from toolphys.plan.operational_inertia import effective_mass
from toolphys.plan.vkc import build_vkc

KNOTS = 12
ENERGY = 1.5  # J: a hammer at ~2 m/s with ~0.7 kg behind its face


@pytest.fixture(scope="module")
def planner(ur5):
    return Planner(ur5, knots=KNOTS)


def _energy_goal(ur5, energy=ENERGY):
    return GoalSpec(ur5.workspace.target_position + [0.0, 0.0, 0.03], [0.0, 0.0, -1.0], 0.0,
                    quantity="action.kinetic_energy", value=energy)


def test_the_chain_mobility_is_the_inverse_of_pinocchios_effective_mass(planner, ur5, hammer):
    vkc = build_vkc(ur5, hammer, "handle_side", "face", np.pi / 2)
    rng = np.random.default_rng(3)
    for _ in range(4):
        q = rng.uniform(np.maximum(ur5.q_min, -np.pi), np.minimum(ur5.q_max, np.pi))
        d = rng.normal(size=3)
        mobility = float(planner.chain.mobility(q, functional_values(vkc), vkc.payload_values(), d))
        assert 1.0 / mobility == pytest.approx(effective_mass(vkc, q, d), rel=1e-8)


def test_the_speed_law_delivers_the_goal_at_any_mass():
    goals = {
        "action.velocity": GoalSpec([0, 0, 0], [0, 0, -2.0]),
        "action.momentum": GoalSpec([0, 0, 0], [0, 0, -1.0], quantity="action.momentum", value=1.2),
        "action.kinetic_energy": GoalSpec([0, 0, 0], [0, 0, -1.0], quantity="action.kinetic_energy", value=1.2),
    }
    assert set(goals) == set(GOAL_QUANTITIES)
    for goal in goals.values():
        for mass in (0.2, 0.9, 7.0):
            assert goal.delivered(mass, goal.speed_at(mass)) == pytest.approx(goal.value, rel=1e-12)
    light, heavy = (goals["action.kinetic_energy"].speed_at(m) for m in (0.25, 1.0))
    assert light == pytest.approx(2.0 * heavy)  # a quarter of the mass behind the contact: twice the speed
    assert goals["action.velocity"].speed_at(0.25) == goals["action.velocity"].speed_at(1.0) == 2.0


def test_goals_round_trip_and_the_old_form_still_loads(tmp_path):
    goal = GoalSpec([0.1, 0.0, 0.2], [0.0, 0.0, -1.0], 0.1, quantity="action.momentum", value=1.4, tolerance=0.2,
                    max_part_area=4e-4)
    back = GoalSpec.load(goal.save(tmp_path / "goal.json"))
    assert back.to_dict() == goal.to_dict()
    old = GoalSpec.from_dict({"contact_point": [0, 0, 0], "v_tool": [0, 0, -2.5], "d_tool": 0.0})
    assert (old.quantity, old.value, old.tolerance, old.max_part_area) == ("action.velocity", 2.5, 0.0, None)


def test_a_goal_on_a_quantity_the_planner_cannot_express_is_refused():
    with pytest.raises(PlanningError, match="expressible quantities: action.velocity, action.momentum"):
        GoalSpec([0, 0, 0], [0, 0, -1.0], quantity="simulation.stress", value=1e6)
    with pytest.raises(PlanningError, match="needs its value"):
        GoalSpec([0, 0, 0], [0, 0, -1.0], quantity="action.kinetic_energy")
    with pytest.raises(PlanningError, match=r"velocity goal's value is the speed \|v_tool\| = 2.0 m/s"):
        GoalSpec([0, 0, 0], [0, 0, -2.0], value=3.0)
    with pytest.raises(PlanningError, match="positive"):
        GoalSpec([0, 0, 0], [0, 0, -1.0], quantity="action.momentum", value=-1.0)


def _delivered_by_rollout(strategy, robot, goal):
    """The goal's quantity delivered by the planned torques integrated with pinocchio: the
    effective mass and functional-point speed along the goal direction at the rolled-out final state."""
    vkc, tr = strategy.vkc, strategy.trajectory
    q, v = aba_rollout(vkc, robot.q0, tr["t"], tr["u"])
    data = vkc.model.createData()
    fid = vkc.model.getFrameId(vkc.functional_frame)
    pin.computeJointJacobians(vkc.model, data, q)
    J = pin.getFrameJacobian(vkc.model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
    speed = float(goal.direction @ (J @ v))
    M_inv = pin.computeMinverse(vkc.model, data, q)
    M_inv = np.triu(M_inv) + np.triu(M_inv, 1).T
    d = goal.direction
    mass = 1.0 / float(d @ J @ M_inv @ J.T @ d)
    return mass, speed, goal.delivered(mass, speed)


@pytest.mark.parametrize("mode", ["two_step", "in_ocp"])
def test_a_plan_for_an_energy_goal_delivers_its_energy_when_rolled_out(planner, ur5, hammer, mode):
    goal = _energy_goal(ur5)
    s = planner.solve(hammer, "handle_side", "face", goal, grasp_roll=np.pi / 2, goal_mode=mode)
    assert s.ok, s.status
    mass, speed, energy = _delivered_by_rollout(s, ur5, goal)
    assert energy == pytest.approx(ENERGY, rel=0.05)
    assert speed == pytest.approx(math.sqrt(2.0 * ENERGY / mass), rel=0.05)
    assert s.meta["effective_mass"] == pytest.approx(mass, rel=0.05)
    assert s.meta["delivered"] == pytest.approx(ENERGY, rel=1e-4)


def test_less_mass_behind_the_contact_needs_a_faster_strike(planner, ur5, hammer):
    """The face struck with the hammer held by the handle's side or by its top: the two grasps put
    the arm in different poses and so different masses behind the face, and the same energy goal
    asks each for the speed in the ratio √(m_other / m_face)."""
    goal = _energy_goal(ur5)
    face = planner.solve(hammer, "handle_side", "face", goal, grasp_roll=np.pi / 2)
    other = planner.solve(hammer, "handle_top", "face", goal, grasp_roll=0.0)
    assert face.ok and other.ok, (face.status, other.status)
    m_face, m_other = face.meta["effective_mass"], other.meta["effective_mass"]
    assert m_face != pytest.approx(m_other, rel=0.05)
    assert face.meta["strike_speed"] / other.meta["strike_speed"] == pytest.approx(math.sqrt(m_other / m_face), rel=1e-4)


def test_ik_needs_the_payload_for_an_energy_goal(planner, ur5, hammer):
    vkc = build_vkc(ur5, hammer, "handle_side", "face", np.pi / 2)
    with pytest.raises(PlanningError, match="payload"):
        planner.ik.solve(functional_values(vkc), vkc.box_values(), _energy_goal(ur5))


def test_a_striking_part_larger_than_the_goal_allows_is_ruled_out(planner, ur5, hammer):
    """A pressure through a small enough area: a part whose patch exceeds ``max_part_area`` is not
    planned; the same goal with room for it is."""
    face_area = hammer.part("face").area
    tight = dataclasses.replace(_energy_goal(ur5), max_part_area=0.5 * face_area)
    ruled_out = planner.solve(hammer, "handle_side", "face", tight, grasp_roll=np.pi / 2)
    assert ruled_out.status.startswith("invalid: the striking part's area") and "above the goal's" in ruled_out.status
    roomy = dataclasses.replace(tight, max_part_area=2.0 * face_area)
    assert planner.solve(hammer, "handle_side", "face", roomy, grasp_roll=np.pi / 2).ok
    with pytest.raises(PlanningError, match="max_part_area must be a positive area"):
        dataclasses.replace(tight, max_part_area=-1.0)
