"""Segmentation: events and key timestamps of scripted grasp/pull/twist/release recordings, gaps and flicker."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.sim.tactile import GelPadConfig, status_changes
from lemmo.tactile.errors import TactileError
from lemmo.tactile.patterns import PATTERNS, Pattern, PatternStream
from lemmo.tactile.pipeline import sensor_patterns
from lemmo.tactile.segment import (
    MAX_GRID_POINTS,
    EventStatus,
    ObjectStatus,
    Segmentation,
    SegmentParams,
    score_events,
    segment,
)


def _patterns(recordings) -> dict[str, PatternStream]:
    return {name: sensor_patterns(r.t_s, r.frames, r.reference) for name, r in recordings.items()}


def _detected(seg: Segmentation) -> list[tuple[float, str]]:
    return [(e.t_s, e.status.value) for e in seg.events]


@pytest.mark.parametrize("pair", ["cable_pair", "cap_pair"])
def test_scripted_tasks_give_every_event_within_the_tolerance(pair, request):
    recordings = request.getfixturevalue(pair)
    seg = segment(_patterns(recordings))
    truth = status_changes(next(iter(recordings.values())).script)
    assert score_events(_detected(seg), truth, tolerance_s=0.3) == (1.0, 1.0)
    assert all(sorted(e.fingers) == ["left", "right"] and e.confidence > 0.6 for e in seg.events)
    assert seg.key_timestamps_s == sorted({e.t_s for e in seg.events})
    statuses = [i.status for i in seg.timeline]
    assert statuses[0] is ObjectStatus.NO_CONTACT and statuses[-1] is ObjectStatus.NO_CONTACT
    assert ObjectStatus.GAP not in statuses


@pytest.mark.parametrize("kind", ["pull", "twist"])
def test_harsher_imaging_and_lighter_loads_still_segment(kind, recorder):
    """More noise and blur, faster illumination drift, a lighter grip and a smaller pull or twist than the defaults."""
    harsh = GelPadConfig(noise_std_gray=4.0, blur_sigma_px=1.3, illumination_drift=0.15, illumination_period_s=4.0)
    recordings = recorder(kind, "follower", 50, harsh, grip_n=8.0, load=0.6)
    seg = segment(_patterns(recordings))
    truth = status_changes(recordings["follower/left"].script)
    assert score_events(_detected(seg), truth) == (1.0, 1.0)


def test_two_robots_are_segmented_separately(cable_pair, cap_pair):
    streams = {**_patterns(cable_pair)}
    streams.update({name.replace("leader", "follower"): s for name, s in _patterns(cap_pair).items()})
    seg = segment(streams)
    assert {e.robot for e in seg.events} == {"leader", "follower"}
    assert EventStatus.UNDER_TORQUE in [e.status for e in seg.events if e.robot == "follower"]
    assert EventStatus.UNDER_TORQUE not in [e.status for e in seg.events if e.robot == "leader"]
    assert [e.t_s for e in seg.events] == sorted(e.t_s for e in seg.events)


def test_a_finger_that_stops_leaves_the_other_to_carry_on(cable_pair):
    streams = _patterns(cable_pair)
    right = streams["leader/right"]
    cut = len(right) // 3
    streams["leader/right"] = PatternStream(right.t_s[:cut], right.probabilities[:cut])
    seg = segment(streams)
    truth = status_changes(cable_pair["leader/left"].script)
    assert score_events(_detected(seg), truth) == (1.0, 1.0)
    assert ObjectStatus.GAP not in [i.status for i in seg.timeline]
    late = [e for e in seg.events if e.t_s > right.t_s[cut]]
    assert late and all(e.fingers == ["left"] for e in late)


def _blank_out(recordings, name: str, start_s: float, end_s: float):
    rec = recordings[name]
    frames = rec.frames.copy()
    frames[(rec.t_s >= start_s) & (rec.t_s < end_s)] = 0
    return {**recordings, name: rec._replace(frames=frames)}


def test_a_few_blank_frames_change_nothing(cable_pair):
    baseline = segment(_patterns(cable_pair))
    glitched = _blank_out(cable_pair, "leader/left", 1.0, 1.1)
    glitched = _blank_out(glitched, "leader/right", 1.0, 1.1)
    seg = segment(_patterns(glitched))
    assert [e.status for e in seg.events] == [e.status for e in baseline.events]
    assert ObjectStatus.GAP not in [i.status for i in seg.timeline]


def test_both_fingers_dark_is_a_gap_and_a_change_across_it_is_marked(cable_pair):
    # Both sensors go dark from the middle of the pull's hold to the middle of the hold after the ease.
    dark = _blank_out(_blank_out(cable_pair, "leader/left", 2.2, 3.4), "leader/right", 2.2, 3.4)
    seg = segment(_patterns(dark))
    gaps = [i for i in seg.timeline if i.status is ObjectStatus.GAP]
    assert len(gaps) == 1 and gaps[0].start_s == pytest.approx(2.2, abs=0.05)
    after = [e for e in seg.events if e.after_gap]
    assert len(after) == 1 and after[0].status is EventStatus.GRASPED
    assert after[0].t_s == pytest.approx(3.4, abs=0.05)
    assert not [e for e in seg.events if 2.2 < e.t_s < 3.38]  # nothing is invented inside the gap


def _stream(labels: list[Pattern | None]) -> PatternStream:
    probs = np.full((len(labels), len(PATTERNS)), np.nan)
    for k, p in enumerate(labels):
        if p is not None:
            probs[k] = 0.0
            probs[k, PATTERNS.index(p)] = 1.0
    return PatternStream(np.arange(len(labels)) / 30.0, probs)


def test_flicker_shorter_than_the_minimum_run_is_no_event():
    labels = [Pattern.NO_CONTACT] * 20 + [Pattern.SOURCING] * 30 + [Pattern.UNIFORM_FLOW] * 2 + [Pattern.SOURCING] * 30
    seg = segment({"r/a": _stream(labels)}, params=SegmentParams(min_run_s=0.15))
    assert [(round(e.t_s, 3), e.status) for e in seg.events] == [(round(20 / 30, 3), EventStatus.GRASPED)]


def test_contact_on_one_finger_is_contact():
    seg = segment(
        {
            "r/a": _stream([Pattern.NO_CONTACT] * 60),
            "r/b": _stream([Pattern.NO_CONTACT] * 20 + [Pattern.SOURCING] * 40),
        }
    )
    assert [e.status for e in seg.events] == [EventStatus.GRASPED]
    assert seg.events[0].fingers == ["b"]


def test_a_recording_that_starts_in_a_gap_reports_no_invented_change():
    seg = segment(
        {"r/a": _stream([None] * 30 + [Pattern.SOURCING] * 30 + [Pattern.SINKING] * 10 + [Pattern.NO_CONTACT] * 20)}
    )
    assert [e.status for e in seg.events] == [EventStatus.RELEASED, EventStatus.CONTACT_ENDED]
    assert seg.timeline[0].status is ObjectStatus.GAP


def test_the_segmentation_is_plain_json(cable_pair):
    seg = segment(_patterns(cable_pair))
    again = Segmentation.model_validate_json(seg.model_dump_json())
    assert again == seg


def test_bad_stream_names_and_empty_input_are_errors():
    with pytest.raises(TactileError, match="expected a name '<robot>/<finger>'"):
        segment({"leader": _stream([Pattern.SOURCING] * 5)})
    with pytest.raises(TactileError, match="none given"):
        segment({})
    with pytest.raises(TactileError, match="every tactile stream is empty"):
        segment({"r/a": _stream([])})


def test_event_scoring_counts_each_true_event_once():
    truth = [(1.0, "grasped"), (2.0, "released")]
    assert score_events([(1.1, "grasped"), (1.2, "grasped"), (2.5, "released")], truth, 0.3) == (1 / 3, 1 / 2)
    assert score_events([], truth) == (1.0, 0.0)


def test_a_load_shorter_than_a_change_window_is_no_event_and_one_inside_another_load_joins_it():
    """A contact that jolts or settles turns the field for one change window (0.3 s): a 0.25 s twist in a grasp is
    no event, a 0.4 s one is; a 0.25 s twist inside a pull is part of the pull, and one just before a pull leaves
    the pull starting where it starts."""

    def events(labels: list[Pattern]) -> list[EventStatus]:
        return [
            e.status
            for e in segment({"r/a": _stream([Pattern.NO_CONTACT] * 20 + labels + [Pattern.SOURCING] * 30)}).events
        ]

    grasp = [Pattern.SOURCING] * 30
    assert events(grasp + [Pattern.TWISTED_FLOW] * 8) == [EventStatus.GRASPED]
    assert events(grasp + [Pattern.TWISTED_FLOW] * 12) == [
        EventStatus.GRASPED,
        EventStatus.UNDER_TORQUE,
        EventStatus.GRASPED,
    ]
    pull = [Pattern.UNIFORM_FLOW] * 20
    assert events(grasp + pull + [Pattern.TWISTED_FLOW] * 8 + pull) == [
        EventStatus.GRASPED,
        EventStatus.UNDER_LINEAR_FORCE,
        EventStatus.GRASPED,
    ]
    seg = segment({"r/a": _stream([Pattern.NO_CONTACT] * 20 + grasp + [Pattern.TWISTED_FLOW] * 8 + pull + grasp)})
    assert [(round(e.t_s, 3), e.status) for e in seg.events][1] == (round(58 / 30, 3), EventStatus.UNDER_LINEAR_FORCE)


def test_a_grid_larger_than_the_limit_is_refused_before_it_is_allocated():
    fast = _stream([Pattern.NO_CONTACT] * 10)
    fast = PatternStream(np.arange(10) * 1e-6, fast.probabilities)  # 1 MHz frames ...
    slow = _stream([Pattern.NO_CONTACT] * 2)
    slow = PatternStream(np.array([0.0, 3000.0]), slow.probabilities)  # ... and a stream lasting 50 minutes
    with pytest.raises(TactileError, match=f"segmentation resamples onto at most {MAX_GRID_POINTS}"):
        segment({"r/a": fast, "r/b": slow})
