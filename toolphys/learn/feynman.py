"""The Feynman benchmark with units: 34 equations of the AI Feynman set, each a :class:`Law`.

Source: S.-M. Udrescu and M. Tegmark, "AI Feynman: a physics-inspired method for symbolic
regression", Science Advances 6, eaay2631 (2020), doi:10.1126/sciadv.aay2631, as distributed
in PhySO's Feynman problem set (W. Tenachi et al., github.com/WassimTenachi/PhySO,
``physo/benchmark/FeynmanDataset/FeynmanEquations.csv``: equations, variable names and
sampling ranges; ``units.csv``: units). The equations, names and ranges are the CSV's; the
units are written here in SI notation (:mod:`toolphys.learn.units`) from each quantity's
physical meaning, which matches PhySO's table except that number densities (``n_0`` of I.40.1)
carry ``m^-3`` where PhySO makes them dimensionless.

Selection, fixed before any run: every third equation of the CSV in its file order (rows 1, 4,
7, …, 100 of its 100 equations), 34 equations over the three volumes. Two rows of the CSV name a
variable in the formula that they do not list; it is added with the range of the set's other
angles or components, ``[1, 5]``: ``theta`` of I.18.12 and ``Bz`` of III.10.19.

Data: ``Law.sample(n, noise=…, seed=…)`` draws each variable uniformly in its range from
``numpy.random.default_rng(seed)`` and adds ``noise · rms(y) · N(0, 1)`` (SRBench convention).
"""

from __future__ import annotations

from toolphys.learn.engine import DEFAULT_OPERATORS
from toolphys.learn.formulas import Law

__all__ = ["FEYNMAN_LAWS", "QUICK_FEYNMAN_LAWS", "FEYNMAN_OPERATORS"]

#: the primitives of the search: the default set (arithmetic, square, sqrt, pow, sin, cos), the
#: other functions the 34 formulas use (exp, asin) and log, the inverse of exp
FEYNMAN_OPERATORS = (*DEFAULT_OPERATORS, "exp", "log", "asin")

_EPSILON = "C^2 N^-1 m^-2"


def _law(name: str, target: str, target_unit: str, formula: str, *variables: tuple[str, str, float, float]) -> Law:
    """A law from ``(variable, unit, low, high)`` rows."""
    return Law(
        name,
        formula,
        {v: (float(lo), float(hi)) for v, _, lo, hi in variables},
        units={v: unit for v, unit, _, _ in variables},
        target=target,
        target_unit=target_unit,
    )


