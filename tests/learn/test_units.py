"""The unit parser: every registry unit, SI identities between derived units, round trips, errors."""

from fractions import Fraction

import pytest

from toolphys.errors import LearnError
from toolphys.learn.units import DIMENSIONLESS, SYMBOLS, Dimension, parse_unit, unit_strings
from toolphys.sim.properties import REGISTRY


@pytest.mark.parametrize("variable", REGISTRY, ids=lambda v: v.name)
def test_every_registry_unit_parses_and_round_trips(variable):
    dimension = parse_unit(variable.unit, variable.name)
    assert parse_unit(str(dimension)) == dimension
    # the registry's v:integral feature is in s·unit
    assert parse_unit(f"({variable.unit}) s") == dimension * parse_unit("s")


def test_registry_units_have_their_physical_dimensions():
    units = {v.unit for v in REGISTRY}
    assert units == {"m", "m/s", "m/s^2", "rad/s", "rad", "J", "N", "m^2", "1", "N s", "Pa", "kg"}
    assert parse_unit("m/s^2") == Dimension.of(m=1, s=-2)
    assert parse_unit("rad/s") == Dimension.of(s=-1)
    assert parse_unit("rad") == parse_unit("1") == DIMENSIONLESS
    assert parse_unit("N s") == Dimension.of(kg=1, m=1, s=-1)  # momentum
    assert parse_unit("J") == Dimension.of(kg=1, m=2, s=-2)
    assert parse_unit("kg") == Dimension.of(kg=1)  # effective mass


@pytest.mark.parametrize(
    "left, right",
    [
        ("N s", "kg m/s"),
        ("J", "N m"),
        ("W", "J/s"),
        ("Pa", "N/m^2"),
        ("C", "A s"),
        ("V", "W/A"),
        ("Ohm", "V/A"),
        ("S", "1/Ohm"),
        ("F", "C/V"),
        ("Wb", "V s"),
        ("T", "Wb/m^2"),
        ("T", "N/(A m)"),
        ("H", "Wb/A"),
        ("Hz", "1/s"),
        ("C^2 N^-1 m^-2", "F/m"),
        ("W/m^2", "kg s^-3"),
        ("J/kg K", "J kg^-1 K^-1"),
        ("kg m/s", "kg*m/s"),
        ("kg m/s", "kg·m·s^-1"),
        ("m/s/s", "m/s^2"),
        ("mol cd sr", "cd mol"),
    ],
)
def test_si_identities(left, right):
    assert parse_unit(left) == parse_unit(right)


def test_dimension_arithmetic_and_printing():
    velocity = parse_unit("m/s")
    assert velocity**2 == parse_unit("m^2 s^-2")
    assert parse_unit("kg") * velocity**2 == parse_unit("J")
    assert parse_unit("J") / parse_unit("kg") == velocity**2
    assert str(parse_unit("N")) == "m kg s^-2"
    assert str(DIMENSIONLESS) == "1"
    assert str(parse_unit("m") ** Fraction(1, 2)) == "m^(1/2)"
    assert all(parse_unit(str(d)) == d for d in SYMBOLS.values())


@pytest.mark.parametrize(
    "text, detail",
    [
        ("mm", "unknown unit symbol 'mm'"),
        ("kN", "unknown unit symbol 'kN'"),
        ("m^", "must be followed by an integer"),
        ("m^x", "must be followed by an integer"),
        ("m^0.5", "unexpected"),
        ("kg m2", "expected a unit symbol, got '2'"),
        ("m//s", "expected a unit symbol, got '/'"),
        ("(m s", "'\\(' is not closed"),
        ("m)", "unexpected '\\)'"),
        ("m%", "unexpected character '%'"),
        ("", "not a unit string"),
        ("  ", "not a unit string"),
    ],
)
def test_a_bad_unit_names_the_variable_and_the_string(text, detail):
    with pytest.raises(LearnError, match=rf"variable 'action\.velocity\.z'.*{detail}") as error:
        parse_unit(text, "action.velocity.z")
    assert repr(text) in str(error.value) or f"'{text}'" in str(error.value)


def test_a_unit_that_is_not_a_string_is_refused():
    with pytest.raises(LearnError, match="variable 'x': unit 3 is not a unit string"):
        parse_unit(3, "x")


def test_units_per_name_from_a_sequence_or_a_mapping():
    assert unit_strings(["a", "b"], ["m", "s"]) == ("m", "s")
    assert unit_strings(["a", "b"], {"b": "s", "a": "m", "c": "kg"}) == ("m", "s")
    with pytest.raises(LearnError, match=r"no unit given for variable\(s\) \['b'\]"):
        unit_strings(["a", "b"], {"a": "m"})
    with pytest.raises(LearnError, match="2 variables .* need 2 unit strings"):
        unit_strings(["a", "b"], ["m"])
