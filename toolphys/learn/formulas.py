"""The benchmark law set: physics formulas of 1–5 variables the engine must recover.

Products, quotients, powers, square roots and trigonometric terms, with the variables sampled
uniformly in physically sensible ranges (SI units). Each :class:`Law` generates its own data set
``(X, y)`` with a seed and a relative noise level: ``y + ε·rms(y)·N(0, 1)`` (so ``noise=0.01`` is
"1 % noise", the SRBench convention).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy

__all__ = ["Law", "LAWS", "QUICK_LAWS", "law_by_name"]


@dataclass(frozen=True)
class Law:
    """A true law over named variables and the ranges they are sampled from.

    Parameters
    ----------
    name : str
        Short identifier.
    formula : str
        The law in sympy syntax over the variable names.
    ranges : dict
        Variable name -> (low, high), the uniform sampling range.
    units : dict
        Variable name -> SI unit string (:mod:`toolphys.learn.units`); empty for a law without units.
    target : str
        The explained variable's name (``''`` when unnamed).
    target_unit : str or None
        Its unit string (``None`` for a law without units).
    """

    name: str
    formula: str
    ranges: dict
    units: dict = field(default_factory=dict)
    target: str = ""
    target_unit: str | None = None

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.ranges)

    @property
    def input_units(self) -> tuple[str, ...] | None:
        """The inputs' unit strings in ``names`` order (``None`` for a law without units)."""
        return tuple(self.units[name] for name in self.names) if self.units else None

    def sympy(self) -> sympy.Expr:
        """The law as a sympy expression."""
        return sympy.sympify(self.formula, locals={n: sympy.Symbol(n) for n in self.names})

    def sample(self, n: int = 200, *, noise: float = 0.0, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """``n`` rows ``(X, y)``, ``X`` columns in ``names`` order, with relative noise ``noise``."""
        rng = np.random.default_rng(seed)
        X = np.column_stack([rng.uniform(lo, hi, n) for lo, hi in self.ranges.values()])
        symbols = [sympy.Symbol(name) for name in self.names]
        y = np.asarray(sympy.lambdify(symbols, self.sympy(), "numpy")(*X.T), dtype=float)
        y = y + noise * np.sqrt(np.mean(y**2)) * rng.standard_normal(n)
        return X, y


LAWS: tuple[Law, ...] = (
    Law("kinetic_energy", "m*v**2/2", {"m": (0.1, 5.0), "v": (0.5, 5.0)}),
    Law("potential_energy", "m*g*h", {"m": (0.1, 5.0), "g": (1.0, 10.0), "h": (0.1, 2.0)}),
    Law("newton_second", "m*a", {"m": (0.1, 5.0), "a": (-10.0, 10.0)}),
    Law("coulomb", "8.9875517923e9*q1*q2/r**2", {"q1": (1e-6, 5e-6), "q2": (1e-6, 5e-6), "r": (0.05, 0.5)}),
    Law("pendulum_period", "2*pi*sqrt(l/g)", {"l": (0.1, 2.0), "g": (1.0, 10.0)}),
    Law("velocity_component", "v*sin(theta)", {"v": (0.5, 5.0), "theta": (0.0, 1.5)}),
    Law("projectile_range", "v**2*sin(2*theta)/g", {"v": (1.0, 10.0), "theta": (0.1, 1.4), "g": (1.0, 10.0)}),
    Law("spring_energy", "k*x**2/2", {"k": (10.0, 1000.0), "x": (-0.1, 0.1)}),
    Law("centripetal_force", "m*v**2/r", {"m": (0.1, 5.0), "v": (0.5, 5.0), "r": (0.2, 2.0)}),
    Law("free_fall_speed", "sqrt(2*g*h)", {"g": (1.0, 10.0), "h": (0.1, 2.0)}),
    Law("ideal_gas_pressure", "8.314*n*T/V", {"n": (0.5, 5.0), "T": (250.0, 400.0), "V": (0.01, 0.1)}),
    Law("work", "F*d*cos(theta)", {"F": (1.0, 50.0), "d": (0.1, 2.0), "theta": (0.0, 1.5)}),
    Law("rotational_energy", "I*omega**2/2", {"I": (0.01, 1.0), "omega": (1.0, 20.0)}),
    Law("torque", "r*F*sin(theta)", {"r": (0.05, 0.5), "F": (1.0, 50.0), "theta": (0.1, 1.5)}),
    Law("thin_lens_image", "u*f/(u - f)", {"u": (0.5, 2.0), "f": (0.05, 0.3)}),
    Law("springs_in_series", "k1*k2/(k1 + k2)", {"k1": (10.0, 100.0), "k2": (10.0, 100.0)}),
    Law("bernoulli_head", "p + rho*v**2/2 + 9.81*rho*h", {"p": (1e4, 5e4), "rho": (500.0, 1500.0), "v": (0.5, 5.0), "h": (0.1, 2.0)}),
    Law("incline_friction_work", "m*g*d*(sin(theta) + mu*cos(theta))", {"m": (0.5, 5.0), "g": (5.0, 10.0), "d": (0.1, 2.0), "theta": (0.1, 1.2), "mu": (0.1, 0.8)}),
)

#: a small subset for tests and ``bench learn --quick``
QUICK_LAWS: tuple[Law, ...] = tuple(law for law in LAWS if law.name in ("kinetic_energy", "pendulum_period", "velocity_component"))


def law_by_name(name: str) -> Law:
    """The law called ``name``."""
    for law in LAWS:
        if law.name == name:
            return law
    raise KeyError(f"no law '{name}'; laws: {[law.name for law in LAWS]}")
