"""The effect of a trial and its status, by a documented per-task rule.

The paper asked people to judge each simulated walnut as *uncracked*, *cracked* or *smashed*;
ours is a rule on the fragments, with thresholds from the task TOML's ``[effect]`` table:

* ``crack`` rule (walnut), on the fragments and on the share of interior faces broken: fragments
  holding less than ``min_fragment`` of the volume are crumbs, the others pieces.
  ``smashed`` when more than ``smash_onset`` of the interior faces broke (crushed), there are
  more than ``max_pieces`` pieces, or the largest holds less than ``min_largest``;
  ``uncracked`` when there is one piece and less than ``crack_onset`` of the faces broke;
  ``cracked`` otherwise (a crack through the shell, or a few large pieces).
* ``cut`` rule (carrot): a blade driven into the carrot crushes a little tissue under its edge;
  on a coarse mesh those are single tets or small clusters that come loose along the cut. So
  fragments holding less than ``min_fragment`` of the volume are crumbs and do not count, and
  the carrot is ``cut`` when, among the remaining pieces (volume ``P``), the two largest
  ``f₁ ≥ f₂`` satisfy ``f₂ ≥ min_piece`` and ``f₁ + f₂ ≥ min_two_largest · P`` (split in two,
  not into three or more pieces); ``uncut`` otherwise (one piece, or everything crumbled).

The simulator judges a trial once, at its end (`toolphys.simulate`), and keeps the judgement on
the trace as an `Effect` (``trace.effect``); everything downstream (dataset rows, executed
strategies, the trial explorer) reads that value rather than applying the rule again.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from toolphys.errors import ConfigError, SimulationError

__all__ = ["Effect", "EffectRule", "classify", "effect_rule", "STATUSES"]

STATUSES = {"crack": ("uncracked", "cracked", "smashed"), "cut": ("uncut", "cut")}


@dataclass(frozen=True)
class EffectRule:
    """Thresholds of a task's status rule (see the module docstring)."""

    kind: str = "crack"
    max_pieces: int = 4
    min_largest: float = 0.4
    min_two_largest: float = 0.9
    min_piece: float = 0.1
    min_fragment: float = 0.05
    crack_onset: float = 0.02
    smash_onset: float = 0.15

    def __post_init__(self):
        if self.kind not in STATUSES:
            raise ConfigError(f"[effect] kind must be one of {sorted(STATUSES)}, got '{self.kind}'")
        if self.max_pieces < 2:
            raise ConfigError(f"[effect] max_pieces must be at least 2, got {self.max_pieces}")
        for name in ("min_largest", "min_two_largest", "min_piece", "min_fragment", "crack_onset", "smash_onset"):
            value = getattr(self, name)
            if not 0.0 < value <= 1.0:
                raise ConfigError(f"[effect] {name} must lie in (0, 1], got {value}")
        if not self.crack_onset < self.smash_onset:
            raise ConfigError(
                f"[effect] crack_onset ({self.crack_onset}) must be below smash_onset ({self.smash_onset})"
            )

    @classmethod
    def from_dict(cls, data: dict, source: str = "[effect]") -> EffectRule:
        unknown = set(data) - set(cls.__dataclass_fields__)
        if unknown:
            raise ConfigError(f"{source}: unknown field(s) {sorted(unknown)}; valid: {sorted(cls.__dataclass_fields__)}")
        return cls(**data)

    @property
    def statuses(self) -> tuple[str, ...]:
        return STATUSES[self.kind]


def classify(fractions, rule: EffectRule, broken_fraction: float = 0.0) -> str:
    """Status of a trial from its fragments' volume fractions (any order, summing to 1) and the
    share of its interior faces that broke."""
    f = np.sort(np.asarray(fractions, dtype=float))[::-1]
    if rule.kind == "cut":
        kept = f[f >= rule.min_fragment]
        if len(kept) < 2:
            return "uncut"
        split = kept[1] >= rule.min_piece and kept[:2].sum() >= rule.min_two_largest * kept.sum()
        return "cut" if split else "uncut"
    large = int(np.sum(f >= rule.min_fragment))
    if broken_fraction > rule.smash_onset or large > rule.max_pieces or f[0] < rule.min_largest:
        return "smashed"
    if large == 1 and broken_fraction < rule.crack_onset:
        return "uncracked"
    return "cracked"


