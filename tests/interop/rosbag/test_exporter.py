"""export_bag then import_bag is the identity on every stream (stamps within 1 ns; JPEG within its loss)."""

from __future__ import annotations

import numpy as np
import pytest
from rosbags.highlevel import AnyReader

from lemmo.demonstration import TactileStream, load, save
from lemmo.interop.rosbag import MAPPING_NAME, BagError, export_bag, import_bag

META_SKIPPED = {"created_utc", "source", "lemmo_version"}


@pytest.fixture
def simulated(tmp_path, make_demonstration):
    """A small simulated demonstration with every stream kind, plus a grey (2-D) tactile stream."""
    demo = make_demonstration(seconds=0.5)
    t = demo.tactile["leader/left"].t_s
    frames = np.random.default_rng(1).integers(0, 255, (len(t), 24, 32), dtype=np.uint8)
    demo.add(TactileStream("leader/right", t + 0.001, frames=frames, reference=np.full((24, 32), 90, np.uint8)))
    demo.meta.rates_hz["tactile/leader/right"] = 30
    demo.meta.sensors["tactile/leader/right"] = {"model": "gelsight mini"}
    return save(demo, tmp_path / "sim.h5")


def _assert_same_streams(a, b, image_atol=0):
    assert [s.path for s in a.streams.all()] == [s.path for s in b.streams.all()]
    for s in a.streams.all():
        r = b.streams.get(s.path)
        np.testing.assert_allclose(r.t_s, s.t_s, rtol=0, atol=1e-9, err_msg=s.path)
        assert r.attrs() == s.attrs(), s.path
        for key, value in s.arrays().items():
            got, want = np.asarray(r.arrays()[key]), np.asarray(value)
            if image_atol:
                assert got.shape == want.shape and np.abs(got.astype(int) - want).mean() <= image_atol, s.path
            else:
                np.testing.assert_array_equal(got, want, err_msg=f"{s.path}/{key}")
        if isinstance(s, TactileStream):
            np.testing.assert_array_equal(r.reference, s.reference)


@pytest.mark.parametrize(("storage", "images"), [("mcap", "raw"), ("sqlite3", "png")])
def test_export_then_import_gives_back_every_stream_and_the_meta_record(tmp_path, simulated, storage, images):
    exported = export_bag(simulated, tmp_path / "bag", storage=storage, images=images)
    result = import_bag(tmp_path / "bag", exported.mapping_path, tmp_path / "back.h5")
    assert result.storage == f"ros2 {storage}" and result.dropped == {}
    with load(simulated) as a, load(tmp_path / "back.h5") as b:
        _assert_same_streams(a, b)
        assert b.meta.model_dump(exclude=META_SKIPPED) == a.meta.model_dump(exclude=META_SKIPPED)


def test_jpeg_export_round_trips_within_the_compression_loss(tmp_path, make_demonstration):
    demo = make_demonstration(seconds=0.5)
    yy, xx = np.mgrid[0:24, 0:32]
    smooth = np.stack([xx * 7, yy * 9, xx + yy], -1).astype(np.uint8)  # JPEG keeps smooth images close
    cam = demo.cameras["top"]
    cam.frames = np.repeat(smooth[None], len(cam), axis=0)
    tac = demo.tactile["leader/left"]
    tac.frames = np.repeat(smooth[None], len(tac), axis=0)
    save(demo, tmp_path / "sim.h5")
    export_bag(tmp_path / "sim.h5", tmp_path / "bag", images="jpeg")
    import_bag(tmp_path / "bag", tmp_path / "bag" / MAPPING_NAME, tmp_path / "back.h5")
    with load(tmp_path / "sim.h5") as a, load(tmp_path / "back.h5") as b:
        _assert_same_streams(a, b, image_atol=4)


def test_the_bag_uses_the_ros_message_types_in_stamp_order(tmp_path, simulated):
    export_bag(simulated, tmp_path / "bag")
    with AnyReader([tmp_path / "bag"]) as reader:
        types = {topic: info.msgtype for topic, info in reader.topics.items()}
        stamps = [t for _, t, _ in reader.messages()]
    assert types == {
        "/camera/top/image": "sensor_msgs/msg/Image",
        "/camera/top/camera_info": "sensor_msgs/msg/CameraInfo",
        "/tactile/leader/left/image": "sensor_msgs/msg/Image",
        "/tactile/leader/left/reference": "sensor_msgs/msg/Image",
        "/tactile/leader/right/image": "sensor_msgs/msg/Image",
        "/tactile/leader/right/reference": "sensor_msgs/msg/Image",
        "/leader/wrench": "geometry_msgs/msg/WrenchStamped",
        "/leader/gripper/joint_states": "sensor_msgs/msg/JointState",
        "/leader/gripper/command": "sensor_msgs/msg/JointState",
        "/tf": "tf2_msgs/msg/TFMessage",
        "/objects/cable/pose": "geometry_msgs/msg/PoseStamped",
    }
    assert stamps == sorted(stamps)


def test_export_refuses_an_existing_folder_and_leaves_nothing_when_it_fails(tmp_path, simulated, make_demonstration):
    (tmp_path / "taken").mkdir()
    with pytest.raises(BagError, match="exists already"):
        export_bag(simulated, tmp_path / "taken")
    demo = make_demonstration(seconds=0.2)
    demo.wrench["leader"].t_s = demo.wrench["leader"].t_s - 1.0
    with pytest.raises(BagError, match=r"negative.*wrench/leader"):
        export_bag(demo, tmp_path / "bag")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sim.h5", "taken"]
