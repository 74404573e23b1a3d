"""From a demonstration (in memory or an HDF5 file) to its segmentation; missing references and bad streams."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.demonstration import CameraStream, Demonstration, DemonstrationMeta, TactileStream, WrenchStream, load, save
from lemmo.sim.tactile import status_changes
from lemmo.tactile.errors import TactileError
from lemmo.tactile.markers import marker_field
from lemmo.tactile.pipeline import (
    classifier_by_name,
    demonstration_patterns,
    segment_demonstration,
    segment_file,
    tracker_input,
)
from lemmo.tactile.registry import ClassifierError
from lemmo.tactile.segment import score_events


def tactile_demonstration(recordings, with_reference: bool = True) -> Demonstration:
    """The recordings as tactile streams, plus a small camera and a wrench stream per robot."""
    robots = sorted({name.split("/")[0] for name in recordings})
    demo = Demonstration(meta=DemonstrationMeta(task="cable", robots=robots, source="test"))
    span = max(float(r.t_s[-1]) for r in recordings.values())
    for name, rec in recordings.items():
        demo.add(TactileStream(name, rec.t_s, frames=rec.frames, reference=rec.reference if with_reference else None))
    t_cam = np.arange(0.0, span, 0.1)
    demo.add(CameraStream("top", t_cam, frames=np.full((len(t_cam), 24, 32, 3), 90, np.uint8)))
    t_ft = np.arange(0.0, span, 0.01)
    for robot in robots:
        demo.add(WrenchStream(robot, t_ft, wrench=np.random.default_rng(0).normal(0, 0.1, (len(t_ft), 6))))
    return demo


@pytest.fixture(scope="module")
def cable_file(cable_pair, tmp_path_factory):
    return save(tactile_demonstration(cable_pair), tmp_path_factory.mktemp("demo") / "cable.h5")


def test_a_demonstration_file_is_segmented_like_its_arrays(cable_pair, cable_file):
    seg = segment_file(cable_file)
    truth = status_changes(cable_pair["leader/left"].script)
    assert score_events([(e.t_s, e.status.value) for e in seg.events], truth) == (1.0, 1.0)
    assert seg.sensors == ["leader/left", "leader/right"] and seg.classifier == "analytic"
    assert segment_demonstration(tactile_demonstration(cable_pair)) == seg
    assert segment_file(cable_file, workers=2) == seg


def test_a_video_coded_file_is_tracked_on_its_luma_like_its_colour_frames(cable_pair, tmp_path):
    path = save(tactile_demonstration(cable_pair), tmp_path / "video.h5", images="video")
    with load(path) as demo:
        stream = demo.tactile["leader/left"]
        frames, reference = tracker_input(stream, stream.reference)
        assert frames.shape == stream.frames.shape[:3] and reference.shape == stream.reference.shape[:2]
        grey = marker_field(stream.t_s, frames, reference)
        colour = marker_field(stream.t_s, stream.frames, stream.reference)
    moved = np.linalg.norm(grey.displacement_px - colour.displacement_px, axis=-1)
    assert np.array_equal(grey.tracked, colour.tracked) and np.nanmax(moved) < 0.5  # px
    truth = status_changes(cable_pair["leader/left"].script)
    assert score_events([(e.t_s, e.status.value) for e in segment_file(path).events], truth) == (1.0, 1.0)


def test_raw_frames_are_tracked_as_stored(cable_file):
    with load(cable_file) as demo:
        stream = demo.tactile["leader/left"]
        frames, reference = tracker_input(stream, stream.reference)
        assert frames is stream.frames and reference is stream.reference


def test_a_missing_reference_is_an_error_unless_the_first_frame_may_stand_in(cable_pair):
    demo = tactile_demonstration(cable_pair, with_reference=False)
    with pytest.raises(TactileError, match=r"tactile/leader/left: reference: missing.*--first-frame-reference"):
        segment_demonstration(demo)
    seg = segment_demonstration(demo, first_frame_reference=True)  # the script starts without contact
    truth = status_changes(cable_pair["leader/left"].script)
    assert score_events([(e.t_s, e.status.value) for e in seg.events], truth) == (1.0, 1.0)


def test_wrong_image_size_names_the_stream(cable_pair):
    demo = tactile_demonstration(cable_pair)
    stream = demo.tactile["leader/right"]
    stream.reference = stream.reference[::2, ::2]
    with pytest.raises(TactileError, match=r"tactile/leader/right: frames: frame shape \(240, 320, 3\)"):
        demonstration_patterns(demo)


def test_a_demonstration_without_tactile_streams_is_refused():
    from lemmo.errors import LemmoError

    with pytest.raises(LemmoError, match="no tactile stream"):
        segment_demonstration(Demonstration(meta=DemonstrationMeta(task="cable")))


def test_an_unknown_classifier_is_refused():
    with pytest.raises(ClassifierError, match="'svm' is not registered; registered tactile classifiers: analytic, "):
        classifier_by_name("svm")


@pytest.mark.slow
def test_a_simulated_cable_demonstration_has_events_at_its_grasps_stretches_and_releases(tmp_path):
    """End to end on the simulator's recording (about 2 min): ground truth skills against tactile events.

    A skill the pads did not feel (a grasp whose fingers only chattered on the cable, for a fraction of a second,
    and the stretch and release that followed it) has no event in the pad-load truth either, and none is asked
    for; every skill the pads felt must have its event, and a skill they did not feel must not."""
    import os

    os.environ.setdefault("MUJOCO_GL", "egl")
    from lemmo.demonstration.ground_truth import read_ground_truth
    from lemmo.eval.tactile_truth import demonstration_truth
    from lemmo.scene import default_scene_path, load_scene
    from lemmo.tasks.cable.demonstrator import record_cable

    report = record_cable(load_scene(default_scene_path("cable")), tmp_path / "cable.h5", seed=0)
    seg = segment_file(report.path, workers=2)
    truth = read_ground_truth(report.path)
    felt, _ = demonstration_truth(truth.tactile_loads)
    expected = {"grasp": "grasped", "release": "released", "stretch": "under_linear_force"}
    checked = 0
    for skill in truth.segments:
        if skill.skill in expected:

            def within(events, skill=skill):
                return [
                    e
                    for e in events
                    if e.robot == skill.robot
                    and e.status.value == expected[skill.skill]
                    and skill.start_s - 0.3 <= e.t_s <= skill.end_s + 0.3
                ]

            where = f"'{expected[skill.skill]}' event for {skill.robot} {skill.skill} at {skill.start_s:.2f} s"
            if within(felt):
                assert within(seg.events), f"no {where}"
                checked += 1
            else:
                assert not within(seg.events), f"a {where}, which the pads did not feel"
    assert checked >= 5
