"""Change-point threshold placement on synthetic signals."""

import numpy as np
import pytest

from lemmo.reasoning import thresholds
from lemmo.reasoning.errors import ReasoningError

T = np.linspace(0.0, 1.0, 500)


def test_a_rise_is_placed_just_under_where_the_demonstrator_stopped():
    f = np.where(T < 0.4, 0.2, 0.2 + (T - 0.4) / 0.6 * 12.0)
    placed = thresholds.rise(T, f)
    assert 11.0 < placed.threshold < 12.2 and placed.level_before == pytest.approx(0.2, abs=0.5)


def test_a_peak_then_drop_is_placed_between_the_level_after_and_the_peak():
    f = np.interp(T, [0, 0.6, 0.65, 1.0], [0.0, 15.0, 2.0, 2.0])
    placed = thresholds.drop(T, f)
    assert placed.peak == pytest.approx(15.0, abs=0.6) and placed.level_after == pytest.approx(2.0, abs=0.3)
    assert placed.threshold == pytest.approx(2.0 + 0.25 * 13.0, abs=0.6)
    peak_n, fraction = thresholds.peak_drop(T, f)
    relative = (placed.peak - placed.level_after) / placed.peak  # 13/15 of the peak
    assert peak_n == pytest.approx(thresholds.PEAK_FRACTION * placed.peak)
    assert fraction == pytest.approx(min(thresholds.DROP_FRACTION_MARGIN * relative, thresholds.MAX_DROP_FRACTION))


def test_a_push_that_shows_no_drop_still_waits_for_a_clear_one():
    f = np.interp(T, [0, 0.9, 1.0], [0.0, 15.0, 14.6])  # the snap hidden under the tension ramp
    _, fraction = thresholds.peak_drop(T, f)
    assert fraction == thresholds.MIN_DROP_FRACTION


def test_too_short_a_signal_is_refused():
    with pytest.raises(ReasoningError, match="at least 4"):
        thresholds.rise(T[:3], T[:3])
