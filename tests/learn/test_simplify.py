import subprocess
import sys
import textwrap

import numpy as np
import sympy

from toolphys.learn.simplify import (
    refit_and_simplify,
    round_candidates,
    small_argument_series,
    tidy,
)

x, t = sympy.symbols("x t")


def _data(noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    X = np.column_stack([rng.uniform(0.5, 3.0, 300), rng.uniform(0.1, 1.4, 300)])
    return X, rng


def test_noise_free_constants_round_to_the_true_ones():
    X, _ = _data()
    y = X[:, 0] ** 2 * np.sin(X[:, 1])
    law = refit_and_simplify(sympy.Float(0.9993) * x ** sympy.Float(2.0004) * sympy.sin(sympy.Float(1.0002) * t) + sympy.Float(0.0003), ("x", "t"), X, y)
    assert law.expr == x**2 * sympy.sin(t)
    assert law.loss < 1e-20


def test_a_constant_the_data_contradict_is_kept():
    X, _ = _data()
    y = 0.97 * X[:, 0] ** 2
    law = refit_and_simplify(sympy.Float(0.96) * x**2, ("x", "t"), X, y)
    assert law.expr != x**2
    c = float(law.expr.coeff(x**2))
    assert abs(c - 0.97) < 1e-9


def test_with_noise_the_likelihood_ratio_test_accepts_the_true_structure():
    X, rng = _data()
    clean = 0.5 * X[:, 0] ** 2
    y = clean + 0.01 * np.sqrt(np.mean(clean**2)) * rng.standard_normal(300)
    law = refit_and_simplify(sympy.Float(0.503) * x ** sympy.Float(1.998), ("x", "t"), X, y)
    assert sympy.Pow(x, 2) in law.expr.atoms(sympy.Pow)
    assert not any(isinstance(p.exp, sympy.Float) for p in law.expr.atoms(sympy.Pow))


def test_phase_rounds_to_a_multiple_of_half_pi():
    X, _ = _data()
    y = np.cos(X[:, 1]) * X[:, 0]
    law = refit_and_simplify(-sympy.Float(1.0) * x * sympy.sin(t - sympy.Float(1.5707)), ("x", "t"), X, y)
    assert sympy.simplify(law.expr - x * sympy.cos(t)) == 0


def test_round_candidates_and_tidy():
    assert round_candidates(0.9999)[0] == 1
    assert round_candidates(0.00021)[0] == 0
    assert round_candidates(1.5708)[0] == sympy.pi / 2
    assert round_candidates(8987.0) == []
    k1, k2 = sympy.symbols("k1 k2")
    assert tidy(sympy.Float(-1.42) * k1 * k2 / (sympy.Float(-1.42) * k1 - sympy.Float(1.42) * k2)) == k1 * k2 / (k1 + k2)


def test_a_rounding_that_collapses_the_law_has_its_merged_constant_rounded_too():
    """``cos(c t)`` with ``c → 0`` merges two terms of ``x²``: their sum is tested again."""
    X, rng = _data()
    y = X[:, 0] ** 2 / 2 + X[:, 0] * X[:, 1]
    y = y + 0.01 * np.sqrt(np.mean(y**2)) * rng.standard_normal(y.size)
    F = sympy.Float
    law = refit_and_simplify(F(0.31) * x**2 + F(0.2) * x**2 * sympy.cos(F(0.01) * t) + F(1.01) * x * t, ("x", "t"), X, y)
    assert law.expr == x**2 / 2 + x * t


def test_a_power_of_an_exponential_is_one_exponential():
    F = sympy.Float
    assert tidy(sympy.exp(F(-0.25) * t) ** (F(2.0) * t)) == sympy.exp(F(-0.5) * t**2)
    assert tidy(sympy.exp(t) ** 2) == sympy.exp(2 * t)


def test_a_power_to_a_float_exponent_is_not_cancelled():
    """A law of a Feynman fit (II.13.23): made exact, its exponent has a numerator near 2^52 and
    sympy's cancel raises a rational to it, which took 18 GB before the machine killed the run.
    Run in a child process with 2 GB of address space, so that a regression fails with a
    MemoryError instead of exhausting the machine."""
    code = textwrap.dedent(
        """
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (2 * 1024**3, 2 * 1024**3))
        import sympy
        from toolphys.learn.simplify import tidy
        v, c, rho = sympy.symbols("v c rho_c_0")
        F = sympy.Float
        base = F(0.96112206423883262) - F(0.96112206423884683) * v**2 / c**2
        law = rho * (F(0.98036833090369935) * base ** F(-0.4999999999999743) + F(-3.6834840211742679e-14))
        assert tidy(law) == law
        print("ok")
        """
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr[-2000:]


def test_a_power_to_a_symbolic_exponent_is_not_cancelled():
    """A front law of a Feynman fit (I.30.5 at 1 % noise, session 12's run): made exact, its
    powers of constants to the exponents ``c d/λ`` sent sympy's heuristic GCD into integers so
    large that one fit ran for hours. In a child process with a time limit, so that a regression
    fails instead of hanging the tests."""
    code = textwrap.dedent(
        """
        import sympy
        from toolphys.learn.simplify import tidy
        law = sympy.sympify(
            "-0.256476135613534*lambd/(0.141983170624731*1.72287524864118**(1.44101341722314*d/lambd)*d*n**(5.975"
            "631820909*d/lambd) - 2.77498258717675*2.44453484648997**(2.41653089638809*d/lambd)*d*n*n**(3.5978223"
            "7232055*d/lambd)) - 1.94420661347366*lambd/(-0.000744391357134386*0.331206490365232**(0.901679926097"
            "57*d/lambd)*d*n**(13.3576260109727*d/lambd) - 1.370148499925*1.84398038308796**(3.27370877519316*d/l"
            "ambd)*d*n*n**(2.01584531449585*d/lambd)) - 2.32187191873964*lambd/(-2.29839507050398*d*n + 0.0305054"
            "606341985*d) - 0.00189334909848975"
        )
        assert tidy(law) == law
        print("ok")
        """
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr[-2000:]


def test_functions_of_small_arguments_become_their_taylor_polynomials():
    v = sympy.Symbol("v")
    X = np.linspace(-4.0, -1.0, 50)[:, None]
    law = 9e5 - 9e5 * sympy.cos(0.01 * v) + sympy.sin(0.02 * v) + sympy.exp(0.01 * v)
    series = small_argument_series(law, ("v",), X)
    assert series.atoms(sympy.Function) == set() and sympy.Poly(series, v).degree() == 2
    f, g = sympy.lambdify(v, law), sympy.lambdify(v, series)
    assert np.allclose(g(X[:, 0]), f(X[:, 0]), rtol=1e-3), "the dropped terms are O(u²) relative to the kept ones, |u| ≤ 0.04"
    assert small_argument_series(sympy.sin(v), ("v",), X) is None, "an argument up to 4 rad is not small"
    assert small_argument_series(sympy.log(-0.01 * v), ("v",), X) is None, "log is not analytic at 0: left alone"
