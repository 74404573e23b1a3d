"""Conversions between ROS messages (as `rosbags` deserialises them) and lemmo's arrays, both directions.

Conventions: stamps are integer nanoseconds on the wire and float64 seconds in lemmo; ROS quaternions are
(x, y, z, w), lemmo's are (w, x, y, z); widths and positions in metres, forces in N, torques in N*m.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from lemmo.demonstration.meta import CameraCalibration
from lemmo.interop.rosbag.errors import BagError, EncodingError

IMAGE = "sensor_msgs/msg/Image"
COMPRESSED_IMAGE = "sensor_msgs/msg/CompressedImage"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
WRENCH = "geometry_msgs/msg/WrenchStamped"
JOINT_STATE = "sensor_msgs/msg/JointState"
POSE = "geometry_msgs/msg/PoseStamped"
TF = "tf2_msgs/msg/TFMessage"
HEADER = "std_msgs/msg/Header"

# Raw encodings lemmo decodes: channels in the message, and the OpenCV conversion to RGB (None: already RGB/mono).
RAW_ENCODINGS: dict[str, tuple[int, int | None]] = {
    "rgb8": (3, None),
    "bgr8": (3, cv2.COLOR_BGR2RGB),
    "rgba8": (4, cv2.COLOR_RGBA2RGB),
    "bgra8": (4, cv2.COLOR_BGRA2RGB),
    "mono8": (1, None),
}
COMPRESSED_FORMATS = ("jpeg", "jpg", "png")


def short_type(msgtype: str) -> str:
    """'sensor_msgs/msg/Image' -> 'sensor_msgs/Image', as people write ROS types."""
    return msgtype.replace("/msg/", "/")


# ---------------------------------------------------------------------------------------------------------- reading


def stamp_ns(header: Any) -> int:
    """Header stamp in integer nanoseconds."""
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def decode_image(msg: Any, msgtype: str, *, rgb: bool, bag: str | Path, topic: str) -> np.ndarray:
    """Pixels of an Image or CompressedImage as uint8: (H, W, 3) RGB, or (H, W) when mono and not `rgb`."""
    if msgtype == IMAGE:
        image = _decode_raw(msg, bag, topic)
    else:
        fmt = msg.format.lower()
        if not any(f in fmt for f in COMPRESSED_FORMATS) or "compresseddepth" in fmt:
            raise EncodingError(bag, topic, f"compressed format '{msg.format}' not supported; expected jpeg or png")
        image = cv2.imdecode(np.asarray(msg.data, dtype=np.uint8), cv2.IMREAD_UNCHANGED)
        if image is None or image.dtype != np.uint8:
            got = "undecodable data" if image is None else f"{image.dtype} pixels"
            raise EncodingError(bag, topic, f"'{msg.format}' image gives {got}; expected 8-bit pixels")
        if image.ndim == 3:
            image = cv2.cvtColor(image, cv2.COLOR_BGRA2RGB if image.shape[2] == 4 else cv2.COLOR_BGR2RGB)
    if image.ndim == 2 and rgb:
        image = cv2.cvtColor(image, cv2.COLOR_GRAY2RGB)
    return image


def _decode_raw(msg: Any, bag: str | Path, topic: str) -> np.ndarray:
    encoding = msg.encoding.lower()
    if encoding not in RAW_ENCODINGS:
        raise EncodingError(
            bag, topic, f"encoding '{msg.encoding}' not supported; expected one of {sorted(RAW_ENCODINGS)}"
        )
    channels, conversion = RAW_ENCODINGS[encoding]
    h, w, step = int(msg.height), int(msg.width), int(msg.step)
    data = np.asarray(msg.data, dtype=np.uint8)
    if step < w * channels or data.size < h * step:
        raise EncodingError(
            bag,
            topic,
            f"{h}x{w} {encoding} image needs step >= {w * channels} and {h * step} bytes, "
            f"got step {step} and {data.size} bytes",
        )
    image = data[: h * step].reshape(h, step)[:, : w * channels].reshape(h, w, channels)
    if conversion is not None:
        return cv2.cvtColor(image, conversion)
    return image[:, :, 0] if channels == 1 else image


def wrench_array(wrench: Any) -> np.ndarray:
    """Wrench (the body of a WrenchStamped) -> (6,) force (N) then torque (N*m)."""
    f, t = wrench.force, wrench.torque
    return np.array([f.x, f.y, f.z, t.x, t.y, t.z], dtype=np.float64)


def pose_array(position: Any, orientation: Any) -> np.ndarray:
    """ROS position + (x, y, z, w) quaternion -> lemmo's (7,) position then (w, x, y, z)."""
    p, q = position, orientation
    return np.array([p.x, p.y, p.z, q.w, q.x, q.y, q.z], dtype=np.float64)


