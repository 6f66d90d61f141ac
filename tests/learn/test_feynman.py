"""The Feynman set with units: each law is dimensionally homogeneous under its units, its data
are reproducible from a seed."""

import numpy as np
import pytest
import sympy

from toolphys.learn.feynman import FEYNMAN_LAWS, QUICK_FEYNMAN_LAWS
from toolphys.learn.units import parse_unit


def test_the_set_and_its_quick_subset():
    assert len(FEYNMAN_LAWS) >= 30
    assert len({law.name for law in FEYNMAN_LAWS}) == len(FEYNMAN_LAWS)
    assert 3 <= len(QUICK_FEYNMAN_LAWS) <= 5 and all(law in FEYNMAN_LAWS for law in QUICK_FEYNMAN_LAWS)


@pytest.mark.parametrize("law", FEYNMAN_LAWS, ids=lambda law: law.name)
def test_each_law_is_homogeneous_in_its_units(law):
    """Changing the base units (metre -> λ_m metre, ...) rescales every input by its dimension's
    factor; a dimensionally homogeneous law then rescales the target by the target's factor."""
    assert set(law.units) == set(law.ranges) == {s.name for s in law.sympy().free_symbols}
    factor = np.random.default_rng(7).uniform(0.3, 3.0, 7)

    def rescaled(unit):
        return float(np.prod(factor ** np.array([float(e) for e in parse_unit(unit).exponents])))

    X, y = law.sample(40, seed=2)
    f = sympy.lambdify([sympy.Symbol(n) for n in law.names], law.sympy(), "numpy")
    moved = f(*(X * np.array([rescaled(law.units[n]) for n in law.names])).T)
    assert np.allclose(moved, y * rescaled(law.target_unit), rtol=1e-9)


def test_data_are_reproducible_from_the_seed():
    law = FEYNMAN_LAWS[3]
    X1, y1 = law.sample(50, noise=0.01, seed=4)
    X2, y2 = law.sample(50, noise=0.01, seed=4)
    X3, _ = law.sample(50, noise=0.01, seed=5)
    assert np.array_equal(X1, X2) and np.array_equal(y1, y2) and not np.array_equal(X1, X3)
    lo, hi = np.array(list(law.ranges.values())).T
    assert np.all((X1 >= lo) & (X1 <= hi))
    X0, y0 = law.sample(50, noise=0.0, seed=4)
    truth = sympy.lambdify([sympy.Symbol(n) for n in law.names], law.sympy())(*X0.T)
    assert np.allclose(y0, truth) and not np.allclose(y1, truth)
