"""toolphys.learn: which physical properties produce a tool-use effect, and the goal they imply.

Symbolic regression (:func:`fit_expression`, pyoperon behind it; given units, read by
:func:`parse_unit`, it searches over the Buckingham-π groups of :func:`buckingham_pi`), IDSR
(:func:`idsr`, the paper's Algorithm 1) building a Physical Relation Graph (:class:`PRG`), and
Gaussian-mixture goal sampling (:class:`GoalSampler`) from a desired effect down to ``v_tool``
and ``d_tool`` (DESIGN §5).
"""

from toolphys.learn.contribution import shares, variance_drops
from toolphys.learn.dimensional_analysis import PiGroups, buckingham_pi
from toolphys.learn.engine import OperonEngine
from toolphys.learn.expression import Expression, nmse
from toolphys.learn.feynman import FEYNMAN_LAWS, QUICK_FEYNMAN_LAWS
from toolphys.learn.fitting import fit_expression, fit_front
from toolphys.learn.formulas import LAWS, QUICK_LAWS, Law
from toolphys.learn.gmm import GaussianMixture, fit_mixture
from toolphys.learn.goal_sampler import GoalSampler
from toolphys.learn.hierarchy import LEVELS, Hierarchy, split_name
from toolphys.learn.iterative_deepening import deepen, idsr
from toolphys.learn.model_selection import select_law
from toolphys.learn.plain_symbolic_regression import compare_with_idsr, plain_regression
from toolphys.learn.prg import PRG, Edge
from toolphys.learn.prg_plot import draw_prg
from toolphys.learn.recovery import is_exact_recovery
from toolphys.learn.simplify import refit_and_simplify
from toolphys.learn.synthetic import planted_chain, planted_dataset
from toolphys.learn.units import Dimension, parse_unit

__all__ = [
    "Expression",
    "OperonEngine",
    "fit_expression",
    "fit_front",
    "select_law",
    "refit_and_simplify",
    "nmse",
    "Hierarchy",
    "LEVELS",
    "split_name",
    "idsr",
    "deepen",
    "PRG",
    "Edge",
    "draw_prg",
    "variance_drops",
    "shares",
    "GaussianMixture",
    "fit_mixture",
    "GoalSampler",
    "plain_regression",
    "compare_with_idsr",
    "Law",
    "LAWS",
    "QUICK_LAWS",
    "is_exact_recovery",
    "planted_dataset",
    "planted_chain",
    "Dimension",
    "parse_unit",
    "PiGroups",
    "buckingham_pi",
    "FEYNMAN_LAWS",
    "QUICK_FEYNMAN_LAWS",
]
