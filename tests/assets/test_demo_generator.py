import tomllib

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from tests.reproducibility import assert_reproduced
from toolphys import AssetError
from toolphys.assets import data_dir, generate_demos, list_demos, load_demo, load_target, load_tool
from toolphys.assets.demo_generator import (
    generate_demo,
    load_label_rule,
    minimum_jerk,
    observed_effect,
    surface_top,
)

RATE = 90.0


def strike_points(demo, tool):
    """Strike-part centre of the tool in the task frame at every sample: p + R(q) s."""
    s = tool.part(tool.human_strike).center
    R = Rotation.from_quat(demo.quaternion, scalar_first=True).as_matrix()
    return demo.position + R @ s


def contact_index(demo):
    k = int(round(demo.meta["t_contact"] * RATE))
    assert demo.t[k] == pytest.approx(demo.meta["t_contact"], abs=1e-12)
    return k


@pytest.fixture(scope="module")
def walnut_demos():
    return generate_demos("walnut", 25, seed=11)


@pytest.fixture(scope="module")
def carrot_demos():
    return generate_demos("carrot", 25, seed=11)


def test_minimum_jerk_profile():
    assert minimum_jerk(0.0) == 0.0 and minimum_jerk(1.0) == 1.0 and minimum_jerk(0.5) == 0.5
    h = 1e-5
    # bell-shaped speed: zero at both ends, peak 15/8 at the middle
    assert (minimum_jerk(0.5 + h) - minimum_jerk(0.5 - h)) / (2 * h) == pytest.approx(15 / 8, rel=1e-8)
    assert (minimum_jerk(h) - minimum_jerk(0.0)) / h == pytest.approx(0.0, abs=1e-8)
    assert (minimum_jerk(2 * h) - 2 * minimum_jerk(h) + minimum_jerk(0.0)) / h**2 == pytest.approx(0.0, abs=1e-3)


def test_surface_top_of_a_box():
    box = trimesh.creation.box(extents=[2.0, 2.0, 1.0])
    assert surface_top(np.asarray(box.vertices), np.asarray(box.faces), 0.3, -0.2) == pytest.approx(0.5)
    with pytest.raises(AssetError, match="misses the surface"):
        surface_top(np.asarray(box.vertices), np.asarray(box.faces), 5.0, 0.0)


def test_generator_is_reproducible_by_seed():
    a, b = generate_demos("walnut", 3, seed=5), generate_demos("walnut", 3, seed=5)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.position, y.position)
        np.testing.assert_array_equal(x.quaternion, y.quaternion)
        assert x.meta == y.meta and x.effect == y.effect
    other = generate_demos("walnut", 3, seed=6)
    assert all(x.meta["strike_speed"] != y.meta["strike_speed"] for x, y in zip(a, other, strict=True))
    # demonstration k does not depend on how many are generated
    np.testing.assert_array_equal(generate_demos("walnut", 5, seed=5)[2].position, a[2].position)


def test_shipped_demos_are_the_generator_output():
    """Across machines (the shipped files were generated on another CPU) the generator's output
    agrees within the README's stated tolerance (tests/reproducibility.py), not bit for bit: libm
    and SIMD paths may differ in the last bit (seen: 1.4e-17 m on an AMD EPYC). On one machine it
    is bit-identical (test_generator_is_reproducible_by_seed)."""
    for task in ("walnut", "carrot"):
        for name in list_demos(task)[:3]:
            shipped = load_demo(name)
            again = generate_demo(task, shipped.meta["index"], shipped.meta["seed"])
            for key in ("position", "quaternion", "meta", "effect"):
                assert_reproduced(getattr(again, key), getattr(shipped, key), f"{name}.{key}")


def test_bad_generator_requests():
    with pytest.raises(AssetError, match=r"valid: \['carrot', 'walnut'\]"):
        generate_demos("pineapple", 3, 0)
    with pytest.raises(AssetError, match="at least 1"):
        generate_demos("walnut", 0, 0)
    with pytest.raises(AssetError, match="no label rule"):
        load_label_rule("pineapple")


