"""`GoalSampler`: from a desired effect down the PRG to a goal for the planner (paper §III-D).

The PRG's path gives consecutive sets of variables: the effect ``E``, the Simulation variables
``S`` its law uses, and the Action variables its laws use, of which ``A`` are those a goal is
made of (below: the velocity, its components, the orientation, the kinetic energy, the momentum,
the part area; all of the path's when it reaches none of them; the others are
``GoalSampler.unused_action``). One Gaussian mixture is fitted on ``(E, S)`` and one on
``(S, A)`` (EM, components by BIC, :mod:`toolphys.learn.gmm`). Sampling draws
``s ~ p(S | E = e*)`` and then, per draw, ``a ~ p(A | S = s)``, both in closed form. Leaving the
Action variables no goal uses out of the mixture changes nothing a goal reads (a mixture's
marginal is the mixture over the kept variables) and keeps its dimension within what the trials
can fit.

The Action draws become a :class:`~toolphys.goal.GoalSpec` (variables matched by their dotted
name, any ``:feature`` suffix ignored):

* ``v_tool``: the learned components ``action.velocity.x|y|z`` (unlearned ones are 0); when only
  the speed ``action.velocity`` is learned, the direction is straight down, ``(0, 0, −speed)``;
  when no velocity variable is learned, the data mean of the velocity components (or of the
  speed, downwards) is used.
* ``d_tool``: the learned ``action.orientation`` (rad), clipped to ``[0, π]``; 0 when not learned.
* ``contact_point``: given by the caller.
* the quantity delivered (`toolphys.goal`): what the PRG's Action level reaches, among the
  quantities the planner can express, in the order ``action.kinetic_energy``,
  ``action.momentum``, ``action.velocity`` (``quantity=`` asks for one); the goal's ``value`` is
  the draw's (its magnitude) and ``v_tool`` then gives the direction. Its ``tolerance`` is the
  relative spread ``std / |mean|`` of the quantity over the ``n`` draws of one call (0 for a
  single draw): the conditional spread of the mixture given the desired effect. When the PRG
  reaches none of them, the goal is on the velocity as above.
* ``max_part_area``: the draw's ``action.part_area`` (m²) when the PRG reaches it: the effect
  came through parts no larger; None otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import polars as pl

from toolphys.errors import LearnError
from toolphys.goal import GOAL_QUANTITIES, GoalSpec
from toolphys.learn.gmm import GaussianMixture, fit_mixture
from toolphys.learn.hierarchy import is_variable_name, split_name
from toolphys.learn.prg import PRG
from toolphys.learn.validation import check_column

__all__ = ["GoalSampler"]

_SPEED = "action.velocity"
_COMPONENTS = ("action.velocity.x", "action.velocity.y", "action.velocity.z")
_ORIENTATION = "action.orientation"
_PART_AREA = "action.part_area"
#: the quantities a learned goal is put on, first reached first
_QUANTITY_ORDER = ("action.kinetic_energy", "action.momentum", "action.velocity")
#: the Action variables a goal is made of (module doc)
_GOAL_VARIABLES = frozenset((*_COMPONENTS, _SPEED, _ORIENTATION, *_QUANTITY_ORDER, _PART_AREA))


def _by_base(names: Sequence[str]) -> dict[str, str]:
    return {split_name(name)[0]: name for name in names}


class GoalSampler:
    """Sample goals for a desired effect along a PRG's chain (module doc).

    Parameters
    ----------
    dataset : polars.DataFrame
        The trials the PRG was learned from.
    prg : PRG
        The learned graph; its path must reach the Simulation level.
    max_components : int
        Largest number of mixture components tried (BIC picks).
    seed : int
        Seed of the EM fits.
    """

    def __init__(self, dataset, prg: PRG, *, max_components: int = 5, seed: int = 0):
        path = prg.path()
        if len(path) < 2:
            raise LearnError(f"the PRG explains nothing about '{prg.target}': no variable has an edge into it")
        self.prg = prg
        self.effect = prg.target
        self.simulation = path[1]
        reached = path[2] if len(path) > 2 else ()
        used = tuple(v for v in reached if split_name(v)[0] in _GOAL_VARIABLES)
        self.action = used or reached
        self.unused_action = tuple(v for v in reached if v not in self.action)
        if not isinstance(dataset, pl.DataFrame):
            raise LearnError(f"dataset must be a polars DataFrame (one row per trial), got {type(dataset).__name__}")
        if "status" in dataset.columns and dataset["status"].dtype == pl.String:
            dataset = dataset.filter(pl.col("status") == "ok")
        needed = [self.effect, *self.simulation, *self.action]
        missing = [v for v in needed if v not in dataset.columns]
        if missing:
            raise LearnError(f"the dataset lacks the PRG's variables {missing}")
        for name in needed:
            check_column(dataset[name].to_numpy(), name, "dataset")
        frame = dataset.select([c for c in dataset.columns if is_variable_name(c)])
        self._frame = frame
        upper = [self.effect, *self.simulation]
        self.effect_mixture = fit_mixture(frame.select(upper).to_numpy(), max_components=max_components, seed=seed, names=upper)
        self.action_mixture: GaussianMixture | None = None
        if self.action:
            lower = [*self.simulation, *self.action]
            self.action_mixture = fit_mixture(frame.select(lower).to_numpy(), max_components=max_components, seed=seed, names=lower)

    def sample_variables(self, effect: float, n: int = 1, seed: int = 0) -> pl.DataFrame:
        """``n`` draws of the chain's Simulation and Action variables given ``effect``."""
        if not np.isfinite(effect):
            raise LearnError(f"desired effect '{self.effect}' must be finite, got {effect}")
        if n < 1:
            raise LearnError(f"n must be at least 1, got {n}")
        rng = np.random.default_rng(seed)
        s = self.effect_mixture.condition([0], [effect]).sample(n, rng)
        columns = {name: s[:, j] for j, name in enumerate(self.simulation)}
        if self.action_mixture is not None:
            a = self.action_mixture.sample_conditional(range(len(self.simulation)), s, rng)
            columns.update({name: a[:, j] for j, name in enumerate(self.action)})
        return pl.DataFrame(columns)

    def _velocity(self, draw: dict[str, float]) -> np.ndarray:
        learned = _by_base(self.action)
        if any(c in learned for c in _COMPONENTS):
            return np.array([draw[learned[c]] if c in learned else 0.0 for c in _COMPONENTS])
        if _SPEED in learned:
            return np.array([0.0, 0.0, -abs(draw[learned[_SPEED]])])
        data = {**_by_base(self._frame.columns), **{c: c for c in self._frame.columns}}  # canonical columns first
        if any(c in data for c in _COMPONENTS):
            return np.array([float(self._frame[data[c]].mean()) if c in data else 0.0 for c in _COMPONENTS])
        if _SPEED in data:
            return np.array([0.0, 0.0, -abs(float(self._frame[data[_SPEED]].mean()))])
        raise LearnError("no velocity variable (action.velocity[.x|y|z]) in the PRG or the dataset; a goal needs v_tool")

    @property
    def reachable_quantities(self) -> list[str]:
        """The goal quantities (`toolphys.goal.GOAL_QUANTITIES`) the PRG's Action level reaches."""
        learned = _by_base(self.action)
        return [q for q in _QUANTITY_ORDER if q in learned]

    def goal_quantity(self, quantity: str | None = None) -> str:
        """The quantity goals are put on: ``quantity`` when the PRG reaches it, else the first
        reached (module doc), else ``action.velocity``.

        Raises `LearnError` for a quantity the planner cannot express or the PRG does not reach,
        listing the ones it does."""
        reached = self.reachable_quantities
        if quantity is None:
            return reached[0] if reached else "action.velocity"
        if quantity not in GOAL_QUANTITIES:
            raise LearnError(f"the planner cannot express a goal on {quantity!r}; expressible quantities: "
                             f"{', '.join(GOAL_QUANTITIES)}")
        if quantity not in reached and quantity != "action.velocity":
            raise LearnError(f"the PRG of '{self.effect}' does not reach {quantity}; its Action level reaches "
                             f"{list(self.action) or 'nothing'}, expressible among them: {reached or ['action.velocity']}")
        return quantity

    def sample(self, effect: float, n: int = 1, seed: int = 0, contact_point=(0.0, 0.0, 0.0),
               quantity: str | None = None) -> list[GoalSpec]:
        """``n`` goals for the desired ``effect`` (module doc), reproducible by ``seed``, on
        ``quantity`` (default: the first the PRG reaches, `goal_quantity`)."""
        quantity = self.goal_quantity(quantity)
        draws = self.sample_variables(effect, n, seed)
        learned = _by_base(self.action)
        velocities = [self._velocity(draw) for draw in draws.iter_rows(named=True)]
        if quantity == "action.velocity":  # the speed of v_tool, whichever velocity variables were drawn
            values = np.linalg.norm(velocities, axis=1)
        else:
            values = np.abs(draws[learned[quantity]].to_numpy())
        tolerance = float(np.std(values) / abs(np.mean(values))) if len(values) > 1 else 0.0
        goals = []
        for draw, v_tool, value in zip(draws.iter_rows(named=True), velocities, values, strict=True):
            d_tool = float(np.clip(draw[learned[_ORIENTATION]], 0.0, np.pi)) if _ORIENTATION in learned else 0.0
            goals.append(
                GoalSpec(
                    contact_point=contact_point,
                    v_tool=v_tool,
                    d_tool=d_tool,
                    meta={"effect": {self.effect: float(effect)}, "sampled": {k: float(v) for k, v in draw.items()}},
                    quantity=quantity,
                    value=float(value),
                    tolerance=tolerance,
                    max_part_area=abs(float(draw[learned[_PART_AREA]])) if _PART_AREA in learned else None,
                )
            )
        return goals
