"""toolphys.sim.effect: the cut rule (crumbs crushed under the edge do not spoil a split in two)
and the `Effect` value the simulator keeps on a trace."""

import dataclasses
import json

import pytest

from toolphys.assets.task import load_task
from toolphys.errors import ConfigError, SimulationError
from toolphys.sim.effect import Effect, EffectRule, classify, effect_rule

CUT = EffectRule("cut", min_fragment=0.02, min_piece=0.1, min_two_largest=0.9)


def test_a_clean_split_with_crumbs_under_the_edge_is_a_cut():
    crumbs = [0.01] * 12  # 12 % of the carrot crushed into 1 % crumbs
    assert classify([0.48, 0.40, *crumbs], CUT) == "cut"
    # the previous rule (crumbs counted) called this uncut: the two largest hold 88 % < 90 %
    assert 0.48 + 0.40 < CUT.min_two_largest


def test_three_pieces_are_not_a_cut_in_two():
    assert classify([0.40, 0.30, 0.30], CUT) == "uncut"
    assert classify([0.60, 0.35, 0.05], CUT) == "cut"  # a 5 % piece is not a crumb but the two hold 95 %


def test_one_piece_a_chipped_tip_or_all_crumbs_is_uncut():
    assert classify([1.0], CUT) == "uncut"
    assert classify([0.93, 0.06, 0.01], CUT) == "uncut"  # the second piece is below min_piece
    assert classify([0.97, *[0.01] * 3], CUT) == "uncut"  # one piece and crumbs
    assert classify([0.019] * 50 + [0.05], CUT) == "uncut"  # everything crumbled but one 5 % lump


def test_the_order_of_the_fractions_does_not_matter():
    assert classify([0.01, 0.40, 0.01, 0.58], CUT) == classify([0.58, 0.40, 0.01, 0.01], CUT) == "cut"


def test_the_crack_rule_ignores_the_cut_rule_fields():
    crack = EffectRule("crack")
    for changed in (EffectRule("crack", min_two_largest=0.5), EffectRule("crack", min_piece=0.5)):
        for fractions, broken in (([1.0], 0.0), ([0.97, 0.03], 0.03), ([0.6, 0.3, 0.1], 0.05), ([0.3] * 3 + [0.1], 0.2)):
            assert classify(fractions, changed, broken) == classify(fractions, crack, broken)


def test_the_carrot_task_uses_the_cut_rule_with_its_crumb_size():
    rule = effect_rule(load_task("carrot"))
    assert rule.kind == "cut" and rule.statuses == ("uncut", "cut")
    assert 0.0 < rule.min_fragment < rule.min_piece


def test_bad_cut_thresholds_are_refused():
    with pytest.raises(ConfigError, match=r"min_piece must lie in \(0, 1\]"):
        EffectRule("cut", min_piece=0.0)
    with pytest.raises(ConfigError, match="kind must be one of"):
        EffectRule("slice")


def test_an_effect_is_judged_once_and_holds_its_fragments_and_rule():
    rule = EffectRule(crack_onset=0.03)
    effect = Effect.judge([0.25, 0.75], rule, 0.05)
    assert effect.status == classify([0.75, 0.25], rule, 0.05) == "cracked"
    assert effect.fractions == (0.75, 0.25) and (effect.pieces, effect.largest_fragment) == (2, 0.75)
    assert effect.broken_fraction == 0.05 and effect.rule is rule
    assert Effect.judge([1.0], rule, 0.05).status == "cracked"  # one piece, cracked through
    with pytest.raises(dataclasses.FrozenInstanceError):
        effect.status = "smashed"


def test_an_effect_round_trips_through_json():
    effect = Effect.judge([0.55, 0.40, 0.05], CUT, 0.3)
    data = json.loads(json.dumps(effect.to_dict()))
    assert data == {"pieces": 3, "fractions": [0.55, 0.40, 0.05], "broken_fraction": 0.3, "status": "cut",
                    "rule": dataclasses.asdict(CUT)}
    assert Effect.from_dict(data) == effect


def test_older_effect_dicts_load_with_their_recorded_status():
    # as toolphys.simulate first wrote it: no broken_fraction, a rule without the later thresholds
    rule = {"kind": "crack", "max_pieces": 4, "min_largest": 0.4, "min_two_largest": 0.9, "min_piece": 0.1}
    effect = Effect.from_dict({"pieces": 2, "fractions": [0.9, 0.1], "status": "smashed", "rule": rule})
    assert effect.status == "smashed"  # read as recorded, not judged again by today's rule
    assert effect.broken_fraction == 0.0 and effect.rule == EffectRule(**rule)


@pytest.mark.parametrize(("data", "message"), [
    ({"fractions": [1.0], "status": "cracked"}, r"missing field\(s\) \['rule'\]"),
    ({"fractions": [1.0], "status": "cut", "rule": {}}, "status 'cut' is not one of the crack rule's"),
    ({"fractions": [0.5, 0.2], "status": "cracked", "rule": {}}, "must be non-negative and sum to 1"),
    ({"fractions": [1.0], "broken_fraction": 1.5, "status": "smashed", "rule": {}}, r"must lie in \[0, 1\]"),
    ({"pieces": 2, "fractions": [1.0], "status": "uncracked", "rule": {}}, "pieces 2 but 1 fragment"),
])
def test_malformed_effects_are_refused(data, message):
    with pytest.raises(SimulationError, match=message):
        Effect.from_dict(data)
