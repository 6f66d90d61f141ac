import numpy as np
import polars as pl
import pytest

from toolphys.errors import LearnError
from toolphys.goal import GoalSpec
from toolphys.learn.goal_sampler import GoalSampler
from toolphys.learn.prg import PRG, Edge
from toolphys.learn.synthetic import planted_dataset


def _prg(*chain):
    edges = [Edge(src, dst, 1.0, 1.0) for dst, src in zip(chain[:-1], chain[1:], strict=True)]
    return PRG(chain[0], edges=edges)


@pytest.fixture(scope="module")
def data():
    return planted_dataset(400, noise=0.01, seed=2)


@pytest.fixture(scope="module")
def sampler(data):
    return GoalSampler(data, _prg("effect.pieces", "simulation.contact_force", "action.velocity.z"))


def test_chain_samples_reproduce_the_data_conditional_means(data, sampler):
    pieces = data["effect.pieces"].to_numpy()
    for effect in (3.0, 5.0):
        rows = np.abs(pieces - effect) < 0.15
        draws = sampler.sample_variables(effect, n=3000, seed=0)
        for name in ("simulation.contact_force", "action.velocity.z"):
            observed = data[name].to_numpy()[rows]
            error = 4 * observed.std() / np.sqrt(rows.sum()) + 0.05 * abs(observed.mean())
            assert abs(draws[name].mean() - observed.mean()) < error, name


def test_goals_are_reproducible_and_point_down_the_learned_v_z(sampler):
    a = sampler.sample(4.0, n=5, seed=3, contact_point=(0.0, 0.0, 0.03))
    b = sampler.sample(4.0, n=5, seed=3, contact_point=(0.0, 0.0, 0.03))
    assert all(isinstance(g, GoalSpec) for g in a)
    assert [g.v_tool.tolist() for g in a] == [g.v_tool.tolist() for g in b]
    assert a[0].v_tool[:2].tolist() == [0.0, 0.0] and a[0].v_tool[2] < 0
    assert a[0].contact_point.tolist() == [0.0, 0.0, 0.03] and a[0].d_tool == 0.0
    assert a[0].meta["sampled"]["action.velocity.z"] == a[0].v_tool[2]
    assert [g.v_tool.tolist() for g in sampler.sample(4.0, n=5, seed=4)] != [g.v_tool.tolist() for g in a]


def test_speed_only_goes_straight_down_and_orientation_becomes_d_tool():
    rng = np.random.default_rng(0)
    speed = rng.uniform(1, 4, 300)
    angle = rng.uniform(0.1, 0.6, 300)
    force = 40 * speed**2 * np.cos(angle)
    frame = pl.DataFrame({"action.velocity:at_impact": speed, "action.orientation": angle, "simulation.contact_force": force,
                          "effect.pieces": np.sqrt(force) / 4 + 0.01 * rng.standard_normal(300)})
    prg = PRG("effect.pieces", edges=[Edge("simulation.contact_force", "effect.pieces", 1, 1),
                                      Edge("action.velocity:at_impact", "simulation.contact_force", 0.8, 0.8),
                                      Edge("action.orientation", "simulation.contact_force", 0.2, 0.2)])
    goal = GoalSampler(frame, prg).sample(4.0, n=1, seed=0)[0]
    assert goal.v_tool[0] == 0.0 and goal.v_tool[1] == 0.0
    assert goal.v_tool[2] == pytest.approx(-goal.meta["sampled"]["action.velocity:at_impact"])
    assert 0.0 <= goal.d_tool == pytest.approx(np.clip(goal.meta["sampled"]["action.orientation"], 0, np.pi))


def test_sampler_errors(data):
    with pytest.raises(LearnError, match="explains nothing"):
        GoalSampler(data, PRG("effect.pieces"))
    with pytest.raises(LearnError, match="lacks the PRG's variables"):
        GoalSampler(data, _prg("effect.pieces", "simulation.stress"))
    sampler = GoalSampler(data, _prg("effect.pieces", "simulation.contact_force"))
    with pytest.raises(LearnError, match="must be finite"):
        sampler.sample(float("nan"))
    assert sampler.sample(4.0)[0].v_tool[2] == pytest.approx(data["action.velocity.z"].mean())


def test_without_an_action_level_the_velocity_is_the_mean_of_the_canonical_columns(data):
    """Feature columns of the same variable (``:final`` after the strike, near 0) are not the
    velocity at contact."""
    import polars as pl

    frame = data.with_columns((0.01 * pl.col(c)).alias(f"{c}:final") for c in
                              ("action.velocity.x", "action.velocity.y", "action.velocity.z"))
    sampler = GoalSampler(frame, _prg("effect.pieces", "simulation.contact_force"))
    v = sampler.sample(4.0)[0].v_tool
    expected = [data[c].mean() for c in ("action.velocity.x", "action.velocity.y", "action.velocity.z")]
    np.testing.assert_allclose(v, expected)


