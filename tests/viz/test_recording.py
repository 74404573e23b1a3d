"""`lemmo view --save`: the .rrd file holds every stream, the marker arrows and the tactile events."""

from __future__ import annotations

import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.demonstration import TactileStream, save
from lemmo.sim.tactile import LoadPhase, LoadScript, PadLoad, TactileImageSynth
from lemmo.tactile.pipeline import segment_file
from lemmo.viz import view_demonstration

GRASP = LoadScript(
    (
        LoadPhase(0.4, PadLoad(), "rest"),
        LoadPhase(0.2, PadLoad(15.0), "grasp"),
        LoadPhase(0.8, PadLoad(15.0), "hold"),
        LoadPhase(0.2, PadLoad(), "release"),
        LoadPhase(0.4, PadLoad(), "rest"),
    )
)


def _contents(path) -> dict[str, set[str]]:
    """Entity path -> component columns ('Image:buffer', 'Scalars:scalars', ...) in an .rrd file."""
    out: dict[str, set[str]] = {}
    for chunk in RrdReader(path).stream():
        columns = {c for c in chunk.to_record_batch().schema.names if ":" in c}
        out.setdefault(chunk.entity_path.lstrip("/"), set()).update(columns)
    return out


@pytest.fixture
def grasp_file(tmp_path, make_demonstration):
    """A demonstration whose leader fingers grasp and release once (synthesised marker images on both pads)."""
    demo = make_demonstration(seconds=2.0)
    for finger, seed in (("left", 0), ("right", 1)):
        synth = TactileImageSynth(seed=seed)
        t_s, frames = GRASP.render(synth, fps=30.0)
        demo.add(TactileStream(f"leader/{finger}", t_s + 0.001, frames=frames, reference=synth.reference_image()))
    demo.meta.rates_hz["tactile/leader/right"] = 30
    return save(demo, tmp_path / "grasp.h5")


def test_saved_recording_holds_every_stream_and_marker_arrows(tmp_path, grasp_file):
    logged = view_demonstration(grasp_file, save=tmp_path / "demo.rrd")
    contents = _contents(tmp_path / "demo.rrd")
    assert "Image:buffer" in contents["camera/top"]
    assert "Image:buffer" in contents["tactile/leader/left"]
    assert {"Arrows2D:origins", "Arrows2D:vectors"} <= contents["tactile/leader/left/markers"]
    for entity in ("wrench/leader/force", "wrench/leader/torque", "gripper/leader/width", "gripper/leader/command"):
        assert "Scalars:scalars" in contents[entity], entity
    assert "Transform3D:translation" in contents["ee_pose/leader"]
    assert "Transform3D:translation" in contents["objects/cable"]
    assert logged.rows["wrench/leader/force"] == 2000 and logged.rows["tactile/leader/right/markers"] == 60
    assert not any(e.startswith("events") for e in contents)


def test_events_add_the_grasp_and_release_and_their_key_timestamps(tmp_path, grasp_file):
    logged = view_demonstration(grasp_file, save=tmp_path / "demo.rrd", events=True, markers=False)
    contents = _contents(tmp_path / "demo.rrd")
    assert "TextLog:text" in contents["events/leader"] and "TextLog:text" in contents["events/key_timestamps"]
    segmentation = segment_file(grasp_file)
    assert segmentation.events, "the scripted grasp should give events"
    assert logged.rows["events/leader"] == len(segmentation.events)
    assert logged.rows["events/key_timestamps"] == len(segmentation.key_timestamps_s)
    assert "tactile/leader/left/markers" not in contents


def test_view_command_writes_the_rrd_file(tmp_path, grasp_file):
    result = CliRunner().invoke(app, ["view", str(grasp_file), "--no-markers", "--save", str(tmp_path / "v.rrd")])
    assert result.exit_code == 0, result.output
    assert "wrote" in result.output and "camera/top" in _contents(tmp_path / "v.rrd")


def test_a_view_that_fails_midway_leaves_an_existing_rrd_untouched(tmp_path, make_demonstration, monkeypatch):
    demo_file = save(make_demonstration(seconds=0.5), tmp_path / "demo.h5")
    target = tmp_path / "demo.rrd"
    view_demonstration(demo_file, save=target, markers=False)
    before = target.read_bytes()

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("lemmo.viz.recording.log_demonstration", fail)
    with pytest.raises(OSError, match="No space left"):
        view_demonstration(demo_file, save=target, markers=False)
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demo.h5", "demo.rrd"]


def test_streams_stored_as_h264_are_saved_as_their_video_not_as_frames(tmp_path, make_demonstration):
    """The .rrd holds each stored H.264 stream once, as a video asset with a frame reference per timestamp."""
    demo_file = save(make_demonstration(seconds=4.0), tmp_path / "demo.h5", images="video")
    logged = view_demonstration(demo_file, save=tmp_path / "demo.rrd", markers=False)
    contents = _contents(tmp_path / "demo.rrd")
    for entity, frames in (("camera/top", 40), ("tactile/leader/left", 120)):
        assert {"AssetVideo:blob", "VideoFrameReference:timestamp"} <= contents[entity], entity
        assert logged.rows[entity] == frames
    assert not any("Image:buffer" in columns for columns in contents.values())
    assert (tmp_path / "demo.rrd").stat().st_size < demo_file.stat().st_size
