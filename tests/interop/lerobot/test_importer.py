"""`import_lerobot`: an exported episode comes back as the demonstration it was (values to float32, images to the
lossy video's precision, meta and tactile references exactly); a folder lemmo cannot read is named."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.demonstration import load
from lemmo.interop.lerobot import LeRobotError, import_lerobot

runner = CliRunner()


def test_an_exported_demonstration_round_trips(tiny, tmp_path):
    demo, _, root = tiny
    import_lerobot(root, None, tmp_path / "back.h5", images="lossless")  # the mapping the export wrote
    with load(tmp_path / "back.h5") as back:
        assert {s.path for s in back.streams.all()} == {s.path for s in demo.streams.all()}
        for stream in demo.streams.all():
            again = back.streams.get(stream.path)
            np.testing.assert_allclose(again.t_s, stream.t_s, atol=1e-5)
            for key, value in stream.arrays().items():
                got = np.asarray(getattr(again, key)[:])
                if key == "frames":
                    assert got.shape == value.shape
                    assert np.abs(got.astype(int) - value).mean() < 3.0
                else:
                    np.testing.assert_allclose(got, value, rtol=1e-6, atol=1e-6)
        np.testing.assert_array_equal(back.tactile["leader/left"].reference, demo.tactile["leader/left"].reference)
        assert back.wrench["leader"].frame == "leader_wrist"
        assert back.meta.cameras == demo.meta.cameras and back.meta.task_description == "mount the cable"


def test_a_mapping_picks_named_values_of_a_foreign_feature(tiny, tmp_path):
    _, _, root = tiny
    mapping = tmp_path / "map.yaml"
    mapping.write_text(
        "task: cable\nstreams:\n"
        "  gripper/leader: {feature: observation.ee_pose.leader, names: [x_m, x_m]}\n"
        "  tactile/leader/left: {feature: observation.images.tactile_leader_left, channels: 1}\n"
    )
    import_lerobot(root, mapping, tmp_path / "back.h5", images="raw")
    with load(tmp_path / "back.h5") as back:
        assert back.meta.rates_hz == {"gripper/leader": 20.0, "tactile/leader/left": 20.0}
        np.testing.assert_array_equal(back.gripper["leader"].width_m, back.gripper["leader"].command_width_m)
        assert back.tactile["leader/left"].frames.shape[1:] == (32, 48)


def _copy(root, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(root, copy)
    return copy


def test_a_folder_without_info_or_with_another_version_is_named(tiny, tmp_path):
    _, _, root = tiny
    copy = _copy(root, tmp_path)
    info = json.loads((copy / "meta/info.json").read_text())
    (copy / "meta/info.json").write_text(json.dumps(info | {"codebase_version": "v2.1"}))
    with pytest.raises(
        LeRobotError, match=r"copy/meta/info.json: codebase_version: unknown version 'v2.1'; this lemmo reads 'v3.0'"
    ):
        import_lerobot(copy, None, tmp_path / "x.h5")
    (copy / "meta/info.json").unlink()
    with pytest.raises(
        LeRobotError, match=r"copy/meta/info.json: missing; expected the info record of a LeRobotDataset v3.0"
    ):
        import_lerobot(copy, None, tmp_path / "x.h5")
    assert not (tmp_path / "x.h5").exists()


def test_a_video_that_cannot_be_decoded_or_a_feature_that_is_not_there_is_named(tiny, tmp_path):
    _, _, root = tiny
    copy = _copy(root, tmp_path)
    video = copy / "videos/observation.images.top/chunk-000/file-000.mp4"
    video.write_bytes(b"\x00" * 64)
    with pytest.raises(LeRobotError, match=r"file-000.mp4: cannot be decoded"):
        import_lerobot(copy, None, tmp_path / "x.h5")
    mapping = tmp_path / "map.yaml"
    mapping.write_text("streams:\n  wrench/leader: {feature: observation.force}\n")
    with pytest.raises(
        LeRobotError, match=r"info.json: features: no feature 'observation.force' \(mapped to wrench/leader\)"
    ):
        import_lerobot(copy, mapping, tmp_path / "x.h5")
    assert [p.name for p in tmp_path.iterdir() if p.suffix == ".h5" or p.name.startswith(".x")] == []


def test_export_then_import_on_the_command_line(tiny, tmp_path):
    _, path, _ = tiny
    result = runner.invoke(app, ["export", "lerobot", str(path), "--out", str(tmp_path / "ds"), "--no-events"])
    assert result.exit_code == 0, result.output
    assert "1 episode, 30 frames at 20 fps; 2 videos" in result.output
    result = runner.invoke(app, ["import", "lerobot", str(tmp_path / "ds"), "--out", str(tmp_path / "back.h5")])
    assert result.exit_code == 0, result.output
    assert "episode 0, 30 frames" in result.output