@pytest.fixture(scope="module")
def energy_sampler():
    """Strikes by tools of different effective masses: the force (and the effect) follows the
    kinetic energy, not the speed."""
    rng = np.random.default_rng(5)
    mass, speed = rng.uniform(0.3, 3.0, 400), rng.uniform(0.5, 4.0, 400)
    energy = 0.5 * mass * speed**2
    force = 300.0 * np.sqrt(energy) * (1 + 0.01 * rng.standard_normal(400))
    frame = pl.DataFrame({"action.effective_mass": mass, "action.velocity.z": -speed, "action.kinetic_energy": energy,
                          "simulation.contact_force": force, "effect.pieces": force / 100.0})
    prg = PRG("effect.pieces", edges=[Edge("simulation.contact_force", "effect.pieces", 1, 1),
                                      Edge("action.kinetic_energy", "simulation.contact_force", 1, 1)])
    return GoalSampler(frame, prg, seed=0), frame


def test_a_prg_that_reaches_the_energy_gives_a_goal_on_the_energy(energy_sampler):
    from toolphys.learn.goal_explore import mean_goal

    sampler, frame = energy_sampler
    assert sampler.reachable_quantities == ["action.kinetic_energy"]
    goals = sampler.sample(6.0, n=200, seed=1)
    values = np.array([g.value for g in goals])
    assert all(g.quantity == "action.kinetic_energy" and g.unit == "J" for g in goals)
    np.testing.assert_allclose(values, [abs(g.meta["sampled"]["action.kinetic_energy"]) for g in goals])
    assert goals[0].tolerance == pytest.approx(values.std() / values.mean())
    # effect 6 ⇔ force 600 N ⇔ E = (600/300)² = 4 J
    assert values.mean() == pytest.approx(4.0, rel=0.1)
    assert goals[0].direction.tolist() == [0.0, 0.0, -1.0]  # the velocity is not learned: the data's mean, down
    goal = mean_goal(goals, 6.0)
    assert (goal.quantity, goal.value) == ("action.kinetic_energy", pytest.approx(values.mean()))
    assert goal.tolerance == pytest.approx(values.std() / values.mean())


def test_a_goal_quantity_the_prg_does_not_reach_is_refused_with_what_it_reaches(energy_sampler):
    sampler, _ = energy_sampler
    with pytest.raises(LearnError, match=r"does not reach action.momentum.*\['action.kinetic_energy'\]"):
        sampler.sample(6.0, quantity="action.momentum")
    with pytest.raises(LearnError, match="expressible quantities: action.velocity, action.momentum, action.kinetic_energy"):
        sampler.sample(6.0, quantity="simulation.stress")
    velocity = sampler.sample(6.0, n=3, seed=0, quantity="action.velocity")
    assert all(g.quantity == "action.velocity" and g.value == pytest.approx(g.speed) for g in velocity)


def test_a_prg_that_reaches_the_part_area_bounds_the_striking_part():
    rng = np.random.default_rng(6)
    area, speed = rng.uniform(1e-4, 9e-4, 300), rng.uniform(1.0, 4.0, 300)
    pressure = 50.0 * speed / area * (1 + 0.01 * rng.standard_normal(300))
    frame = pl.DataFrame({"action.part_area": area, "action.velocity.z": -speed, "simulation.contact_pressure": pressure,
                          "effect.pieces": pressure / 1e5})
    prg = PRG("effect.pieces", edges=[Edge("simulation.contact_pressure", "effect.pieces", 1, 1),
                                      Edge("action.part_area", "simulation.contact_pressure", 0.5, 0.5),
                                      Edge("action.velocity.z", "simulation.contact_pressure", 0.5, 0.5)])
    goals = GoalSampler(frame, prg, seed=0).sample(4.0, n=20, seed=0)
    for g in goals:
        assert g.max_part_area == pytest.approx(abs(g.meta["sampled"]["action.part_area"]))


def test_action_variables_no_goal_uses_stay_out_of_the_mixture(energy_sampler):
    _, frame = energy_sampler
    frame = frame.with_columns((pl.col("action.velocity.z") * 3.0).alias("action.acceleration.z"))
    prg = PRG("effect.pieces", edges=[Edge("simulation.contact_force", "effect.pieces", 1, 1),
                                      Edge("action.kinetic_energy", "simulation.contact_force", 0.7, 0.7),
                                      Edge("action.acceleration.z", "simulation.contact_force", 0.3, 0.3)])
    sampler = GoalSampler(frame, prg, seed=0)
    assert sampler.action == ("action.kinetic_energy",) and sampler.unused_action == ("action.acceleration.z",)
    assert sampler.action_mixture.means.shape[1] == 2  # (simulation.contact_force, action.kinetic_energy)


def test_a_velocity_goal_drawn_with_its_components_and_its_speed_asks_for_the_speed_of_its_velocity():
    rng = np.random.default_rng(8)
    v = rng.uniform(1.0, 4.0, 300)
    frame = pl.DataFrame({"action.velocity": v, "action.velocity.z": -v, "simulation.contact_force": 40 * v**2,
                          "effect.pieces": 0.1 * v**2})
    prg = PRG("effect.pieces", edges=[Edge("simulation.contact_force", "effect.pieces", 1, 1),
                                      Edge("action.velocity", "simulation.contact_force", 0.5, 0.5),
                                      Edge("action.velocity.z", "simulation.contact_force", 0.5, 0.5)])
    for goal in GoalSampler(frame, prg, seed=0).sample(1.0, n=10, seed=0):
        assert goal.quantity == "action.velocity" and goal.value == pytest.approx(np.linalg.norm(goal.v_tool))
