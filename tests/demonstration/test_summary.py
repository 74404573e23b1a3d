"""The summary `lemmo inspect` prints: every stream with its rate, span, shapes and size, as written."""

from __future__ import annotations

import pytest

from lemmo.demonstration.summary import summarize


def test_summary_reports_each_stream_as_written(demo_file):
    s = summarize(demo_file)
    by_path = {st.path: st for st in s.streams}
    assert set(by_path) == {
        "camera/top",
        "tactile/leader/left",
        "wrench/leader",
        "gripper/leader",
        "ee_pose/leader",
        "objects/cable",
    }
    assert by_path["wrench/leader"].samples == 2000
    assert by_path["wrench/leader"].rate_hz == pytest.approx(1000.0, rel=1e-6)
    assert by_path["camera/top"].rate_hz == pytest.approx(10.0, rel=1e-6)
    assert by_path["tactile/leader/left"].nominal_rate_hz == 30
    assert by_path["camera/top"].fields == {"frames": {"shape": [24, 32, 3], "dtype": "uint8"}}
    assert by_path["gripper/leader"].fields["width_m"]["shape"] == []
    assert all(st.stored_bytes > 0 for st in s.streams)
    assert s.task == "cable" and s.robots == ["leader", "follower"] and s.objects == ["cable", "clip1", "clip2"]
    assert s.duration_s == pytest.approx(1.999, abs=1e-6)
    assert not s.has_ground_truth
