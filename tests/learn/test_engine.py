import numpy as np
import pytest
import sympy

from toolphys.errors import LearnError
from toolphys.learn.engine import DEFAULT_OPERATORS, OperonEngine, operon_tree_to_sympy
from toolphys.learn.feynman import FEYNMAN_OPERATORS
from toolphys.learn.fitting import fit_expression, fit_front
from toolphys.learn.formulas import LAWS, QUICK_LAWS
from toolphys.learn.recovery import is_exact_recovery


@pytest.mark.parametrize("operators", [DEFAULT_OPERATORS, FEYNMAN_OPERATORS], ids=["default", "feynman"])
def test_tree_translation_matches_operon_evaluation(operators):
    from pyoperon.sklearn import SymbolicRegressor

    rng = np.random.default_rng(0)
    X = rng.uniform(0.5, 3.0, (100, 3))
    y = X[:, 0] - X[:, 1] / X[:, 2] + np.sqrt(X[:, 2]) * np.sin(X[:, 0])
    reg = SymbolicRegressor(allowed_symbols=",".join((*operators, "constant", "variable")), objectives=["r2", "length"],
                            population_size=100, generations=30, max_evaluations=5000, n_threads=1, random_state=3)
    reg.fit(X, y)
    symbols = sympy.symbols("a b c")
    by_name = {name: h for h, name in reg.variables_.items()}
    table = {by_name[f"X{i + 1}"]: s for i, s in enumerate(symbols)}
    assert len(reg.pareto_front_) > 3
    for model in reg.pareto_front_:
        ours = sympy.lambdify(symbols, operon_tree_to_sympy(model["tree"], table), "numpy")(*X.T)
        theirs = reg.evaluate_model(model["tree"], X)
        assert np.allclose(np.broadcast_to(ours, theirs.shape), theirs, rtol=1e-5, atol=1e-5, equal_nan=True)


def test_same_seed_same_front_and_other_seed_differs(small_engine):
    X, y = LAWS[0].sample(100, noise=0.01, seed=4)
    a = [str(e) for e in fit_front(X, y, LAWS[0].names, seed=7, engine=small_engine)]
    b = [str(e) for e in fit_front(X, y, LAWS[0].names, seed=7, engine=small_engine)]
    c = [str(e) for e in fit_front(X, y, LAWS[0].names, seed=8, engine=small_engine)]
    assert a == b
    assert a != c


@pytest.mark.parametrize("noise", [0.0, 0.01])
@pytest.mark.parametrize("law", QUICK_LAWS, ids=lambda law: law.name)
def test_recovers_known_laws(law, noise):
    X, y = law.sample(200, noise=noise, seed=1)
    engine = OperonEngine(population_size=300, generations=150, max_evaluations=40_000, restarts=2, max_time=30.0)
    found = fit_expression(X, y, law.names, seed=0, engine=engine)
    assert is_exact_recovery(found.sympy(), law.sympy(), {n: X[:, j] for j, n in enumerate(law.names)}), str(found)
    assert found.loss < 1e-10 if noise == 0.0 else found.loss < 2e-3


def _xy(n=40):
    rng = np.random.default_rng(0)
    return rng.uniform(1, 2, (n, 2)), rng.uniform(1, 2, n)


@pytest.mark.parametrize(
    "corrupt, message",
    [
        (lambda X, y: (X.__setitem__((3, 1), np.nan), X, y)[1:], "'action.b' has 1 NaN"),
        (lambda X, y: (X.__setitem__((0, 0), np.inf), X, y)[1:], "'action.a' has 1 NaN or infinite"),
        (lambda X, y: (X.__setitem__((slice(None), 1), 2.5), X, y)[1:], "'action.b' is constant"),
        (lambda X, y: (X[:12], y[:12]), "12 rows .* at least 14"),
        (lambda X, y: (X, np.full_like(y, 3.0)), "'effect.e' is constant"),
        (lambda X, y: (X, y[:-1]), "rows but 'effect.e'"),
    ],
)
def test_bad_input_names_the_column(corrupt, message, small_engine):
    X, y = corrupt(*_xy())
    with pytest.raises(LearnError, match=message):
        fit_expression(X, y, ["action.a", "action.b"], target="effect.e", engine=small_engine)