FEYNMAN_LAWS: tuple[Law, ...] = (
    _law("I.6.2a", "f", "1", "exp(-theta**2/2)/sqrt(2*pi)", ("theta", "1", 1, 3)),
    _law("I.8.14", "d", "m", "sqrt((x2-x1)**2+(y2-y1)**2)", ("x1", "m", 1, 5), ("x2", "m", 1, 5), ("y1", "m", 1, 5), ("y2", "m", 1, 5)),
    _law("I.11.19", "A", "m^2", "x1*y1+x2*y2+x3*y3", *((v, "m", 1, 5) for v in ("x1", "x2", "x3", "y1", "y2", "y3"))),
    _law("I.12.4", "Ef", "V/m", "q1*r/(4*pi*epsilon*r**3)", ("q1", "C", 1, 5), ("epsilon", _EPSILON, 1, 5), ("r", "m", 1, 5)),
    _law("I.13.4", "K", "J", "1/2*m*(v**2+u**2+w**2)", ("m", "kg", 1, 5), ("v", "m/s", 1, 5), ("u", "m/s", 1, 5), ("w", "m/s", 1, 5)),
    _law("I.14.4", "U", "J", "1/2*k_spring*x**2", ("k_spring", "N/m", 1, 5), ("x", "m", 1, 5)),
    _law("I.15.1", "p", "kg m/s", "m_0*v/sqrt(1-v**2/c**2)", ("m_0", "kg", 1, 5), ("v", "m/s", 1, 2), ("c", "m/s", 3, 10)),
    _law("I.18.12", "tau", "N m", "r*F*sin(theta)", ("r", "m", 1, 5), ("F", "N", 1, 5), ("theta", "rad", 1, 5)),
    _law("I.25.13", "Volt", "V", "q/C", ("q", "C", 1, 5), ("C", "F", 1, 5)),
    _law("I.29.4", "k", "1/m", "omega/c", ("omega", "rad/s", 1, 10), ("c", "m/s", 1, 10)),
    _law("I.30.5", "theta", "rad", "asin(lambd/(n*d))", ("lambd", "m", 1, 2), ("d", "m", 2, 5), ("n", "1", 1, 5)),
    _law("I.34.8", "omega", "rad/s", "q*v*B/p", ("q", "C", 1, 5), ("v", "m/s", 1, 5), ("B", "T", 1, 5), ("p", "kg m/s", 1, 5)),
    _law("I.34.27", "E_n", "J", "(h/(2*pi))*omega", ("omega", "rad/s", 1, 5), ("h", "J s", 1, 5)),
    _law("I.39.1", "E_n", "J", "3/2*pr*V", ("pr", "Pa", 1, 5), ("V", "m^3", 1, 5)),
    _law(
        "I.40.1", "n", "m^-3", "n_0*exp(-m*g*x/(kb*T))",
        ("n_0", "m^-3", 1, 5), ("m", "kg", 1, 5), ("x", "m", 1, 5), ("T", "K", 1, 5), ("g", "m/s^2", 1, 5), ("kb", "J/K", 1, 5),
    ),
    _law("I.43.31", "D", "m^2/s", "mob*kb*T", ("mob", "s/kg", 1, 5), ("T", "K", 1, 5), ("kb", "J/K", 1, 5)),
    _law("I.47.23", "c", "m/s", "sqrt(gamma*pr/rho)", ("gamma", "1", 1, 5), ("pr", "Pa", 1, 5), ("rho", "kg/m^3", 1, 5)),
    _law(
        "II.2.42", "Pwr", "W", "kappa*(T2-T1)*A/d",
        ("kappa", "W/(m K)", 1, 5), ("T1", "K", 1, 5), ("T2", "K", 1, 5), ("A", "m^2", 1, 5), ("d", "m", 1, 5),
    ),
    _law(
        "II.6.11", "Volt", "V", "1/(4*pi*epsilon)*p_d*cos(theta)/r**2",
        ("epsilon", _EPSILON, 1, 3), ("p_d", "C m", 1, 3), ("theta", "rad", 1, 3), ("r", "m", 1, 3),
    ),
    _law("II.8.7", "E_n", "J", "3/5*q**2/(4*pi*epsilon*d)", ("q", "C", 1, 5), ("epsilon", _EPSILON, 1, 5), ("d", "m", 1, 5)),
    _law(
        "II.11.3", "x", "m", "q*Ef/(m*(omega_0**2-omega**2))",
        ("q", "C", 1, 3), ("Ef", "V/m", 1, 3), ("m", "kg", 1, 3), ("omega_0", "rad/s", 3, 5), ("omega", "rad/s", 1, 2),
    ),
    _law(
        "II.11.27", "Pol", "C/m^2", "n*alpha/(1-(n*alpha/3))*epsilon*Ef",
        ("n", "1", 0, 1), ("alpha", "1", 0, 1), ("epsilon", _EPSILON, 1, 2), ("Ef", "V/m", 1, 2),
    ),
    _law("II.13.23", "rho_c", "C/m^3", "rho_c_0/sqrt(1-v**2/c**2)", ("rho_c_0", "C/m^3", 1, 5), ("v", "m/s", 1, 2), ("c", "m/s", 3, 10)),
    _law("II.15.5", "E_n", "J", "-p_d*Ef*cos(theta)", ("p_d", "C m", 1, 5), ("Ef", "V/m", 1, 5), ("theta", "rad", 1, 5)),
    _law("II.27.16", "flux", "W/m^2", "epsilon*c*Ef**2", ("epsilon", _EPSILON, 1, 5), ("c", "m/s", 1, 5), ("Ef", "V/m", 1, 5)),
    _law("II.34.2", "mom", "A m^2", "q*v*r/2", ("q", "C", 1, 5), ("v", "m/s", 1, 5), ("r", "m", 1, 5)),
    _law(
        "II.34.29b", "E_n", "J", "g_*mom*B*Jz/(h/(2*pi))",
        ("g_", "1", 1, 5), ("h", "J s", 1, 5), ("Jz", "J s", 1, 5), ("mom", "A m^2", 1, 5), ("B", "T", 1, 5),
    ),
    _law(
        "II.36.38", "f", "1", "mom*H/(kb*T)+(mom*alpha)/(epsilon*c**2*kb*T)*M",
        ("mom", "A m^2", 1, 3), ("H", "T", 1, 3), ("kb", "J/K", 1, 3), ("T", "K", 1, 3),
        ("alpha", "1", 1, 3), ("epsilon", _EPSILON, 1, 3), ("c", "m/s", 1, 3), ("M", "A/m", 1, 3),
    ),
    _law("II.38.14", "mu_S", "Pa", "Y/(2*(1+sigma))", ("Y", "Pa", 1, 5), ("sigma", "1", 1, 5)),
    _law("III.7.38", "omega", "rad/s", "2*mom*B/(h/(2*pi))", ("mom", "A m^2", 1, 5), ("B", "T", 1, 5), ("h", "J s", 1, 5)),
    _law("III.10.19", "E_n", "J", "mom*sqrt(Bx**2+By**2+Bz**2)", ("mom", "A m^2", 1, 5), ("Bx", "T", 1, 5), ("By", "T", 1, 5), ("Bz", "T", 1, 5)),
    _law(
        "III.14.14", "I", "A", "I_0*(exp(q*Volt/(kb*T))-1)",
        ("I_0", "A", 1, 5), ("q", "C", 1, 2), ("Volt", "V", 1, 2), ("kb", "J/K", 1, 2), ("T", "K", 1, 2),
    ),
    _law("III.15.27", "k", "1/m", "2*pi*alpha/(n*d)", ("alpha", "1", 1, 5), ("n", "1", 1, 5), ("d", "m", 1, 5)),
    _law("III.21.20", "j", "A/m^2", "-rho_c_0*q*A_vec/m", ("rho_c_0", "C/m^3", 1, 5), ("q", "C", 1, 5), ("A_vec", "T m", 1, 5), ("m", "kg", 1, 5)),
)

#: ``bench learn --quick``: a law found without search (I.12.4), one with a relativistic
#: factor (I.15.1), one with a trigonometric term (II.6.11), one with an exponential (I.40.1)
QUICK_FEYNMAN_LAWS: tuple[Law, ...] = tuple(law for law in FEYNMAN_LAWS if law.name in ("I.12.4", "I.15.1", "II.6.11", "I.40.1"))
