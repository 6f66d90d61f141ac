"""The symbolic regression engine behind :func:`toolphys.learn.fit_expression` (DESIGN §5).

The backend is pyoperon (C++ Operon) run as a two-objective NSGA-II search, accuracy (R²) against
tree length, so that it returns a whole Pareto front instead of one model chosen by its own
default. Each front model is translated node by node into sympy (an Operon variable node is
``weight · x``; a postfix node's first operand is the one pushed last). One thread and a seed
make a run deterministic as long as it stops on its generation/evaluation budget before
``max_time``.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass
from functools import reduce

import numpy as np
import sympy

from toolphys.errors import LearnError

__all__ = ["OperonEngine", "operon_tree_to_sympy", "DEFAULT_OPERATORS"]

#: primitives offered to the search: arithmetic, powers and roots, trigonometric terms
DEFAULT_OPERATORS = ("add", "sub", "mul", "div", "square", "sqrt", "pow", "sin", "cos")


def _apply(name: str, args: list[sympy.Expr]) -> sympy.Expr:
    if name == "Add":
        return reduce(operator.add, args)
    if name == "Mul":
        return reduce(operator.mul, args)
    if name == "Sub":
        return args[0] - reduce(operator.add, args[1:]) if len(args) > 1 else -args[0]
    if name == "Div":
        return args[0] / reduce(operator.mul, args[1:]) if len(args) > 1 else 1 / args[0]
    if name in ("Pow", "Powabs"):
        base = sympy.Abs(args[0]) if name == "Powabs" else args[0]
        return base ** args[1]
    if name == "Aq":
        return args[0] / sympy.sqrt(1 + args[1] ** 2)
    unary = {
        "Square": lambda a: a**2,
        "Sqrt": sympy.sqrt,
        "Sqrtabs": lambda a: sympy.sqrt(sympy.Abs(a)),
        "Cbrt": sympy.cbrt,
        "Sin": sympy.sin,
        "Cos": sympy.cos,
        "Tan": sympy.tan,
        "Tanh": sympy.tanh,
        "Asin": sympy.asin,
        "Exp": sympy.exp,
        "Log": sympy.log,
        "Logabs": lambda a: sympy.log(sympy.Abs(a)),
        "Abs": sympy.Abs,
    }
    if name in unary:
        return unary[name](args[0])
    raise LearnError(f"Operon node type '{name}' has no sympy translation")


def operon_tree_to_sympy(tree, symbol_of_hash: dict[int, sympy.Symbol]) -> sympy.Expr:
    """Translate an Operon tree (postfix nodes) into a sympy expression.

    Parameters
    ----------
    tree : pyoperon.Tree
        The model.
    symbol_of_hash : dict
        Operon variable hash -> sympy symbol.
    """
    stack: list[sympy.Expr] = []
    for node in tree.Nodes:
        kind = str(node.Type).rsplit(".", 1)[-1]
        if kind == "Constant":
            stack.append(sympy.Float(float(node.Value)))
        elif kind == "Variable":
            stack.append(sympy.Float(float(node.Value)) * symbol_of_hash[node.HashValue])
        else:
            args = [stack.pop() for _ in range(node.Arity)]
            stack.append(_apply(kind, args))
    if len(stack) != 1:
        raise LearnError(f"malformed Operon tree: {len(stack)} expressions left on the stack")
    return stack[0]


@dataclass(frozen=True)
class OperonEngine:
    """Settings of a pyoperon NSGA-II run (accuracy vs length) that returns the Pareto front.

    Parameters
    ----------
    operators : tuple of str
        Operon primitive names offered to the search (``constant`` and ``variable`` are added).
    max_length : int
        Longest tree (Operon nodes) the search may build.
    population_size, generations, max_evaluations : int
        The search budget; with ``n_threads=1`` a run ending on this budget is deterministic.
    max_time : float
        Wall-clock cap of all restarts together (s); a run stopped by it is not reproducible.
    restarts : int
        Independent runs (seeds drawn from ``numpy.random.SeedSequence(seed)``) whose fronts
        are pooled: the search is stochastic and a second start often finds what a first missed.
    """

    operators: tuple[str, ...] = DEFAULT_OPERATORS
    max_length: int = 30
    population_size: int = 500
    generations: int = 500
    max_evaluations: int = 200_000
    max_time: float = 30.0
    restarts: int = 2

    def front(self, X: np.ndarray, y: np.ndarray, symbols: list[sympy.Symbol], seed: int) -> list[sympy.Expr]:
        """Run the search and return every Pareto-front model as a sympy expression."""
        from pyoperon.sklearn import SymbolicRegressor

        X = np.array(X, dtype=np.float64, order="C")
        y = np.array(y, dtype=np.float64)
        laws: list[sympy.Expr] = []
        for state in np.random.SeedSequence(int(seed)).generate_state(self.restarts, dtype=np.uint32):
            regressor = SymbolicRegressor(
                allowed_symbols=",".join((*self.operators, "constant", "variable")),
                objectives=["r2", "length"],
                max_length=self.max_length,
                population_size=self.population_size,
                generations=self.generations,
                max_evaluations=self.max_evaluations,
                max_time=max(1, int(np.ceil(self.max_time / self.restarts))),
                n_threads=1,
                random_state=int(state),
            )
            regressor.fit(X, y)
            by_name = {name: hash_ for hash_, name in regressor.variables_.items()}
            symbol_of_hash = {by_name[f"X{i + 1}"]: s for i, s in enumerate(symbols)}
            laws.extend(operon_tree_to_sympy(model["tree"], symbol_of_hash) for model in regressor.pareto_front_)
        return laws
