"""`export_lerobot`: the LeRobotDataset v3.0 layout as lerobot documents it, every stream sampled on the data set's
clock, events as per-frame annotations, and nothing under the folder's name unless the export completed."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from lemmo.demonstration import WrenchStream, save
from lemmo.interop.lerobot import LeRobotError, export_lerobot
from lemmo.tactile.segment import EventStatus, ObjectStatus, Segmentation, StatusInterval, TactileEvent
from support.lerobot_demo import FPS, FRAMES, tiny_demonstration


def test_the_folder_has_the_v3_layout(tiny):
    _, _, root = tiny
    info = json.loads((root / "meta/info.json").read_text())
    assert info["codebase_version"] == "v3.0" and info["fps"] == FPS and info["total_frames"] == FRAMES
    assert info["data_path"] == "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
    assert info["video_path"] == "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
    features = info["features"]
    assert features["observation.wrench.leader"] == {
        "dtype": "float32",
        "shape": [6],
        "names": ["force_x_n", "force_y_n", "force_z_n", "torque_x_nm", "torque_y_nm", "torque_z_nm"],
    }
    for key in ("observation.images.top", "observation.images.tactile_leader_left"):
        assert features[key]["dtype"] == "video" and features[key]["shape"] == [32, 48, 3]
        assert features[key]["info"]["video.codec"] == "h264" and features[key]["info"]["video.fps"] == FPS
        assert (root / f"videos/{key}/chunk-000/file-000.mp4").stat().st_size > 0
    data = pq.read_table(root / "data/chunk-000/file-000.parquet")
    assert data.num_rows == FRAMES
    assert {"timestamp", "frame_index", "episode_index", "index", "task_index"} <= set(data.column_names)
    assert not any(k.startswith("observation.images") for k in data.column_names)  # videos are not columns
    np.testing.assert_allclose(data["timestamp"].to_numpy(), np.arange(FRAMES) / FPS, atol=1e-6)
    (episode,) = pq.read_table(root / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    assert (episode["dataset_from_index"], episode["dataset_to_index"], episode["length"]) == (0, FRAMES, FRAMES)
    assert episode["tasks"] == ["mount the cable"]
    assert episode["videos/observation.images.top/to_timestamp"] == pytest.approx(FRAMES / FPS)
    tasks = pq.read_table(root / "meta/tasks.parquet")
    assert tasks.to_pylist() == [{"task_index": 0, "task": "mount the cable"}]
    assert json.loads(tasks.schema.metadata[b"pandas"])["index_columns"] == ["task"]  # pandas reads it as the index
    stats = json.loads((root / "meta/stats.json").read_text())
    assert len(stats["observation.wrench.leader"]["mean"]) == 6
    assert np.asarray(stats["observation.images.top"]["mean"]).shape == (3, 1, 1)


def test_a_faster_stream_is_sampled_at_the_last_sample_before_each_frame(tmp_path):
    demo = tiny_demonstration()
    t_s = 3.25 + np.arange(FRAMES * 5) / (FPS * 5) + 0.001
    wrench = np.arange(len(t_s) * 6, dtype=float).reshape(-1, 6)
    demo.streams.wrench["leader"] = WrenchStream("leader", t_s, wrench=wrench)
    export_lerobot(save(demo, tmp_path / "d.h5"), tmp_path / "ds", fps=FPS)
    data = pq.read_table(tmp_path / "ds/data/chunk-000/file-000.parquet")
    got = np.stack(data["observation.wrench.leader"].to_numpy(zero_copy_only=False))
    frame_t = 3.25 + np.arange(data.num_rows) / FPS
    expected = wrench[np.maximum(0, np.searchsorted(t_s, frame_t, side="right") - 1)]
    np.testing.assert_allclose(got, expected.astype(np.float32))


def test_events_become_per_frame_annotations(tmp_path):
    path = save(tiny_demonstration(), tmp_path / "d.h5")
    seg = Segmentation(
        classifier="analytic",
        sensors=["leader/left"],
        key_timestamps_s=[3.5],
        events=[TactileEvent(t_s=3.5, robot="leader", status=EventStatus.GRASPED, fingers=["left"], confidence=0.9)],
        timeline=[StatusInterval(robot="leader", status=ObjectStatus.GRASPED, start_s=3.5, end_s=4.0)],
    )
    export_lerobot(path, tmp_path / "ds", segmentation=seg)
    data = pq.read_table(tmp_path / "ds/data/chunk-000/file-000.parquet")
    events = data["annotation.leader.event"].to_pylist()
    assert events[5] == "grasped" and events.count("") == FRAMES - 1  # 3.5 s is frame 5 at 20 fps from 3.25 s
    status = data["annotation.leader.status"].to_pylist()
    assert status[5:15] == ["grasped"] * 10 and set(status[:5] + status[15:]) == {""}
    info = json.loads((tmp_path / "ds/meta/info.json").read_text())
    assert info["features"]["annotation.leader.event"]["dtype"] == "string"


def test_an_export_that_fails_leaves_no_folder(tmp_path):
    demo = tiny_demonstration()
    demo.cameras["top"].frames = demo.cameras["top"].frames[:, :31]  # odd height: no 4:2:0 video
    path = save(demo, tmp_path / "d.h5")
    with pytest.raises(LeRobotError, match=r"31 px; yuv420p video needs even sides"):
        export_lerobot(path, tmp_path / "ds")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.h5"]


def test_an_existing_folder_is_not_overwritten(tiny):
    _, path, root = tiny
    with pytest.raises(LeRobotError, match=r"dataset: already exists"):
        export_lerobot(path, root)
