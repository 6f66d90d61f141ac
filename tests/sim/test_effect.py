"""The cut rule (toolphys.sim.effect): crumbs crushed under the edge do not spoil a split in two."""

import pytest

from toolphys.assets.task import load_task
from toolphys.errors import ConfigError
from toolphys.sim.effect import EffectRule, classify, effect_rule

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