RIGID_ATOL = 1e-4  # how far a pose matrix's rotation may be from orthonormal, and its last row from [0, 0, 0, 1]


def pose_from_column_major(values: np.ndarray) -> np.ndarray:
    """A 4x4 homogeneous transform stored column by column (16 values, libfranka's O_T_EE) -> lemmo's (7,) pose.

    ValueError when the matrix is not a rigid transform (a row-major matrix shows as a last row that is not
    [0, 0, 0, 1]).
    """
    matrix = np.asarray(values, dtype=np.float64).reshape(4, 4).T
    last_row = matrix[3]
    if not np.allclose(last_row, [0, 0, 0, 1], atol=RIGID_ATOL):
        raise ValueError(
            f"not a column-major 4x4 pose: its last row is {np.round(last_row, 6).tolist()}, expected [0, 0, 0, 1] "
            "(translation in values 12-14)"
        )
    rotation = matrix[:3, :3]
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=RIGID_ATOL) or np.linalg.det(rotation) < 0:
        raise ValueError("not a column-major 4x4 pose: its upper-left 3x3 block is not a rotation matrix")
    quat_wxyz = Rotation.from_matrix(rotation).as_quat(canonical=True, scalar_first=True)
    return np.concatenate([matrix[:3, 3], quat_wxyz])


def joint_width(msg: Any, joints: list[str], scale: float, *, bag: str | Path, topic: str) -> float:
    """scale x the sum of the named joints' positions in a JointState."""
    names = list(msg.name)
    missing = [j for j in joints if j not in names]
    if missing:
        raise BagError(bag, topic, f"JointState has no joint {missing}; it names {names}")
    positions = np.asarray(msg.position, dtype=np.float64)
    if len(positions) != len(names):
        raise BagError(bag, topic, f"JointState has {len(names)} names but {len(positions)} positions")
    return float(scale * sum(positions[names.index(j)] for j in joints))


def calibration_from_info(msg: Any, table_from_camera: list[list[float]]) -> CameraCalibration:
    """Intrinsics of a CameraInfo (ROS 2 `k`, ROS 1 `K`: row-major 3x3) with the camera pose given in the mapping."""
    k = np.asarray(msg.k if hasattr(msg, "k") else msg.K, dtype=np.float64)
    return CameraCalibration(
        width_px=int(msg.width),
        height_px=int(msg.height),
        fx_px=float(k[0]),
        fy_px=float(k[4]),
        cx_px=float(k[2]),
        cy_px=float(k[5]),
        table_from_camera=table_from_camera,
    )


# ---------------------------------------------------------------------------------------------------------- writing


def to_ns(t_s: float) -> int:
    """Seconds -> integer nanoseconds (nearest)."""
    return int(round(float(t_s) * 1e9))


