"""Hand-made hostile inputs, one per case the fuzzing round found: each ends in the documented one-line error of
lemmo's (named below with the text it must contain), within bounded memory, leaving no partial output."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pytest

from fuzz.conftest import rosbag_writers
from lemmo.conditions.sandbox.compiled import compile_condition
from lemmo.conditions.sandbox.errors import ConditionError, ConditionRejected
from lemmo.demonstration import load, save
from lemmo.errors import DemonstrationError, LemmoError, SceneError
from lemmo.interop.rosbag import BagError, MappingError, import_bag, load_mapping, mapping_from_dict
from lemmo.scene import default_scene_path, load_scene

SCENE = default_scene_path("cable").read_text(encoding="utf-8")
MAPPING = "task: cable\nwrench:\n  leader: {topic: /ft}\n"


def _alias_bomb(key: str = "bomb") -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 9)]
    return "\n".join(lines) + f"\n{key}: *a8\n"


@dataclass(frozen=True)
class Case:
    name: str
    make: Callable[[Path], Callable[[], object]]  # builds the input under a folder; returns what to run on it
    error: type[LemmoError]
    says: str  # a regular expression the message matches


def _scene_text(text: str | bytes) -> Callable[[Path], Callable[[], object]]:
    def make(folder: Path):
        path = folder / "scene.yaml"
        path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
        return lambda: load_scene(path)

    return make


def _mapping_text(text: str | bytes) -> Callable[[Path], Callable[[], object]]:
    def make(folder: Path):
        path = folder / "mapping.yaml"
        path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
        return lambda: load_mapping(path)

    return make


def _bag_file(data: bytes, name: str = "random.bag") -> Callable[[Path], Callable[[], object]]:
    def make(folder: Path):
        bag = folder / name
        bag.write_bytes(data)
        return lambda: import_bag(
            bag, mapping_from_dict({"task": "cable", "wrench": {"leader": {"topic": "/ft"}}}), folder / "out.h5"
        )

    return make


def _bag_folder(metadata: bytes | None, mcap: bytes) -> Callable[[Path], Callable[[], object]]:
    def make(folder: Path):
        bag = folder / "bag"
        bag.mkdir()
        (bag / "bag_0.mcap").write_bytes(mcap)
        if metadata is not None:
            (bag / "metadata.yaml").write_bytes(metadata)
        mapping = mapping_from_dict({"task": "cable", "wrench": {"leader": {"topic": "/ft"}}})
        return lambda: import_bag(bag, mapping, folder / "out.h5")

    return make


def _garbage_mcap(folder: Path) -> Callable[[], object]:
    """A real ROS 2 bag folder whose .mcap is overwritten with random bytes of the same length."""
    from lemmo.interop.rosbag import MessageFactory

    bags = rosbag_writers()
    factory = MessageFactory(bags.ROS2)
    bag = bags._write_ros2_bag(
        folder / "bag", [("/ft", factory.wrench(1.0 + k * 0.01, "ft", np.zeros(6))) for k in range(5)]
    )
    mcap = next(bag.glob("*.mcap"))
    mcap.write_bytes(np.random.default_rng(1).bytes(mcap.stat().st_size))
    mapping = mapping_from_dict({"task": "cable", "wrench": {"leader": {"topic": "/ft"}}})
    return lambda: import_bag(bag, mapping, folder / "out.h5")


def _demo(damage: Callable[[h5py.File], None]) -> Callable[[Path], Callable[[], object]]:
    def make(folder: Path):
        from conftest import build_demonstration

        path = save(build_demonstration(seconds=0.3), folder / "demo.h5")
        with h5py.File(path, "r+") as h5:
            damage(h5)
        return lambda: load(path).close()

    return make


def _sparse(name: str, shape: tuple[int, ...], dtype, chunks) -> Callable[[h5py.File], None]:
    def damage(h5):
        del h5[name]
        h5.create_dataset(name, shape=shape, dtype=dtype, chunks=chunks)

    return damage


def _times(name: str, values: Callable[[int], np.ndarray]) -> Callable[[h5py.File], None]:
    def damage(h5):
        n = h5[name].shape[0]
        del h5[name]
        h5[name] = values(n)

    return damage


def _condition(source: str, run: bool = False) -> Callable[[Path], Callable[[], object]]:
    class Sample:
        def time_s(self):
            return 1.0

        def resistance_force_n(self, robot=None):
            return 2.0

    def make(folder: Path):
        if run:
            return lambda: compile_condition(source, name="hostile")(Sample())
        return lambda: compile_condition(source, name="hostile")

    return make


BOOL_TOWER = " ** ".join(["((p.time_s() > 0) + (p.time_s() > 0))"] * 6) + " > 0"

CORPUS = [
    # decoding: scene and mapping text
    Case(
        "scene in UTF-16", _scene_text(SCENE.encode("utf-16")), SceneError, r"not UTF-8 text \(it looks like UTF-16\)"
    ),
    Case("scene in latin-1", _scene_text(("# café\n" + SCENE).encode("latin-1")), SceneError, "not UTF-8 text"),
    Case("scene of 100000 [", _scene_text("[" * 100_000), SceneError, "nested deeper than 64"),
    Case("scene of a 3000-level mapping", _scene_text("{a: " * 3000 + "1" + "}" * 3000), SceneError, "nested deeper"),
    Case(
        "scene seed of 5000 digits",
        _scene_text(SCENE.replace("seed: 0", "seed: 1" + "0" * 4999)),
        SceneError,
        "an integer of 5000 digits",
    ),
    Case(
        "physics alias bomb",
        _scene_text(_alias_bomb("x") + SCENE.replace("{seed: 0}", "{seed: 0, cable_friction: *a8}")),
        SceneError,
        "more than 100000 values",
    ),
    Case("scene of NUL bytes", _scene_text(b"\x00" * 64), SceneError, "not valid YAML"),
    Case(
        "mapping in latin-1", _mapping_text(("# caf\xe9\n" + MAPPING).encode("latin-1")), MappingError, "not UTF-8 text"
    ),
    Case(
        "mapping sensor alias bomb",
        _mapping_text(_alias_bomb("sensor_bomb") + MAPPING.replace("{topic: /ft}", "{topic: /ft, sensor: *a8}")),
        MappingError,
        "more than 100000 values",
    ),
    Case("mapping nesting bomb", _mapping_text("task: " + "[" * 50_000), MappingError, "nested deeper"),
    Case(  # found by the long mapping-field fuzzing: the key went into the message as it was, line break and all
        "mapping key with a line break",
        _mapping_text('task: cable\nwrench:\n  leader: {topic: /ft}\ncamera:\n  "\\n": 5\n'),
        MappingError,
        r"camera\.'\\n': Input should be a valid dictionary",  # the key quoted: one line
    ),
    # validation gaps: scene
    Case(
        "names differing in case",
        _scene_text(SCENE.replace("name: clip2", "name: CLIP1").replace("[clip1, clip2]", "[clip1, CLIP1]")),
        SceneError,
        "unique, ignoring case",
    ),
    Case(
        "yaw_deg NaN",
        _scene_text(SCENE.replace("yaw_deg: 0, description: a C", "yaw_deg: .nan, description: a C")),
        SceneError,
        "yaw_deg: Input should be a finite number",
    ),
    Case(
        "yaw_deg inf",
        _scene_text(SCENE.replace("yaw_deg: 0, description: a U", "yaw_deg: .inf, description: a U")),
        SceneError,
        "finite number",
    ),
    Case(
        "physics out of range",
        _scene_text(SCENE.replace("{seed: 0}", "{seed: 0, cable_friction: 7.0}")),
        SceneError,
        "documented range is 0.3 to 0.6",
    ),
    Case(
        "physics of the wrong type",
        _scene_text(SCENE.replace("{seed: 0}", "{seed: 0, cable_friction: high}")),
        SceneError,
        "must be a finite number, got 'high'",
    ),
    Case(
        "cable too short for the route",
        _scene_text(SCENE.replace("type: cable,", "type: cable, length_m: 0.3,")),
        SceneError,
        r"too short for the clips' route",
    ),
    # decoding: bags
    Case("random bytes named .bag", _bag_file(np.random.default_rng(0).bytes(4096)), BagError, "cannot be read"),
    Case("empty .bag", _bag_file(b""), BagError, "cannot be read"),
    Case("garbage .mcap", _garbage_mcap, BagError, "cannot be read"),
    Case("bag folder without metadata", _bag_folder(None, b"x"), BagError, "this folder has none"),
    Case(
        "bag metadata in UTF-16",
        _bag_folder("rosbag2_bagfile_information: {}\n".encode("utf-16"), b""),
        BagError,
        "metadata.yaml: not UTF-8",
    ),
    Case(
        "bag metadata nesting bomb", _bag_folder(b"[" * 100_000, b""), BagError, "metadata.yaml: line 1: nested deeper"
    ),
    Case(
        "bag metadata of the wrong shape",
        _bag_folder(b"rosbag2_bagfile_information: 5\n", b""),
        BagError,
        "cannot be read",
    ),
    # sizes claimed by a demonstration file
    Case(
        "3e9 wrench samples",
        _demo(_sparse("wrench/leader/t_s", (3_000_000_000,), np.float64, (4096,))),
        DemonstrationError,
        "claims 3000000000 samples",
    ),
    Case(
        "100000x100000 frames",
        _demo(_sparse("camera/top/frames", (3, 100_000, 100_000, 3), np.uint8, (1, 64, 64, 3))),
        DemonstrationError,
        "a frame side has at most",
    ),
    Case(
        "zero-size frames",
        _demo(
            lambda h5: (
                h5.__delitem__("camera/top/frames"),
                h5.create_dataset("camera/top/frames", shape=(3, 0, 32, 3), dtype=np.uint8),
            )
        ),
        DemonstrationError,
        "zero-size frames",
    ),
    Case(
        "empty stream",
        _demo(
            lambda h5: [
                (
                    h5.__delitem__(f"gripper/leader/{k}"),
                    h5.create_dataset(f"gripper/leader/{k}", shape=(0,), dtype=np.float64),
                )
                for k in ("t_s", "width_m", "command_width_m")
            ]
        ),
        DemonstrationError,
        "at least one sample",
    ),
    Case(
        "last timestamp 1e9 s",
        _demo(_times("wrench/leader/t_s", lambda n: np.r_[np.arange(n - 1) * 1e-3, 1e9])),
        DemonstrationError,
        "a stream lasts at most 3600 s",
    ),
    Case(
        "timestamps near 1e300",
        _demo(_times("wrench/leader/t_s", lambda n: 1e300 * (1 + np.arange(n) * 1e-6))),
        DemonstrationError,
        "timestamps lie within",
    ),
    Case(
        "all-zero quaternion",
        _demo(lambda h5: h5["ee_pose/leader/pose"].__setitem__((0, slice(3, 7)), 0.0)),
        DemonstrationError,
        "expected a unit quaternion",
    ),
    Case(
        "one-element chunks",
        _demo(_sparse("wrench/leader/t_s", (600_000,), np.float64, (1,))),
        DemonstrationError,
        "at most 65536",
    ),
    Case(
        "meta rate 1e12 Hz",
        _demo(
            lambda h5: (
                lambda m: (
                    h5.__delitem__("meta"),
                    h5.__setitem__("meta", json.dumps({**m, "rates_hz": {"wrench/leader": 1e12}})),
                )
            )(json.loads(h5["meta"][()]))
        ),
        DemonstrationError,
        "a rate is in",
    ),
    Case(
        "meta not JSON",
        _demo(lambda h5: (h5.__delitem__("meta"), h5.__setitem__("meta", "\x01{{"))),
        DemonstrationError,
        "not valid JSON",
    ),
    # the condition sandbox
    Case("boolean power tower", _condition(BOOL_TOWER, run=True), ConditionError, "OverflowError"),
    Case("1900 nested not", _condition("not " * 1900 + "True"), ConditionRejected, "syntax nodes"),
    Case("3000 unary minus", _condition("-" * 3000 + "1.0 > 0"), ConditionRejected, "rejected"),
    Case("30 nested not", _condition("not " * 30 + "True"), ConditionRejected, "levels deep"),
    Case("many calls", _condition(" + ".join(["p.time_s()"] * 40) + " > 0"), ConditionRejected, "calls, more than"),
    Case("10 ** 10 ** 10", _condition("10 ** 10 ** 10 > 1", run=True), ConditionError, "OverflowError"),
]


@pytest.mark.parametrize("case", CORPUS, ids=[c.name for c in CORPUS])
def test_each_hostile_input_gets_its_named_error(case, tmp_path, tally):
    run = case.make(tmp_path)
    before = set(tmp_path.rglob("*"))
    err = tally.attempt(f"corpus ({case.error.__name__})", run)
    assert err is not None, f"{case.name}: accepted"
    assert isinstance(err, case.error), f"{case.name}: {type(err).__name__}: {err}"
    assert re.search(case.says, str(err)), f"{case.name}: {err}"
    assert "\n" not in str(err) or isinstance(err, ConditionRejected)  # a sandbox rejection lists its problems
    left = {p for p in set(tmp_path.rglob("*")) - before}
    assert not left, f"{case.name}: left {sorted(map(str, left))}"