@dataclass(frozen=True)
class Effect:
    """What a trial did to its target, as judged by the task's rule at the end of the trial.

    Build one with `Effect.judge`; the simulator does, once per trial, and keeps it on the
    `toolphys.sim.Trace` (``trace.effect``, saved with the trace by `to_dict`).

    Attributes
    ----------
    fractions : tuple of float
        Volume fractions of the target's fragments (dimensionless, summing to 1), largest first
        (any order is accepted and sorted).
    broken_fraction : float
        Share of the target's interior faces that broke (dimensionless, in [0, 1]).
    status : str
        The rule's label, one of ``rule.statuses`` (``uncracked``, ``cracked``, ``smashed``;
        ``uncut``, ``cut``).
    rule : EffectRule
        The rule that judged the trial.
    """

    fractions: tuple[float, ...]
    broken_fraction: float
    status: str
    rule: EffectRule

    def __post_init__(self):
        fractions = tuple(sorted((float(f) for f in self.fractions), reverse=True))
        if not fractions or fractions[-1] < 0.0 or abs(sum(fractions) - 1.0) > 1e-6:
            raise SimulationError(f"effect: fragment fractions must be non-negative and sum to 1, got {list(fractions)}")
        if not 0.0 <= self.broken_fraction <= 1.0:
            raise SimulationError(f"effect: broken_fraction must lie in [0, 1], got {self.broken_fraction}")
        if self.status not in self.rule.statuses:
            raise SimulationError(
                f"effect: status '{self.status}' is not one of the {self.rule.kind} rule's {list(self.rule.statuses)}"
            )
        object.__setattr__(self, "fractions", fractions)
        object.__setattr__(self, "broken_fraction", float(self.broken_fraction))

    @classmethod
    def judge(cls, fractions, rule: EffectRule, broken_fraction: float = 0.0) -> Effect:
        """The effect of a trial by ``rule`` (`classify`) from its fragments' volume fractions
        (dimensionless, any order, summing to 1) and the share of its interior faces that broke."""
        return cls(tuple(fractions), float(broken_fraction), classify(fractions, rule, broken_fraction), rule)

    @property
    def pieces(self) -> int:
        """Number of fragments (connected components of the target), crumbs included."""
        return len(self.fractions)

    @property
    def largest_fragment(self) -> float:
        """Volume fraction of the largest fragment (dimensionless)."""
        return self.fractions[0]

    def to_dict(self) -> dict:
        """JSON-ready ``pieces``, ``fractions``, ``broken_fraction``, ``status`` and ``rule``."""
        return {"pieces": self.pieces, "fractions": list(self.fractions), "broken_fraction": self.broken_fraction,
                "status": self.status, "rule": dataclasses.asdict(self.rule)}

    @classmethod
    def from_dict(cls, data: dict) -> Effect:
        """The effect `to_dict` wrote, also as older traces held it in ``meta["effect"]`` (without
        ``broken_fraction``: 0; a rule without the thresholds added since: their defaults). The
        status is read, not judged again."""
        missing = [key for key in ("fractions", "status", "rule") if key not in data]
        if missing:
            raise SimulationError(f"effect: missing field(s) {missing}; has {sorted(data)}")
        effect = cls(tuple(data["fractions"]), float(data.get("broken_fraction", 0.0)), str(data["status"]),
                     EffectRule.from_dict(dict(data["rule"]), source="effect rule"))
        if data.get("pieces", effect.pieces) != effect.pieces:
            raise SimulationError(f"effect: pieces {data['pieces']} but {effect.pieces} fragment fractions")
        return effect


def effect_rule(task) -> EffectRule:
    """The status rule of a task (a `toolphys.assets.task.Task`): its ``[effect]`` table; without
    a ``kind``, the rule whose labels are the task's ``effects`` (``uncut, cut`` → ``cut``;
    ``uncracked, cracked, smashed`` → ``crack``)."""
    table = task.section("effect")
    if "kind" not in table:
        kinds = [kind for kind, labels in STATUSES.items() if tuple(labels) == tuple(task.effects)]
        if not kinds:
            raise ConfigError(
                f"{task.path}: no [effect] kind and its effects {list(task.effects)} match no rule; "
                f"set [effect] kind to one of {sorted(STATUSES)}"
            )
        table["kind"] = kinds[0]
    return EffectRule.from_dict(table, source=f"{task.path} [effect]")
