"""import_bag: mapped topics become streams; wrong types, missing topics, bad encodings and disorder are named."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

from lemmo.demonstration import load
from lemmo.interop.rosbag import (
    BagError,
    BagWarning,
    DisorderError,
    EncodingError,
    MessageTypeError,
    MissingTopicError,
    import_bag,
    mapping_from_dict,
)

FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]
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


def test_an_mcap_schema_with_a_damaged_encoding_name_is_named(tmp_path, wrench_bag):
    bag = wrench_bag(np.arange(3) / 100)
    mcap = next(bag.glob("*.mcap"))
    data = mcap.read_bytes()
    assert b"ros2msg" in data
    mcap.write_bytes(data.replace(b"ros2msg", b"\x00os2msg"))
    with pytest.raises(BagError, match=re.escape(str(bag))):
        import_bag(bag, _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "out.h5")


def test_progress_reports_every_mapped_message(tmp_path, wrench_bag):
    bag = wrench_bag(np.arange(100) / 100)
    calls = []
    import_bag(
        bag, _mapping(wrench={"leader": {"topic": "/ft"}}), tmp_path / "out.h5", progress=lambda *a: calls.append(a)
    )
    assert calls[-1] == (100, 100) and len(calls) >= 2


# ------------------------------------------------------------------------------------- fields of any message type

QUAT_WXYZ = np.array([np.cos(np.pi / 8), 0.0, 0.0, np.sin(np.pi / 8)])  # 45 degrees about z
O_T_EE = np.array(  # the end effector at (0.4, -0.1, 0.3) m, turned 45 degrees about z, row by row
    [
        [np.cos(np.pi / 4), -np.sin(np.pi / 4), 0.0, 0.4],
        [np.sin(np.pi / 4), np.cos(np.pi / 4), 0.0, -0.1],
        [0.0, 0.0, 1.0, 0.3],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
COLUMN_MAJOR = O_T_EE.flatten(order="F")  # libfranka's O_T_EE: the matrix column by column
EE_POSE = np.concatenate([[0.4, -0.1, 0.3], QUAT_WXYZ])
STAMPS = [1.0, 1.001, 1.002]
FRANKA_ROS = {  # franka_ros's state topic, both streams read from fields of franka_msgs/FrankaState
    "wrench": {"leader": {"topic": "/franka_state_controller/franka_states", "field": "O_F_ext_hat_K"}},
    "ee_pose": {
        "leader": {"topic": "/franka_state_controller/franka_states", "field": "O_T_EE", "frame": "panda_link0"}
    },
}


def _franka_wrenches():
    return [np.array([1.0, -2.0, 3.0, 0.1, -0.2, 0.3]) * (k + 1) for k in range(len(STAMPS))]


def _franka_state_messages(franka, o_t_ee=COLUMN_MAJOR):
    topic = "/franka_state_controller/franka_states"
    return [(topic, franka.state(t, w, o_t_ee)) for t, w in zip(STAMPS, _franka_wrenches())]


def test_franka_state_arrays_in_a_ros1_bag_become_the_wrench_and_the_end_effector_pose(
    tmp_path, franka1, write_ros1_bag
):
    bag = write_ros1_bag(tmp_path / "franka.bag", _franka_state_messages(franka1))
    mapping = _mapping(
        wrench={"leader": {**FRANKA_ROS["wrench"]["leader"], "frame": "panda_link0"}}, ee_pose=FRANKA_ROS["ee_pose"]
    )
    import_bag(bag, mapping, tmp_path / "out.h5")  # FrankaState's definition comes from the bag itself
    with load(tmp_path / "out.h5") as demo:
        wrench, pose = demo.wrench["leader"], demo.ee_pose["leader"]
        np.testing.assert_allclose(wrench.wrench, _franka_wrenches())  # N then N*m, in the order recorded
        np.testing.assert_allclose(pose.pose, np.tile(EE_POSE, (3, 1)), atol=1e-12)  # metres, (w, x, y, z)
        np.testing.assert_allclose(wrench.t_s, STAMPS)
        np.testing.assert_allclose(pose.t_s, STAMPS)
        assert wrench.frame == pose.frame == "panda_link0"  # franka_ros leaves the header's frame_id empty


def test_a_ros2_bag_without_definitions_takes_custom_types_from_msg_dir(
    tmp_path, franka2, write_ros2_bag, without_definitions, franka_msg_dir
):
    bag = without_definitions(write_ros2_bag(tmp_path / "bag", _franka_state_messages(franka2), storage="sqlite3"))
    mapping = _mapping(**FRANKA_ROS)
    with pytest.raises(
        MessageTypeError,
        match=r"/franka_state_controller/franka_states: message type franka_msgs/FrankaState has no definition: "
        r"the bag carries none; give --msg-dir DIR holding franka_msgs/msg/FrankaState.msg",
    ):
        import_bag(bag, mapping, tmp_path / "out.h5")
    import_bag(bag, mapping, tmp_path / "out.h5", msg_dir=franka_msg_dir)
    with load(tmp_path / "out.h5") as demo:
        np.testing.assert_allclose(demo.wrench["leader"].wrench, _franka_wrenches())
        np.testing.assert_allclose(demo.ee_pose["leader"].pose[0], EE_POSE, atol=1e-12)


def test_a_nested_custom_type_missing_from_msg_dir_is_named(
    tmp_path, franka2, write_ros2_bag, without_definitions, franka_msg_dir
):
    bag = without_definitions(write_ros2_bag(tmp_path / "bag", _franka_state_messages(franka2), storage="sqlite3"))
    (franka_msg_dir / "franka_msgs" / "msg" / "Errors.msg").unlink()
    with pytest.raises(
        MessageTypeError,
        match=r"FrankaState uses franka_msgs/Errors, which has no definition: not in the bag nor in --msg-dir .*msgs; "
        r"add franka_msgs/msg/Errors.msg there",
    ):
        import_bag(bag, _mapping(**FRANKA_ROS), tmp_path / "out.h5", msg_dir=franka_msg_dir)
    assert not (tmp_path / "out.h5").exists()


def test_a_stamped_field_takes_its_own_header_stamp_and_frame(tmp_path, franka2, write_ros2_bag):
    topic = "/franka_robot_state_broadcaster/robot_state"
    messages = [
        (topic, franka2.robot_state(t, t - 0.0005, "fr3_link0", w, EE_POSE)) for t, w in zip(STAMPS, _franka_wrenches())
    ]
    bag = write_ros2_bag(tmp_path / "bag", messages)  # MCAP: the bag carries FrankaRobotState's definition
    mapping = _mapping(
        wrench={"leader": {"topic": topic, "field": "o_f_ext_hat_k"}},
        ee_pose={"leader": {"topic": topic, "field": "o_t_ee.pose"}},
    )
    import_bag(bag, mapping, tmp_path / "out.h5")
    with load(tmp_path / "out.h5") as demo:
        np.testing.assert_allclose(demo.wrench["leader"].wrench, _franka_wrenches())
        np.testing.assert_allclose(demo.wrench["leader"].t_s, np.array(STAMPS) - 0.0005)  # the WrenchStamped's
        np.testing.assert_allclose(demo.ee_pose["leader"].t_s, np.array(STAMPS) - 0.0005)  # the Pose's PoseStamped
        np.testing.assert_allclose(demo.ee_pose["leader"].pose, np.tile(EE_POSE, (3, 1)))
        assert demo.wrench["leader"].frame == demo.ee_pose["leader"].frame == "fr3_link0"


def test_an_indexed_field_reads_one_element_of_an_array_of_messages(tmp_path, ros2, write_ros2_bag):
    messages = []
    for t in STAMPS:
        msg = ros2.tf(t, "world", "hand", POSE)
        msg.transforms.append(ros2.tf(t + 0.01, "world", "cable", EE_POSE).transforms[0])
        messages.append(("/tf", msg))
    bag = write_ros2_bag(tmp_path / "bag", messages)
    mapping = _mapping(objects={"cable": {"topic": "/tf", "field": "transforms[1].transform"}})
    import_bag(bag, mapping, tmp_path / "out.h5")
    with load(tmp_path / "out.h5") as demo:
        np.testing.assert_allclose(demo.objects["cable"].pose, np.tile(EE_POSE, (3, 1)))
        np.testing.assert_allclose(demo.objects["cable"].t_s, np.array(STAMPS) + 0.01)  # the element's header
        assert demo.objects["cable"].frame == "world"
    mapping = _mapping(objects={"cable": {"topic": "/tf", "field": "transforms[2].transform"}})
    with pytest.raises(BagError, match=r"/tf: field 'transforms\[2\].transform': 'transforms' has 2 elements"):
        import_bag(bag, mapping, tmp_path / "out.h5")


def test_a_field_the_message_type_lacks_is_named_with_the_fields_it_has(tmp_path, franka1, write_ros1_bag):
    bag = write_ros1_bag(tmp_path / "franka.bag", _franka_state_messages(franka1))
    mapping = _mapping(wrench={"leader": {"topic": "/franka_state_controller/franka_states", "field": "O_F_ext"}})
    with pytest.raises(
        MessageTypeError,
        match=r"franka.bag: /franka_state_controller/franka_states: field 'O_F_ext' of franka_msgs/FrankaState for "
        r"wrench/leader: franka_msgs/FrankaState has no field 'O_F_ext'; "
        r"its fields: header, K_F_ext_hat_K, O_F_ext_hat_K, O_T_EE, time, current_errors",
    ):
        import_bag(bag, mapping, tmp_path / "out.h5")


def test_a_fixed_array_of_the_wrong_length_for_the_layout_is_refused_before_reading(tmp_path, franka1, write_ros1_bag):
    bag = write_ros1_bag(tmp_path / "franka.bag", _franka_state_messages(franka1))
    topic = "/franka_state_controller/franka_states"
    with pytest.raises(MessageTypeError, match=r"it is a float64\[6\]; layout column_major_4x4 expects 16 values"):
        import_bag(bag, _mapping(ee_pose={"leader": {"topic": topic, "field": "O_F_ext_hat_K"}}), tmp_path / "o.h5")
    with pytest.raises(MessageTypeError, match=r"it is a float64\[16\]; layout wrench6 expects 6 values"):
        import_bag(bag, _mapping(wrench={"leader": {"topic": topic, "field": "O_T_EE"}}), tmp_path / "o.h5")


def test_a_variable_array_of_the_wrong_length_is_named_at_the_message(tmp_path, ros2, write_ros2_bag):
    bag = write_ros2_bag(tmp_path / "bag", [("/joints", ros2.joint_state(0.5, ["a", "b", "c"], [1.0, 2.0, 3.0]))])
    with pytest.raises(
        BagError,
        match=r"/joints: field 'position' has 3 values in the message stamped 0.500000000 s; "
        r"layout wrench6 expects 6 \(\[fx, fy, fz, tx, ty, tz\]\)",
    ):
        import_bag(bag, _mapping(wrench={"leader": {"topic": "/joints", "field": "position"}}), tmp_path / "out.h5")


def test_a_row_major_matrix_is_not_taken_for_a_pose(tmp_path, franka1, write_ros1_bag):
    bag = write_ros1_bag(tmp_path / "franka.bag", _franka_state_messages(franka1, o_t_ee=O_T_EE.flatten()))
    with pytest.raises(BagError, match=r"field 'O_T_EE' in the message stamped 1.000000000 s: not a column-major"):
        import_bag(bag, _mapping(ee_pose=FRANKA_ROS["ee_pose"]), tmp_path / "out.h5")


def _documented_mapping(name):
    """The YAML block of docs/ros.md that starts with '# <name>'."""
    text = (Path(__file__).resolve().parents[3] / "docs" / "ros.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```yaml\n(.*?)```", text, flags=re.DOTALL)
    (block,) = [b for b in blocks if b.startswith(f"# {name}\n")]
    return mapping_from_dict(yaml.safe_load(block), f"docs/ros.md ({name})")


def test_the_documented_franka_mappings_import(tmp_path, franka1, franka2, ros1, ros2, write_ros1_bag, write_ros2_bag):
    fingers = [0.01, 0.02, 0.03]
    ros1_messages = [
        message
        for (topic, state), t, f in zip(_franka_state_messages(franka1), STAMPS, fingers)
        for message in [(topic, state), ("/franka_gripper/joint_states", ros1.joint_state(t, FINGERS, [f, f]))]
    ]
    import_bag(
        write_ros1_bag(tmp_path / "a.bag", ros1_messages), _documented_mapping("franka_ros.yaml"), tmp_path / "a.h5"
    )
    ros2_messages = [
        message
        for t, w, f in zip(STAMPS, _franka_wrenches(), fingers)
        for message in [
            ("/franka_robot_state_broadcaster/robot_state", franka2.robot_state(t, t, "fr3_link0", w, EE_POSE)),
            ("/fr3_gripper/joint_states", ros2.joint_state(t, ["fr3_finger_joint1", "fr3_finger_joint2"], [f, f])),
        ]
    ]
    bag2 = write_ros2_bag(tmp_path / "b", ros2_messages)
    import_bag(bag2, _documented_mapping("franka_ros2.yaml"), tmp_path / "b.h5")
    for out, frames in (("a.h5", ("panda_K", "panda_link0")), ("b.h5", ("fr3_K", "fr3_link0"))):
        with load(tmp_path / out) as demo:
            np.testing.assert_allclose(demo.wrench["leader"].wrench, -np.array(_franka_wrenches()))  # K_F_ext_hat_K
            np.testing.assert_allclose(demo.ee_pose["leader"].pose, np.tile(EE_POSE, (3, 1)), atol=1e-12)
            np.testing.assert_allclose(demo.gripper["leader"].width_m, [0.02, 0.04, 0.06])
            np.testing.assert_allclose(demo.wrench["leader"].t_s, STAMPS)
            assert (demo.wrench["leader"].frame, demo.ee_pose["leader"].frame) == frames