@pytest.mark.parametrize("fixture", ["walnut_demos", "carrot_demos"])
def test_samples_quaternions_and_duration(request, fixture):
    for demo in request.getfixturevalue(fixture):
        np.testing.assert_allclose(np.linalg.norm(demo.quaternion, axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(np.diff(demo.t), 1.0 / RATE, rtol=1e-9)
        assert 0.6 - 1.0 / RATE <= demo.t[-1] - demo.t[0] <= 1.2
        assert demo.t[-1] - demo.meta["t_contact"] >= 0.2 - 1.0 / RATE
        # sign continuity: consecutive quaternions in the same hemisphere
        assert np.all(np.einsum("ij,ij->i", demo.quaternion[1:], demo.quaternion[:-1]) > 0.0)


def test_hammer_strike_reaches_the_walnut_top_at_contact_with_the_sampled_speed(walnut_demos):
    tool = load_tool("hammer")
    walnut = load_target("walnut")
    top = walnut.vertices[:, 2].max()
    for demo in walnut_demos:
        assert demo.affordance_part == tool.human_grasp and demo.functional_part == tool.human_strike
        S = strike_points(demo, tool)
        k = contact_index(demo)
        np.testing.assert_allclose(S[k], demo.meta["contact_point"], atol=1e-12)
        # the contact point is on the walnut's surface, at its top, a few mm off the centre
        assert S[k, 2] == pytest.approx(surface_top(walnut.vertices, walnut.surface, *S[k, :2]), abs=1e-12)
        assert np.hypot(*S[k, :2]) <= 3e-3 + 1e-12
        assert top - 1e-3 < S[k, 2] <= top
        # speed at contact from the poses (backward difference: exact to O(h²) at the speed peak)
        v = (S[k] - S[k - 1]) * RATE
        assert np.linalg.norm(v) == pytest.approx(demo.meta["strike_speed"], rel=0.01)
        assert np.degrees(np.arccos(-v[2] / np.linalg.norm(v))) < 5.0, "strike must be downward"
        # the strike face points down at contact, within the sampled tilt
        R = Rotation.from_quat(demo.quaternion[k], scalar_first=True).as_matrix()
        normal = R @ tool.part(tool.human_strike).normal
        assert np.degrees(np.arccos(-normal[2])) < 9.0
        assert np.arccos(-normal[2]) == pytest.approx(demo.meta["d_tool"], abs=1e-12)


def test_speed_profile_is_bell_shaped_and_peaks_in_range(walnut_demos, carrot_demos):
    for demos, (low, high) in ((walnut_demos, (0.5, 5.0)), (carrot_demos, (0.2, 2.0))):
        tool = load_tool(demos[0].tool)
        for demo in demos:
            S = strike_points(demo, tool)
            k = contact_index(demo)
            speed = np.linalg.norm(np.diff(S, axis=0), axis=1) * RATE
            assert low * 0.98 <= speed.max() <= high
            assert low <= demo.meta["strike_speed"] <= high
            # rises to contact, falls after (speed[i] is between samples i and i + 1)
            assert np.all(np.diff(speed[:k]) >= -1e-9)
            assert np.all(np.diff(speed[k:]) <= 1e-9)
            assert speed.argmax() in (k - 1, k)


@pytest.mark.parametrize("fixture", ["walnut_demos", "carrot_demos"])
def test_follow_through_goes_down_to_the_table(request, fixture):
    demos = request.getfixturevalue(fixture)
    tool = load_tool(demos[0].tool)
    for demo in demos:
        S = strike_points(demo, tool)
        k = contact_index(demo)
        assert np.all(np.diff(S[k:, 2]) <= 1e-12)
        assert S[-1, 2] == pytest.approx(0.0, abs=1e-9)
        assert S[:, 2].min() >= -1e-9


def read_rule(task):
    return tomllib.loads((data_dir() / "demos" / task / "labels.toml").read_text())


def test_walnut_labels_follow_the_speed_rule(walnut_demos):
    rule = read_rule("walnut")
    assert rule["thresholds"] == [1.5, 3.5]
    for demo in walnut_demos + [load_demo(n) for n in list_demos("walnut")]:
        v = demo.meta["strike_speed"]
        expected = "uncracked" if v < 1.5 else ("cracked" if v < 3.5 else "smashed")
        assert demo.effect == expected


def test_carrot_blade_angle_and_labels_follow_the_rule(carrot_demos):
    tool = load_tool("knife")
    rule = read_rule("carrot")
    carrot = load_target("carrot")
    edge = tool.part(tool.human_strike)
    rolls = []
    for demo in carrot_demos + [load_demo(n) for n in list_demos("carrot")]:
        k = contact_index(demo)
        R = Rotation.from_quat(demo.quaternion[k], scalar_first=True).as_matrix()
        blade_normal = R @ tool.blade_normal
        # angle between the blade plane and the cut plane x = const (normal along the carrot axis x)
        angle = np.arccos(min(1.0, abs(blade_normal[0]) / np.linalg.norm(blade_normal)))
        assert angle == pytest.approx(demo.meta["blade_angle"], abs=1e-9)
        # the swing heads across the carrot (+y within 3°) and the blade is rolled about its edge:
        # the edge runs across the carrot, and the blade angle and d_tool are the roll
        assert abs(demo.meta["heading"] - np.pi / 2) <= np.radians(3.0)
        edge_direction = R @ np.cross(tool.blade_normal, edge.normal)
        assert abs(edge_direction[0]) < np.sin(np.radians(3.0)) + 1e-12
        roll = abs(demo.meta["roll"])
        assert roll <= np.radians(60.0)
        assert angle == pytest.approx(roll, abs=np.radians(3.0))
        normal = R @ edge.normal
        assert np.arccos(-normal[2]) == pytest.approx(roll, abs=1e-9) == pytest.approx(demo.meta["d_tool"], abs=1e-12)
        cut = angle < rule["max_blade_angle"] and demo.meta["strike_speed"] >= rule["min_speed"]
        assert demo.effect == ("cut" if cut else "uncut")
        S = strike_points(demo, tool)
        assert S[k, 2] == pytest.approx(surface_top(carrot.vertices, carrot.surface, *S[k, :2]), abs=1e-12)
        assert -0.060 <= S[k, 0] <= 0.005
        rolls.append(demo.meta["roll"])
    # both signs and the whole range of rolls occur
    assert min(rolls) < -np.radians(40.0) and max(rolls) > np.radians(40.0)


def test_observed_effect_at_the_thresholds():
    walnut, carrot = load_label_rule("walnut"), load_label_rule("carrot")
    assert [observed_effect(walnut, v) for v in (0.5, 1.4999, 1.5, 3.4999, 3.5, 5.0)] == [
        "uncracked", "uncracked", "cracked", "cracked", "smashed", "smashed"]
    aligned, crooked = np.radians(25.0), np.radians(35.0)
    assert observed_effect(carrot, 1.0, aligned) == "cut"
    assert observed_effect(carrot, 0.25, aligned) == "uncut"
    assert observed_effect(carrot, 1.0, crooked) == "uncut"
