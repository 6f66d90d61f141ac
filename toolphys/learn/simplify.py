"""Refit and simplify the numeric constants of a law (double precision, sympy).

Every floating-point constant ``c_i`` of a law becomes a parameter, refitted by Levenberg–Marquardt
least squares (the search evaluates in single precision). Then each constant is tried at its one
or two nearest simple values ``r`` among ``0``, the fractions ``p/q`` with ``q ∈ {1, 2, 3, 4}``
and ``|p| ≤ 12``, and ``kπ/2`` with ``0 < |k| ≤ 4`` (phases of trigonometric terms), when
``|c − r| ≤ 0.05 max(1, |r|)``. With ``c_i = r`` fixed the other constants are refitted; the
roundings are tried in the order of their own test statistic (the most harmless first) and each
is kept when a likelihood-ratio test (Gaussian residuals) cannot tell the laws apart at 5 %:

    n · ln( max(RSS_r, RSS_floor) / max(RSS_0, RSS_floor) ) ≤ χ²_{0.95}(k),

with ``RSS_0`` the residual sum of squares with every constant free, ``RSS_r`` that with ``k``
constants fixed so far, and ``RSS_floor = n · var(y) · NMSE_FLOOR`` the level below which residuals
are floating-point round-off (noise-free data). So a fitted ``0.9999·x`` becomes ``x`` and
``x**2.0003`` becomes ``x**2`` when, and only when, the data say so. Quotients are also cancelled
(:func:`tidy`) before and after. When the roundings collapse the law (``sin(0·x)`` vanishes,
``c1·x + c2·x`` merge), the collapsed law is refitted and simplified again, so that a merged
constant is tested too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy
from scipy.optimize import least_squares
from scipy.stats import chi2

from toolphys.learn.expression import nmse, tree_size

__all__ = ["NMSE_FLOOR", "SMALL_ARGUMENT", "FittedLaw", "refit_and_simplify", "round_candidates", "small_argument_series", "tidy"]

#: a function whose argument stays within ± this on the data is offered as its Taylor polynomial
SMALL_ARGUMENT = 0.1

#: normalised MSE below which a law is exact to round-off (relative RMS error 1e-6)
NMSE_FLOOR = 1e-12
_SIMPLE_LIMIT = 12
_NEAR = 0.05
_LEVEL = 0.95


@dataclass(frozen=True)
class FittedLaw:
    """A law with refitted (and possibly rounded) constants and its NMSE on the data."""

    expr: sympy.Expr
    loss: float


def round_candidates(c: float) -> list[sympy.Expr]:
    """The simple values a constant ``c`` may be rounded to, nearest first (see module doc)."""
    values: set[sympy.Expr] = {sympy.Integer(0)}
    for q in (1, 2, 3, 4):
        p = round(c * q)
        if abs(p) <= _SIMPLE_LIMIT:
            values.add(sympy.Rational(p, q))
    k = round(2 * c / np.pi)
    if 0 < abs(k) <= 4:
        values.add(k * sympy.pi / 2)
    near = [r for r in values if abs(c - float(r)) <= _NEAR * max(1.0, abs(float(r)))]
    return sorted(near, key=lambda r: (abs(c - float(r)), tree_size(r)))


def tidy(expr: sympy.Expr) -> sympy.Expr:
    """``expr`` or its cancelled rational form, whichever tree is smaller.

    The floats are made exact rationals, ``cancel(together(·))`` is applied and the rationals are
    made floats again. This removes redundant constants a search leaves in quotients, e.g.
    ``0.85 k1 k2 / (0.85 k1 + 0.85 k2)`` becomes ``k1 k2 / (k1 + k2)``. Only rational functions
    are cancelled: laws with functions other than powers, or with a power to any exponent but an
    integer, are not (an exact ``(1.08 - v²/c²)**0.6006`` has an exponent of numerator ~2⁵², and
    sympy's ``cancel`` raises a rational to that power: the memory runs out; an exact
    ``(0.4047 x2/x1)**(x2/(3 x1))``, a symbolic exponent over a base with a constant of
    denominator ~2⁵², sends its heuristic GCD into a recursion that does not end). In every law a power of an exponential is
    merged, ``exp(a)**b = exp(a·b)`` (true for real ``a`` and ``b``), so that
    ``exp(-0.44 θ)**(1.15 θ)`` has one constant, ``exp(-0.50 θ²)``, which can be rounded.
    """
    expr = expr.replace(lambda e: e.is_Pow and isinstance(e.base, sympy.exp), lambda e: sympy.exp(e.base.args[0] * e.exp))
    if expr.atoms(sympy.Function) or any(not power.exp.is_Integer for power in expr.atoms(sympy.Pow)):
        return expr
    exact = expr.xreplace({f: sympy.Rational(f) for f in expr.atoms(sympy.Float)})
    try:
        cancelled = sympy.cancel(sympy.together(exact))
    except (sympy.PolynomialError, ValueError, TypeError):
        return expr
    cancelled = cancelled.xreplace(
        {r: sympy.Float(r) for r in cancelled.atoms(sympy.Rational) if sympy.denom(r) > 12 or abs(sympy.numer(r)) > 12}
    )
    return cancelled if tree_size(cancelled) < tree_size(expr) else expr


def _series(function: sympy.Function) -> sympy.Expr | None:
    """The second-order Taylor polynomial of ``function`` about a zero argument, if it has one."""
    u = sympy.Dummy("u")
    try:
        polynomial = function.func(u).series(u, 0, 3).removeO()
    except (ValueError, NotImplementedError, TypeError):
        return None
    if polynomial.atoms(sympy.Function) or not polynomial.is_polynomial(u):
        return None
    return polynomial.xreplace({u: function.args[0]})


def small_argument_series(expr: sympy.Expr, inputs: tuple[str, ...], X: np.ndarray) -> sympy.Expr | None:
    """``expr`` with every function of an argument within ``±SMALL_ARGUMENT`` on the rows of ``X``
    (columns ``inputs``) replaced by its Taylor polynomial (module doc); ``None`` when none is."""
    symbols = [sympy.Symbol(name) for name in inputs]
    replaced = {}
    for function in expr.atoms(sympy.Function):
        if len(function.args) != 1 or isinstance(function, (sympy.Abs, sympy.sign)):
            continue
        with np.errstate(all="ignore"):
            argument = np.broadcast_to(np.asarray(sympy.lambdify(symbols, function.args[0], "numpy")(*X.T), dtype=float), X.shape[:1])
        if np.all(np.isfinite(argument)) and np.max(np.abs(argument)) <= SMALL_ARGUMENT:
            polynomial = _series(function)
            if polynomial is not None:
                replaced[function] = polynomial
    return sympy.expand(expr.xreplace(replaced)) if replaced else None


def _parametrize(expr: sympy.Expr, params: list[sympy.Symbol], values: list[float]) -> sympy.Expr:
    if isinstance(expr, sympy.Float):
        symbol = sympy.Symbol(f"_c{len(params)}")
        params.append(symbol)
        values.append(float(expr))
        return symbol
    if not expr.args:
        return expr
    return expr.func(*(_parametrize(a, params, values) for a in expr.args))


class _Problem:
    """Residuals ``f(X; p) − y`` and their Jacobian for a parametrised law."""

    def __init__(self, expr_p, params, inputs, X, y):
        aliases = sympy.symbols(f"x0:{len(inputs)}") if inputs else ()
        table = {sympy.Symbol(name): alias for name, alias in zip(inputs, aliases, strict=True)}
        body = expr_p.xreplace(table)
        # a derivative may hold sympy's complex infinity (d/dc of 0**c), which numpy cannot print:
        # it becomes NaN, which the residuals and the Jacobian already treat as not finite
        undefined = {sympy.zoo: sympy.nan, sympy.oo: sympy.nan, -sympy.oo: sympy.nan}
        self.f = sympy.lambdify((aliases, params), body.xreplace(undefined), modules="numpy")
        self.jac = sympy.lambdify((aliases, params), [sympy.diff(body, p).xreplace(undefined) for p in params], modules="numpy")
        self.columns = tuple(X.T)
        self.y = y
        self.n = y.shape[0]

    def values(self, p):
        with np.errstate(all="ignore"):
            return np.broadcast_to(np.asarray(self.f(self.columns, p), dtype=float), (self.n,))

    def fit(self, p0, free):
        p0 = np.asarray(p0, dtype=float)
        index = np.flatnonzero(free)
        if index.size == 0:
            return p0, float(np.sum((self.values(p0) - self.y) ** 2))

        def full(q):
            p = p0.copy()
            p[index] = q
            return p

        def residual(q):
            r = self.values(full(q)) - self.y
            return np.where(np.isfinite(r), r, 1e150)

        def jacobian(q):
            with np.errstate(all="ignore"):
                rows = self.jac(self.columns, full(q))
            J = np.column_stack([np.broadcast_to(np.asarray(rows[i], dtype=float), (self.n,)) for i in index])
            return np.where(np.isfinite(J), J, 0.0)

        try:
            solution = least_squares(residual, p0[index], jac=jacobian, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=100)
            p = full(solution.x)
        except (ValueError, FloatingPointError, ZeroDivisionError, OverflowError):
            p = p0
        rss = float(np.sum((self.values(p) - self.y) ** 2))
        start = float(np.sum((self.values(p0) - self.y) ** 2))
        if not np.isfinite(rss) or (np.isfinite(start) and start < rss):
            return p0, start
        return p, rss


def refit_and_simplify(
    expr: sympy.Expr, inputs: tuple[str, ...], X: np.ndarray, y: np.ndarray, *, round_below: float = np.inf
) -> FittedLaw | None:
    """Refit the constants of ``expr`` on ``(X, y)`` and round those the data allow (module doc).

    Parameters
    ----------
    round_below : float
        Constants are rounded only when the refitted NMSE is below this (laws far from the best
        one cannot be chosen, so their rounding is skipped to save time).

    Returns ``None`` when the law cannot be evaluated to finite values on the data (or holds an
    infinite or undefined constant, which sympy makes of a division by zero).
    """
    y = np.asarray(y, dtype=float)
    if expr.has(sympy.zoo, sympy.oo, -sympy.oo, sympy.nan):
        return None
    expr = tidy(expr)
    params: list[sympy.Symbol] = []
    start: list[float] = []
    expr_p = _parametrize(expr, params, start)
    try:
        problem = _Problem(expr_p, params, inputs, np.asarray(X, dtype=float), y)
    except KeyError:  # sympy's numpy printer has no name for a constant of the law: not evaluable
        return None
    free = np.ones(len(params), dtype=bool)
    p, rss0 = problem.fit(start, free)
    unrounded = p.copy()
    if not np.isfinite(rss0):
        return None
    floor = problem.n * float(np.var(y)) * NMSE_FLOOR
    fixed: dict[int, sympy.Expr] = {}

    def statistic(trial_p, mask):
        q, rss = problem.fit(trial_p, mask)
        value = problem.n * np.log(max(rss, floor) / max(rss0, floor)) if np.isfinite(rss) else np.inf
        return q, value

    if nmse(y, problem.values(p)) < round_below:
        single = []
        for i in range(len(params)):
            for r in round_candidates(float(p[i]))[:2]:
                trial, mask = p.copy(), free.copy()
                trial[i], mask[i] = float(r), False
                single.append((statistic(trial, mask)[1], i, r))
        for value, i, r in sorted(single, key=lambda t: (t[0], t[1])):
            if i in fixed or not np.isfinite(value):
                continue
            trial, mask = p.copy(), free.copy()
            trial[i], mask[i] = float(r), False
            q, value = statistic(trial, mask)
            if value <= chi2.ppf(_LEVEL, len(fixed) + 1):
                fixed[i] = r
                free, p = mask, q
    substitution = {s: (fixed[i] if i in fixed else sympy.Float(float(p[i]))) for i, s in enumerate(params)}
    law = tidy(expr_p.xreplace(substitution))
    loss = nmse(y, problem.values(p))
    if not np.isfinite(loss):
        return None
    if fixed and tree_size(law) < tree_size(tidy(expr_p.xreplace({s: sympy.Float(float(v)) for s, v in zip(params, unrounded, strict=True)}))):
        # a rounding collapsed the law (sin(0·x) vanished, 1/3·x + c·x merged): the merged
        # constants are refitted and tested for rounding in the smaller law they now form
        return refit_and_simplify(law, inputs, X, y, round_below=round_below) or FittedLaw(expr=law, loss=loss)
    return FittedLaw(expr=law, loss=loss)
