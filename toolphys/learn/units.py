"""Units as data: a unit string parses into the exponents of the seven SI base dimensions.

A :class:`Dimension` is the vector of exponents of ``(m, kg, s, A, K, mol, cd)``: a newton,
``kg m s^-2``, is ``(1, 1, -2, 0, 0, 0, 0)``. Dimensions multiply (exponents add), divide
(exponents subtract) and take rational powers (exponents scale), so ``Dimension`` is the
group a dimensional analysis works in.

Notation of a unit string (the registry's, ``toolphys/sim/properties.py``, extended):

* symbols of the SI base units ``m kg s A K mol cd`` and of the coherent derived units
  ``N J W Pa C V T Hz Ohm F H Wb S`` (:data:`SYMBOLS`); ``rad`` and ``sr`` are dimensionless,
  and so is ``1``; no prefixes (``mm``, ``kN`` and ``g`` are unknown: SI values are stored
  in coherent units);
* a product is a list of factors separated by spaces (``N s``, ``kg m``; ``*`` and ``·`` are
  accepted too); a factor may carry an integer power, ``m^2``, ``s^-1``;
* ``/`` divides by the product that follows it, up to the next ``/``: ``kg m/s`` is
  ``kg m s^-1``, ``W/m^2`` is ``W m^-2``, ``J/kg K`` is ``J kg^-1 K^-1``, ``1/s`` is ``s^-1``;
  parentheses group, ``W/(m K)``.

So ``C^2 N^-1 m^-2`` (the unit of ε₀) is ``(-3, -1, 4, 2, 0, 0, 0)``. A malformed or unknown unit
string raises :class:`~toolphys.errors.LearnError` naming the variable and the string.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction

from toolphys.errors import LearnError

__all__ = ["BASE_UNITS", "SYMBOLS", "Dimension", "DIMENSIONLESS", "parse_unit", "unit_strings"]

#: the SI base units, in the order of :attr:`Dimension.exponents`
BASE_UNITS = ("m", "kg", "s", "A", "K", "mol", "cd")


@dataclass(frozen=True)
class Dimension:
    """Exponents of the SI base dimensions ``(m, kg, s, A, K, mol, cd)``, exact rationals.

    Parameters
    ----------
    exponents : tuple of Fraction
        One exponent per entry of :data:`BASE_UNITS` (integers and fractions are converted).
    """

    exponents: tuple[Fraction, ...]

    def __post_init__(self):
        if len(self.exponents) != len(BASE_UNITS):
            raise LearnError(f"a dimension has {len(BASE_UNITS)} exponents {BASE_UNITS}, got {len(self.exponents)}")
        object.__setattr__(self, "exponents", tuple(Fraction(e) for e in self.exponents))

    @classmethod
    def of(cls, **exponents) -> Dimension:
        """A dimension from keyword exponents of base units, ``Dimension.of(m=1, s=-1)``."""
        unknown = sorted(set(exponents) - set(BASE_UNITS))
        if unknown:
            raise LearnError(f"{unknown} are not SI base units; the base units are {BASE_UNITS}")
        return cls(tuple(exponents.get(unit, 0) for unit in BASE_UNITS))

    def __mul__(self, other: Dimension) -> Dimension:
        return Dimension(tuple(a + b for a, b in zip(self.exponents, other.exponents, strict=True)))

    def __truediv__(self, other: Dimension) -> Dimension:
        return Dimension(tuple(a - b for a, b in zip(self.exponents, other.exponents, strict=True)))

    def __pow__(self, power) -> Dimension:
        power = Fraction(power)
        return Dimension(tuple(e * power for e in self.exponents))

    def __str__(self) -> str:
        """The base-unit product, ``kg m s^-2`` (``1`` when dimensionless, ``m^(1/2)`` for a fraction)."""
        factors = [unit if e == 1 else f"{unit}^{e}" if e.denominator == 1 else f"{unit}^({e})" for unit, e in zip(BASE_UNITS, self.exponents, strict=True) if e]
        return " ".join(factors) or "1"


DIMENSIONLESS = Dimension.of()

#: unit symbol -> its dimension (base units, coherent derived units, the dimensionless angles)
SYMBOLS: dict[str, Dimension] = {
    "m": Dimension.of(m=1),
    "kg": Dimension.of(kg=1),
    "s": Dimension.of(s=1),
    "A": Dimension.of(A=1),
    "K": Dimension.of(K=1),
    "mol": Dimension.of(mol=1),
    "cd": Dimension.of(cd=1),
    "rad": DIMENSIONLESS,
    "sr": DIMENSIONLESS,
    "Hz": Dimension.of(s=-1),
    "N": Dimension.of(kg=1, m=1, s=-2),
    "J": Dimension.of(kg=1, m=2, s=-2),
    "W": Dimension.of(kg=1, m=2, s=-3),
    "Pa": Dimension.of(kg=1, m=-1, s=-2),
    "C": Dimension.of(A=1, s=1),
    "V": Dimension.of(kg=1, m=2, s=-3, A=-1),
    "Ohm": Dimension.of(kg=1, m=2, s=-3, A=-2),
    "S": Dimension.of(kg=-1, m=-2, s=3, A=2),
    "F": Dimension.of(kg=-1, m=-2, s=4, A=2),
    "Wb": Dimension.of(kg=1, m=2, s=-2, A=-1),
    "T": Dimension.of(kg=1, s=-2, A=-1),
    "H": Dimension.of(kg=1, m=2, s=-2, A=-2),
}

_TOKEN = re.compile(r"\s*(?:(?P<symbol>[A-Za-z]+)|(?P<number>[+-]?\d+)|(?P<op>[/^()*·]))")


def _tokens(text: str) -> list[str]:
    tokens, position = [], 0
    text = text.strip()
    while position < len(text):
        match = _TOKEN.match(text, position)
        if match is None or match.end() == position:
            raise ValueError(f"unexpected character {text[position]!r} at position {position}")
        tokens.append(match.group(match.lastgroup))
        position = match.end()
    return tokens


class _Parser:
    """Recursive descent over ``quotient := product ('/' product)*``, ``product := power+``,
    ``power := atom ('^' integer)?``, ``atom := symbol | '1' | '(' quotient ')'``."""

    def __init__(self, tokens: list[str]):
        self.tokens = tokens
        self.i = 0

    def peek(self) -> str | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self) -> str:
        token = self.peek()
        if token is None:
            raise ValueError("the string ends where a unit was expected")
        self.i += 1
        return token

    def quotient(self) -> Dimension:
        value = self.product()
        while self.peek() == "/":
            self.take()
            value = value / self.product()
        return value

    def product(self) -> Dimension:
        value = self.power()
        while self.peek() not in (None, "/", ")"):
            if self.peek() in ("*", "·"):
                self.take()
            value = value * self.power()
        return value

    def power(self) -> Dimension:
        value = self.atom()
        if self.peek() == "^":
            self.take()
            exponent = self.peek()
            if exponent is None or not re.fullmatch(r"[+-]?\d+", exponent):
                raise ValueError(f"'^' must be followed by an integer, got {exponent or 'the end'!r}")
            value = value ** int(self.take())
        return value

    def atom(self) -> Dimension:
        token = self.take()
        if token == "(":
            value = self.quotient()
            if self.peek() != ")":
                raise ValueError("'(' is not closed")
            self.take()
            return value
        if token == "1":
            return DIMENSIONLESS
        if token in SYMBOLS:
            return SYMBOLS[token]
        if token.isalpha():
            raise ValueError(f"unknown unit symbol {token!r}; known: {' '.join(SYMBOLS)} and 1")
        raise ValueError(f"expected a unit symbol, got {token!r}")


def parse_unit(text: str, variable: str = "") -> Dimension:
    """The dimension of a unit string (module doc for the notation).

    Parameters
    ----------
    text : str
        The unit, e.g. ``'m/s^2'``, ``'N s'``, ``'C^2 N^-1 m^-2'``, ``'1'``.
    variable : str
        The variable the unit belongs to, named in the error message.

    Raises
    ------
    LearnError
        Unknown symbol, malformed string, or not a string; the message names ``variable`` and ``text``.
    """
    where = f"variable '{variable}': " if variable else ""
    if not isinstance(text, str) or not text.strip():
        raise LearnError(f"{where}unit {text!r} is not a unit string (use '1' for a dimensionless variable)")
    try:
        parser = _Parser(_tokens(text))
        value = parser.quotient()
        if parser.peek() is not None:
            raise ValueError(f"unexpected {parser.peek()!r} after a complete unit")
    except ValueError as exc:
        raise LearnError(f"{where}unit '{text}' cannot be read: {exc}") from None
    return value


def unit_strings(names: Sequence[str], units: Sequence[str] | Mapping[str, str]) -> tuple[str, ...]:
    """One unit string per name, from a sequence in ``names`` order or a mapping name -> unit.

    Raises `LearnError` when a name has no unit or the counts differ.
    """
    names = tuple(names)
    if isinstance(units, Mapping):
        missing = [name for name in names if name not in units]
        if missing:
            raise LearnError(f"no unit given for variable(s) {missing}; every input needs one ('1' if dimensionless)")
        return tuple(units[name] for name in names)
    if isinstance(units, str) or len(units) != len(names):
        raise LearnError(f"{len(names)} variables {list(names)} need {len(names)} unit strings, got {units!r}")
    return tuple(units)
