"""import_bag: mapped topics become streams; wrong types, missing topics, bad encodings and disorder are named."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from lemmo.demonstration import load
from lemmo.demonstration.rosbag import (
    BagError,
    BagWarning,
    DisorderError,
    EncodingError,
    MessageTypeError,
    MissingTopicError,
    import_bag,
    mapping_from_dict,
)

POSE = np.array([0.5, -0.1, 0.3, 0.7071067811865476, 0.0, 0.7071067811865476, 0.0])


def _mapping(**streams):
    return mapping_from_dict({"task": "cable", **streams})


def test_ros1_bag_gives_rgb_frames_tf_poses_and_summed_finger_widths(tmp_path, ros1, write_ros1_bag):
    rgb = np.zeros((4, 6, 3), np.uint8)
    rgb[..., 0] = 200  # red
    bgr = rgb[..., ::-1].copy()
    messages = []
    for k, t in enumerate([1.0, 1.1, 1.2]):
        msg = ros1.image(t, "cam", bgr)
        msg.encoding = "bgr8"
        messages += [
            ("/cam", msg),
            ("/tactile", ros1.image(t, "pad", np.full((5, 5), 10 * k, np.uint8))),
            ("/tf", ros1.tf(t, "world", "panda_hand", POSE)),
            ("/tf", ros1.tf(t, "world", "other", POSE * 0)),
            (
                "/joints",
                ros1.joint_state(
                    t, ["panda_joint1", "panda_finger_joint1", "panda_finger_joint2"], [1.0, 0.01 * k, 0.01 * k]
                ),
            ),
        ]
    bag = write_ros1_bag(tmp_path / "demo.bag", messages)
    mapping = _mapping(
        camera={"top": {"topic": "/cam"}},
        tactile={"leader/left": {"topic": "/tactile", "reference_first_frame": True}},
        ee_pose={"leader": {"topic": "/tf", "parent": "world", "child": "panda_hand"}},
        gripper={"leader": {"topic": "/joints", "scale": 2.0}},
    )
    result = import_bag(bag, mapping, tmp_path / "out.h5")
    assert result.storage == "ros1"
    with load(tmp_path / "out.h5") as demo:
        np.testing.assert_array_equal(demo.cameras["top"].frames[1], rgb)
        assert demo.tactile["leader/left"].frames.shape == (3, 5, 5)
        np.testing.assert_array_equal(demo.tactile["leader/left"].reference, np.zeros((5, 5), np.uint8))
        np.testing.assert_allclose(demo.ee_pose["leader"].pose, np.tile(POSE, (3, 1)))
        assert demo.ee_pose["leader"].frame == "world"
        np.testing.assert_allclose(demo.gripper["leader"].width_m, [0.0, 0.04, 0.08])
        np.testing.assert_allclose(demo.gripper["leader"].command_width_m, [0.0, 0.04, 0.08])
        np.testing.assert_allclose(demo.cameras["top"].t_s, [1.0, 1.1, 1.2])
        assert demo.meta.robots == ["leader"] and demo.meta.source == "ros1 bag"
        assert demo.meta.rates_hz["camera/top"] == pytest.approx(10.0)


def test_command_width_is_held_from_the_latest_command_at_or_before_each_measurement(tmp_path, ros2, write_ros2_bag):
    messages = [("/cmd", ros2.joint_state(0.95, ["g"], [0.08]))]
    for k in range(6):
        t = 1.0 + 0.1 * k
        if k == 3:
            messages.append(("/cmd", ros2.joint_state(t, ["g"], [0.02])))  # same stamp as the measurement
        messages.append(("/joints", ros2.joint_state(t, ["g"], [0.05])))
    bag = write_ros2_bag(tmp_path / "bag", messages, storage="sqlite3")
    mapping = _mapping(
        gripper={"leader": {"topic": "/joints", "joints": ["g"], "command": {"topic": "/cmd", "joints": ["g"]}}}
    )
    result = import_bag(bag, mapping, tmp_path / "out.h5")
    assert result.storage == "ros2 sqlite3"
    with load(tmp_path / "out.h5") as demo:
        np.testing.assert_allclose(demo.gripper["leader"].command_width_m, [0.08, 0.08, 0.08, 0.02, 0.02, 0.02])


def test_camera_calibration_comes_from_camera_info_and_the_mapped_pose(tmp_path, ros2, write_ros2_bag):
    from lemmo.demonstration import CameraCalibration

    cal = CameraCalibration(
        width_px=6, height_px=4, fx_px=50, fy_px=51, cx_px=3, cy_px=2, table_from_camera=np.eye(4).tolist()
    )
    bag = write_ros2_bag(
        tmp_path / "bag",
        [("/cam", ros2.image(0.0, "c", np.zeros((4, 6, 3), np.uint8))), ("/info", ros2.camera_info(0.0, "c", cal))],
    )
    pose = (np.eye(4) * 2).tolist()
    mapping = _mapping(camera={"top": {"topic": "/cam", "info_topic": "/info", "table_from_camera": pose}})
    import_bag(bag, mapping, tmp_path / "out.h5")
    with load(tmp_path / "out.h5") as demo:
        assert demo.meta.cameras["top"] == cal.model_copy(update={"table_from_camera": pose})


def test_jpeg_compressed_camera_frames_decode_close_to_the_original(tmp_path, ros2, write_ros2_bag):
    yy, xx = np.mgrid[0:48, 0:64]
    image = np.stack([xx * 4, yy * 5, np.full_like(xx, 90)], -1).astype(np.uint8)
    bag = write_ros2_bag(tmp_path / "bag", [("/cam", ros2.compressed_image(0.5, "c", image, "jpeg"))])
    import_bag(bag, _mapping(camera={"top": {"topic": "/cam"}}), tmp_path / "out.h5")
    with load(tmp_path / "out.h5") as demo:
        assert np.abs(demo.cameras["top"].frames[0].astype(int) - image).mean() < 3


def test_bag_start_origin_counts_time_from_the_first_received_message(tmp_path, wrench_bag):
    bag = wrench_bag([0.0, 0.01, 0.02])  # received at 1, 2, 3 ms
    mapping = mapping_from_dict({"task": "t", "time_origin": "bag_start", "wrench": {"leader": {"topic": "/ft"}}})
    import_bag(bag, mapping, tmp_path / "out.h5")
    with load(tmp_path / "out.h5") as demo:
        np.testing.assert_allclose(demo.wrench["leader"].t_s, [-0.001, 0.009, 0.019])
        assert demo.wrench["leader"].frame == "ft_sensor"


def test_wrong_message_type_names_the_topic_and_both_types(tmp_path, ros2, write_ros2_bag):
    bag = write_ros2_bag(tmp_path / "bag", [("/ft", ros2.joint_state(0.0, ["a"], [0.0]))])
    with pytest.raises(
        MessageTypeError, match=r"/ft: .*expected geometry_msgs/WrenchStamped, got sensor_msgs/JointState"
    ):
        import_bag(bag, _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "out.h5")
    assert not (tmp_path / "out.h5").exists()


def test_missing_topic_is_named_with_what_the_bag_has(tmp_path, wrench_bag):
    bag = wrench_bag([0.0])
    with pytest.raises(MissingTopicError, match=r"/camera/image: mapped but not in the bag.*the bag has: /ft"):
        import_bag(
            bag,
            _mapping(wrench={"leader": {"topic": "/ft"}}, camera={"top": {"topic": "/camera/image"}}),
            tmp_path / "out.h5",
        )


def test_tf_topic_without_the_asked_transform_lists_the_transforms_seen(tmp_path, ros2, write_ros2_bag):
    bag = write_ros2_bag(tmp_path / "bag", [("/tf", ros2.tf(0.0, "world", "hand", POSE))])
    mapping = _mapping(ee_pose={"leader": {"topic": "/tf", "parent": "world", "child": "tool"}})
    with pytest.raises(MissingTopicError, match=r"/tf: no transform world->tool.*seen: world->hand"):
        import_bag(bag, mapping, tmp_path / "out.h5")


def test_out_of_order_stamps_raise_naming_the_topic(tmp_path, wrench_bag):
    bag = wrench_bag([0.0, 0.02, 0.01, 0.03])
    with pytest.raises(DisorderError, match=r"/ft: header stamps out of order for wrench/leader: message 2"):
        import_bag(bag, _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "out.h5")
    assert not (tmp_path / "out.h5").exists()


def test_out_of_order_stamps_are_dropped_with_a_warning_when_asked(tmp_path, wrench_bag):
    bag = wrench_bag([0.0, 0.02, 0.01, 0.02, 0.03])
    with pytest.warns(BagWarning, match=r"topic /ft: dropped 2 of 5 messages of wrench/leader"):
        result = import_bag(bag, _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "out.h5", on_disorder="drop")
    assert result.dropped == {"/ft": 2}
    with load(tmp_path / "out.h5") as demo:
        np.testing.assert_allclose(demo.wrench["leader"].t_s, [0.0, 0.02, 0.03])


def test_a_stream_policy_overrides_the_import_policy(tmp_path, wrench_bag):
    bag = wrench_bag([0.0, 0.02, 0.01])
    mapping = _mapping(wrench={"leader": {"topic": "/ft", "on_disorder": "error"}})
    with pytest.raises(DisorderError):
        import_bag(bag, mapping, tmp_path / "out.h5", on_disorder="drop")


def test_unmapped_topics_are_named_in_a_warning_unless_ignored(tmp_path, ros2, write_ros2_bag):
    bag = write_ros2_bag(
        tmp_path / "bag",
        [("/ft", ros2.wrench(0.0, "s", np.zeros(6))), ("/rosout_like", ros2.joint_state(0.0, ["a"], [0.0]))],
    )
    with pytest.warns(BagWarning, match=r"not in the mapping, skipped: /rosout_like \(sensor_msgs/JointState\)"):
        import_bag(bag, _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "a.h5")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        import_bag(
            bag, _mapping(wrench={"leader": {"topic": "/ft"}}, ignore_topics=["/rosout_like"]), tmp_path / "b.h5"
        )


def test_unsupported_image_encoding_names_topic_and_encoding(tmp_path, ros2, write_ros2_bag):
    msg = ros2.image(0.0, "c", np.zeros((2, 4), np.uint8))
    msg.encoding, msg.width, msg.step = "16UC1", 2, 4
    bag = write_ros2_bag(tmp_path / "bag", [("/depth", msg)])
    with pytest.raises(EncodingError, match=r"/depth: encoding '16UC1' not supported"):
        import_bag(bag, _mapping(camera={"top": {"topic": "/depth"}}), tmp_path / "out.h5")


def test_missing_finger_joint_names_the_topic_and_the_joints_present(tmp_path, ros2, write_ros2_bag):
    bag = write_ros2_bag(tmp_path / "bag", [("/joints", ros2.joint_state(0.0, ["j1"], [0.0]))])
    with pytest.raises(BagError, match=r"/joints: JointState has no joint \['panda_finger_joint1'"):
        import_bag(bag, _mapping(gripper={"leader": {"topic": "/joints"}}), tmp_path / "out.h5")


def test_a_path_that_is_no_bag_is_an_error(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagError, match="metadata.yaml"):
        import_bag(tmp_path / "empty", _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "out.h5")


def test_progress_reports_every_mapped_message(tmp_path, wrench_bag):
    bag = wrench_bag(np.arange(100) / 100)
    calls = []
    import_bag(
        bag, _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "out.h5", progress=lambda *a: calls.append(a)
    )
    assert calls[-1] == (100, 100) and len(calls) >= 2