class MessageFactory:
    """Builds the messages lemmo writes, from one `rosbags` typestore (ROS 2 for export; a ROS 1 store works too)."""

    def __init__(self, typestore: Any):
        self.ts = typestore
        self.types = typestore.types
        self._header_has_seq = any(name == "seq" for name, _ in typestore.fielddefs["std_msgs/msg/Header"][1])

    def header(self, t_s: float, frame_id: str) -> Any:
        ns = to_ns(t_s)
        stamp = self.types["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        if self._header_has_seq:
            return self.types["std_msgs/msg/Header"](seq=0, stamp=stamp, frame_id=frame_id)
        return self.types["std_msgs/msg/Header"](stamp=stamp, frame_id=frame_id)

    def image(self, t_s: float, frame_id: str, pixels: np.ndarray) -> Any:
        """Raw Image: rgb8 for (H, W, 3), mono8 for (H, W)."""
        pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
        h, w = pixels.shape[:2]
        channels = 1 if pixels.ndim == 2 else pixels.shape[2]
        return self.types[IMAGE](
            header=self.header(t_s, frame_id),
            height=h,
            width=w,
            encoding="mono8" if channels == 1 else "rgb8",
            is_bigendian=0,
            step=w * channels,
            data=pixels.reshape(-1),
        )

    def compressed_image(self, t_s: float, frame_id: str, pixels: np.ndarray, fmt: str = "jpeg") -> Any:
        """CompressedImage ('jpeg': lossy, 'png': lossless) of (H, W, 3) RGB or (H, W) mono pixels."""
        pixels = np.asarray(pixels, dtype=np.uint8)
        bgr = pixels if pixels.ndim == 2 else cv2.cvtColor(pixels, cv2.COLOR_RGB2BGR)
        ok, data = cv2.imencode(".jpg" if fmt == "jpeg" else f".{fmt}", bgr)
        if not ok:
            raise ValueError(f"OpenCV cannot encode a {pixels.shape} image as {fmt}")
        return self.types[COMPRESSED_IMAGE](header=self.header(t_s, frame_id), format=fmt, data=data.reshape(-1))

    def camera_info(self, t_s: float, frame_id: str, cal: CameraCalibration) -> Any:
        """CameraInfo with the pinhole intrinsics (no distortion: lemmo's calibration has none)."""
        k = np.array([cal.fx_px, 0, cal.cx_px, 0, cal.fy_px, cal.cy_px, 0, 0, 1], dtype=np.float64)
        p = np.array([cal.fx_px, 0, cal.cx_px, 0, 0, cal.fy_px, cal.cy_px, 0, 0, 0, 1, 0], dtype=np.float64)
        roi = self.types["sensor_msgs/msg/RegionOfInterest"](
            x_offset=0, y_offset=0, height=0, width=0, do_rectify=False
        )
        arrays = {"d": np.zeros(5), "k": k, "r": np.eye(3).reshape(-1), "p": p}
        if any(name == "K" for name, _ in self.ts.fielddefs[CAMERA_INFO][1]):  # ROS 1 spells them D, K, R, P
            arrays = {key.upper(): value for key, value in arrays.items()}
        return self.types[CAMERA_INFO](
            header=self.header(t_s, frame_id),
            height=cal.height_px,
            width=cal.width_px,
            distortion_model="plumb_bob",
            binning_x=0,
            binning_y=0,
            roi=roi,
            **arrays,
        )

    def wrench(self, t_s: float, frame_id: str, wrench: np.ndarray) -> Any:
        v3 = self.types["geometry_msgs/msg/Vector3"]
        w = [float(x) for x in wrench]
        body = self.types["geometry_msgs/msg/Wrench"](
            force=v3(x=w[0], y=w[1], z=w[2]), torque=v3(x=w[3], y=w[4], z=w[5])
        )
        return self.types[WRENCH](header=self.header(t_s, frame_id), wrench=body)

    def joint_state(self, t_s: float, names: list[str], positions: list[float]) -> Any:
        return self.types[JOINT_STATE](
            header=self.header(t_s, ""),
            name=list(names),
            position=np.asarray(positions, dtype=np.float64),
            velocity=np.zeros(0),
            effort=np.zeros(0),
        )

    def _point_quaternion(self, pose: np.ndarray, point_type: str) -> tuple[Any, Any]:
        p = [float(x) for x in pose]
        position = self.types[point_type](x=p[0], y=p[1], z=p[2])
        return position, self.types["geometry_msgs/msg/Quaternion"](x=p[4], y=p[5], z=p[6], w=p[3])

    def pose(self, t_s: float, frame_id: str, pose: np.ndarray) -> Any:
        """PoseStamped from lemmo's (7,) pose."""
        position, orientation = self._point_quaternion(pose, "geometry_msgs/msg/Point")
        body = self.types["geometry_msgs/msg/Pose"](position=position, orientation=orientation)
        return self.types[POSE](header=self.header(t_s, frame_id), pose=body)

    def tf(self, t_s: float, parent: str, child: str, pose: np.ndarray) -> Any:
        """TFMessage with one transform parent -> child (the child frame's pose in the parent frame)."""
        translation, rotation = self._point_quaternion(pose, "geometry_msgs/msg/Vector3")
        transform = self.types["geometry_msgs/msg/Transform"](translation=translation, rotation=rotation)
        stamped = self.types["geometry_msgs/msg/TransformStamped"](
            header=self.header(t_s, parent), child_frame_id=child, transform=transform
        )
        return self.types[TF](transforms=[stamped])
