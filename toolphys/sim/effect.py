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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from toolphys.errors import ConfigError

__all__ = ["EffectRule", "classify", "effect_rule", "STATUSES"]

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
