"""The mass behind a strike (issue 21 §1): the rigid-body effective mass against its closed forms
and pinocchio's free-flyer, the hand-held inertia against point masses, the registry's columns
against their definitions, and the edge radius against a blade of known thickness."""

import numpy as np
import pinocchio as pin
import pytest
import trimesh

from toolphys import load_tool
from toolphys.assets.types import Part, Tool
from toolphys.sim.properties import variable
from toolphys.sim.property_observer import HeldStrikeMass, edge_radius
from toolphys.sim.simulation import simulate
from toolphys.sim.strike_inertia import HAND_MASS, held_inertia, rigid_effective_mass


def _rod(mass=1.2, length=0.4):
    """A slender uniform rod along x, centred at the origin."""
    return mass, np.zeros(3), np.diag([1e-9, mass * length**2 / 12, mass * length**2 / 12])


def test_the_centre_of_mass_feels_the_whole_mass_and_a_rods_end_a_quarter():
    m, c, I = _rod()
    assert rigid_effective_mass(m, c, I, c, [0, 0, -1]) == pytest.approx(m)
    assert rigid_effective_mass(m, c, I, [0.2, 0, 0], [0, 0, -1]) == pytest.approx(m / 4)
    assert rigid_effective_mass(m, c, I, [0.2, 0, 0], [1, 0, 0]) == pytest.approx(m)  # along the lever: no rotation


def test_the_effective_mass_equals_pinocchios_free_flyer():
    rng = np.random.default_rng(7)
    A = rng.normal(size=(3, 3))
    inertia = A @ A.T + 0.01 * np.eye(3)
    mass, com = 0.8, np.array([0.1, -0.02, 0.03])
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "free")
    model.appendBodyToJoint(joint, pin.Inertia(mass, com, inertia), pin.SE3.Identity())
    point = np.array([0.3, 0.05, -0.04])
    model.addFrame(pin.Frame("point", joint, 0, pin.SE3(np.eye(3), point), pin.FrameType.OP_FRAME))
    data = model.createData()
    q = pin.neutral(model)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    J = pin.getFrameJacobian(model, data, model.getFrameId("point"), pin.LOCAL_WORLD_ALIGNED)[:3]
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    for _ in range(3):
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        expected = 1.0 / float(d @ J @ np.linalg.solve(M, J.T @ d))
        assert rigid_effective_mass(mass, com, inertia, point, d) == pytest.approx(expected, rel=1e-9)


def test_the_held_inertia_is_the_two_body_inertia_about_their_common_centre():
    """Tool and hand as two point masses (the tool's own inertia zero): ``I = μ |u|² (1 − ûûᵀ)``
    with ``μ`` the reduced mass and ``u`` the vector between them."""
    tool = type("PointTool", (), {"mass": 0.6, "center_of_mass": np.array([0.2, 0.0, 0.0]), "inertia": np.zeros((3, 3))})
    grip = np.array([0.0, 0.0, 0.05])
    M, c, I = held_inertia(tool, grip, hand_mass=0.4)
    u = grip - tool.center_of_mass
    mu = 0.6 * 0.4 / 1.0
    assert M == pytest.approx(1.0)
    np.testing.assert_allclose(c, (0.6 * tool.center_of_mass + 0.4 * grip) / 1.0)
    np.testing.assert_allclose(I, mu * (u @ u * np.eye(3) - np.outer(u, u)), atol=1e-15)
    assert HAND_MASS == pytest.approx(0.0061 * 75.0)  # de Leva 1996, 75 kg body


def test_a_held_tool_gives_the_same_mass_whichever_way_it_is_turned():
    hammer = load_tool("hammer")
    grip, face = hammer.part(hammer.human_grasp).center, hammer.part(hammer.human_strike).center
    held = HeldStrikeMass(hammer, grip, face)
    d_tool = np.array([0.3, -0.2, -0.9]) / np.linalg.norm([0.3, -0.2, -0.9])
    R = pin.exp3(np.array([0.4, -1.1, 0.7]))
    sim = type("Sim", (), {"q": np.r_[np.zeros(3), R.reshape(-1)]})()
    assert held(sim, R @ d_tool) == pytest.approx(rigid_effective_mass(*held_inertia(hammer, grip), face, d_tool))
    assert held(sim, R @ d_tool) < hammer.mass + HAND_MASS


def test_the_edge_radius_is_half_a_blades_thickness():
    thickness = 6e-4
    blade = trimesh.creation.box(extents=(0.2, thickness, 0.04))
    bottom = np.nonzero(blade.face_normals[:, 2] < -0.9)[0]
    part = Part(index=0, name="edge", faces=bottom, center=np.zeros(3), normal=np.array([0, 0, -1.0]),
                area=0.2 * thickness, frame=np.eye(4))
    tool = Tool(name="blade", mesh=blade, material="steel", density=7850.0, mass=1.0, center_of_mass=np.zeros(3),
                inertia=np.eye(3), parts=(part,), blade=True, blade_normal=np.array([0.0, 1.0, 0.0]))
    assert edge_radius(tool, part) == pytest.approx(thickness / 2)


def test_a_strike_records_the_mass_behind_it_and_what_it_delivers():
    for name, unit in (("action.effective_mass", "kg"), ("action.momentum", "N s"), ("action.kinetic_energy", "J"),
                       ("action.part_area", "m^2"), ("simulation.contact_pressure", "Pa")):
        assert variable(name).unit == unit
    trace = simulate("walnut", "walnut-003", steps=25, target="walnut_coarse", progress=False, fracture=False)
    table = trace.table
    hammer = load_tool("hammer")
    speed = table["action.velocity"].to_numpy()
    mass = table["action.effective_mass"].to_numpy()
    assert np.all((mass > 0.0) & (mass < hammer.mass + HAND_MASS))
    np.testing.assert_allclose(table["action.momentum"].to_numpy(), mass * speed, rtol=1e-12)
    np.testing.assert_allclose(table["action.kinetic_energy"].to_numpy(), 0.5 * mass * speed**2, rtol=1e-12)
    assert np.all(table["action.part_area"].to_numpy() == hammer.part(hammer.human_strike).area)
    loaded = table["simulation.contact_area"].to_numpy() > 0.0
    assert loaded.any()
    np.testing.assert_allclose(table["simulation.contact_pressure"].to_numpy()[loaded],
                               table["simulation.contact_force"].to_numpy()[loaded]
                               / table["simulation.contact_area"].to_numpy()[loaded], rtol=1e-12)
