import pytest

from lemmo.errors import LemmoError
from lemmo.eval.metrics import GroupTrial, summarize, wilson


@pytest.mark.parametrize(
    "k, n, lo, hi",
    [  # Newcombe (1998), Statistics in Medicine 17, Table II, method 3
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0, 0.1611),
        (1, 29, 0.0061, 0.1718),
    ],
)
def test_wilson_interval_matches_published_values(k, n, lo, hi):
    got = wilson(k, n)
    assert got == pytest.approx((lo, hi), abs=5e-5)


def test_wilson_interval_is_symmetric_and_refuses_bad_counts():
    lo, hi = wilson(19, 20)
    assert (1 - hi, 1 - lo) == pytest.approx(wilson(1, 20))
    with pytest.raises(LemmoError, match="n:"):
        wilson(0, 0)
    with pytest.raises(LemmoError, match="successes"):
        wilson(3, 2)


def test_groups_aggregate_to_rates_and_the_overall_mean():
    trials = [
        GroupTrial(group="C", reasonable=True, executable=e, success=s)
        for e, s in [(True, False), (True, True), (False, False), (True, False)]
    ]
    s = summarize("C", trials)
    assert (s.n, s.reasonableness.rate, s.executability.rate, s.success.rate) == (4, 1.0, 0.75, 0.25)
    assert s.overall == pytest.approx((1.0 + 0.75 + 0.25) / 3)
    assert s.success.ci95 == pytest.approx(wilson(1, 4))
    assert trials[0].overall == pytest.approx(2 / 3)
    with pytest.raises(LemmoError, match="groups.A"):
        summarize("A", trials)
