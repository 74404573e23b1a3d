"""Bag import benchmark: MB of bag data per second through `import_bag` (target >= 50 MB/s), per storage.

The bag is what the paper's rig records: a 640x480 RGB camera and two 240x320 RGB tactile sensors at 30 Hz,
wrench at 1 kHz, gripper joint states and TF at 100 Hz. Camera frames are a smooth scene with sensor noise
(`--noise` grey levels); tactile frames come from the marker-image synthesiser.

Usage: python bench/bench_bag_import.py [--seconds S] [--noise N]. Prints a table, writes bench/results/bag_import.json
(with the 1-minute load average before and after each import, and the import's CPU time: the machine may be
shared, and MB per CPU second is what the import would reach on a core of its own).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from lemmo.interop.rosbag import BagWarning, MessageFactory, import_bag, mapping_from_dict
from lemmo.interop.rosbag.importer import bag_bytes, open_bag
from lemmo.interop.rosbag.messages import COMPRESSED_IMAGE, IMAGE, decode_image
from lemmo.sim.tactile import PadLoad, TactileImageSynth

RESULTS = Path(__file__).parent / "results" / "bag_import.json"
MAPPING = {
    "task": "cable",
    "camera": {"top": {"topic": "/camera/image_raw"}},
    "tactile": {
        "leader/left": {"topic": "/tactile/left/image_raw"},
        "leader/right": {"topic": "/tactile/right/image_raw"},
    },
    "wrench": {"leader": {"topic": "/ft"}},
    "gripper": {"leader": {"topic": "/joint_states"}},
    "ee_pose": {"leader": {"topic": "/tf", "parent": "world", "child": "panda_hand"}},
}


def _camera_frames(n: int, noise: int, rng: np.random.Generator) -> list[np.ndarray]:
    yy, xx = np.mgrid[0:480, 0:640]
    scene = np.stack([xx * 200 // 640 + 30, yy * 180 // 480 + 40, (xx + yy) * 120 // 1120 + 60], -1)
    scene[200:320, 250:420] = (200, 40, 40)  # an object on the table
    return [np.clip(scene + rng.integers(-noise, noise + 1, scene.shape), 0, 255).astype(np.uint8) for _ in range(n)]


def messages(factory: MessageFactory, seconds: float, noise: int):
    """(topic, message) of the rig's topics in time order; images cycle through a few distinct frames."""
    rng = np.random.default_rng(0)
    cams = _camera_frames(8, noise, rng)
    synths = [TactileImageSynth(seed=s) for s in (0, 1)]
    loads = [PadLoad(), PadLoad(15.0), PadLoad(15.0, (3.0, 1.0)), PadLoad(15.0, torsion_nm=0.1)]
    tactile = [[s.render(load, 0.0) for load in loads] for s in synths]
    pose = np.array([0.5, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0])
    for k in range(int(seconds * 1000)):
        t = 1.7e9 + k / 1000  # epoch stamps, as a real recorder writes
        yield "/ft", factory.wrench(t, "ft_sensor", rng.normal(0, 1, 6))
        if k % 10 == 0:
            yield "/joint_states", factory.joint_state(t, ["panda_finger_joint1", "panda_finger_joint2"], [0.02, 0.02])
            yield "/tf", factory.tf(t, "world", "panda_hand", pose)
        if k % 33 == 0:
            i = k // 33
            yield "/camera/image_raw", factory.image(t, "camera", cams[i % len(cams)])
            for finger, frames in zip(("left", "right"), tactile):
                yield f"/tactile/{finger}/image_raw", factory.image(t, finger, frames[i % len(frames)])


def write_bag(path: Path, storage: str, seconds: float, noise: int) -> Path:
    if storage == "ros1":
        store = get_typestore(Stores.ROS1_NOETIC)
        store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
        writer, serialize = Writer1(path), store.serialize_ros1
    else:
        store = get_typestore(Stores.ROS2_JAZZY)
        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        writer, serialize = Writer(path, version=9, storage_plugin=plugin), store.serialize_cdr
    connections = {}
    with writer:
        for topic, msg in messages(MessageFactory(store), seconds, noise):
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msg.__msgtype__, typestore=store)
            writer.write(connections[topic], int(round(msg_stamp(msg) * 1e9)), serialize(msg, msg.__msgtype__))
    return path


def msg_stamp(msg) -> float:
    header = msg.transforms[0].header if hasattr(msg, "transforms") else msg.header
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def read_and_decode(bag: Path) -> float:
    """MB/s of reading, deserialising and decoding every message without writing: the import's ceiling here."""
    start = time.perf_counter()
    with open_bag(bag) as reader:
        for connection, _, raw in reader.messages():
            msg = reader.deserialize(raw, connection.msgtype)
            if connection.msgtype in (IMAGE, COMPRESSED_IMAGE):
                decode_image(msg, connection.msgtype, rgb=False, bag=bag, topic=connection.topic)
    return bag_bytes(bag) / 1e6 / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="recording length")
    parser.add_argument("--noise", type=int, default=3, help="camera noise amplitude, grey levels")
    args = parser.parse_args()
    mapping = mapping_from_dict(MAPPING)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for storage in ("mcap", "sqlite3", "ros1"):
            bag = write_bag(
                Path(tmp) / ("demo.bag" if storage == "ros1" else storage), storage, args.seconds, args.noise
            )
            load_before, cpu_before = os.getloadavg()[0], time.process_time()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", BagWarning)
                result = import_bag(bag, mapping, Path(tmp) / f"{storage}.h5")
            load_after, cpu_s = os.getloadavg()[0], time.process_time() - cpu_before
            out_mb = (Path(tmp) / f"{storage}.h5").stat().st_size / 1e6
            rows.append(
                {
                    "storage": result.storage,
                    "bag_mb": result.bag_bytes / 1e6,
                    "messages": result.messages,
                    "seconds": result.seconds,
                    "mb_per_s": result.mb_per_s,
                    "cpu_seconds": cpu_s,
                    "mb_per_cpu_s": result.bag_bytes / 1e6 / cpu_s,
                    "h5_mb": out_mb,
                    "read_decode_mb_per_s": read_and_decode(bag),
                    "load_avg_1min": [round(load_before, 2), round(load_after, 2)],
                }
            )
    print(
        f"{'storage':<14}{'bag MB':>9}{'messages':>10}{'s':>8}{'MB/s':>8}{'MB/CPU-s':>10}{'h5 MB':>8}"
        f"{'read+decode MB/s':>18}{'load before/after':>19}"
    )
    for r in rows:
        print(
            f"{r['storage']:<14}{r['bag_mb']:>9.1f}{r['messages']:>10}{r['seconds']:>8.2f}{r['mb_per_s']:>8.1f}"
            f"{r['mb_per_cpu_s']:>10.1f}{r['h5_mb']:>8.1f}{r['read_decode_mb_per_s']:>18.1f}{'{:.2f} / {:.2f}'.format(*r['load_avg_1min']):>19}"
        )
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(
        json.dumps(
            {
                "target_mb_per_s": 50,
                "seconds_recorded": args.seconds,
                "camera_noise": args.noise,
                "rows": rows,
                "machine": {
                    "cpus": os.cpu_count(),
                    "platform": platform.platform(),
                    "python": platform.python_version(),
                },
            },
            indent=2,
        )
    )
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
