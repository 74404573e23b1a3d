"""Scores against the tactile truth: the one-to-one event matcher and the clip confusion matrix."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.eval.tactile_scores import Confusion, match_events
from lemmo.tactile.patterns import PATTERNS, Pattern, PatternStream


def test_matcher_counts_true_and_false_positives_and_misses_within_the_window():
    truth = [
        (1.0, "leader", "grasped"),
        (3.0, "leader", "released"),
        (5.0, "follower", "grasped"),
        (7.0, "leader", "grasped"),
    ]
    detected = [
        (1.29, "leader", "grasped"),  # inside +-0.3 s: TP
        (1.1, "leader", "grasped"),  # a second detection of the same event: FP (one-to-one)
        (3.31, "leader", "released"),  # just outside: FP, and the release is missed
        (5.0, "leader", "grasped"),  # right time, wrong robot: FP, and the follower's grasp is missed
        (7.0, "leader", "released"),  # right time, wrong status: FP, and the grasp at 7 s is missed
    ]
    m = match_events(truth, detected, 0.3)
    assert m.pairs == [(0, 1)]  # the earliest detection in the window is taken
    assert sorted(m.missed) == [1, 2, 3] and sorted(m.spurious) == [0, 2, 3, 4]
    score = m.score()
    assert (score.tp, score.fp, score.fn) == (1, 4, 3)
    assert score.precision == pytest.approx(0.2) and score.recall == pytest.approx(0.25)
    assert score.f1 == pytest.approx(2 * 0.2 * 0.25 / 0.45)


def test_matcher_finds_the_most_pairs_when_windows_overlap():
    truth = [(1.0, "r", "grasped"), (1.4, "r", "grasped")]
    detected = [(1.2, "r", "grasped"), (1.65, "r", "grasped")]
    assert match_events(truth, detected, 0.3).pairs == [(0, 0), (1, 1)]
    assert match_events(truth, [], 0.3).score().recall == 0.0
    assert match_events([], [], 0.3).score().f1 == 1.0


def test_confusion_counts_true_rows_predicted_columns_and_gaps_apart():
    probs = np.zeros((3, len(PATTERNS)))
    probs[0, PATTERNS.index(Pattern.SOURCING)] = 1.0
    probs[1, PATTERNS.index(Pattern.TWISTED_FLOW)] = 1.0
    probs[2] = np.nan
    confusion = Confusion()
    confusion.add([Pattern.SOURCING, Pattern.SOURCING, Pattern.SINKING], PatternStream(np.arange(3.0), probs))
    src, tw = PATTERNS.index(Pattern.SOURCING), PATTERNS.index(Pattern.TWISTED_FLOW)
    assert confusion.counts[src][src] == 1 and confusion.counts[src][tw] == 1 and confusion.unclassified == 1
    assert confusion.accuracy == 0.5
