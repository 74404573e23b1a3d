"""Mutated ROS bags and mappings: an import ends in a demonstration file or one of lemmo's errors naming the bag
or the mapping, and a failed import leaves nothing under the output's name (nor a temporary file)."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES, rosbag_writers
from lemmo.demonstration import load
from lemmo.interop.rosbag import MessageFactory, import_bag, mapping_from_dict

BAGS = rosbag_writers()

MAPPING = {
    "task": "cable",
    "camera": {"top": {"topic": "/cam"}},
    "wrench": {"leader": {"topic": "/ft"}},
    "ee_pose": {"leader": {"topic": "/tf", "parent": "world", "child": "hand"}},
}
VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-(10**20), 10**20) | st.floats() | st.text(max_size=10),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=3),
    max_leaves=10,
)
FIELDS = [
    ("task",),
    ("camera",),
    ("camera", "top", "topic"),
    ("wrench", "leader"),
    ("wrench", "leader", "rate_hz"),
    ("ee_pose", "leader", "child"),
    ("ee_pose", "leader", "sensor"),
    ("gripper",),
    ("origin",),
]


@pytest.fixture(scope="module")
def pristine_bag(tmp_path_factory):
    factory = MessageFactory(BAGS.ROS2)
    pose = np.array([0.5, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0])
    messages = []
    for k in range(12):
        t = 1.0 + k * 0.01
        messages.append(("/ft", factory.wrench(t, "ft", np.arange(6.0) + k)))
        messages.append(("/tf", factory.tf(t, "world", "hand", pose)))
        if k % 4 == 0:
            messages.append(("/cam", factory.image(t, "cam", np.full((4, 6, 3), 10 * k, np.uint8))))
    return BAGS._write_ros2_bag(tmp_path_factory.mktemp("fuzz-bag") / "bag", messages)


def _import_and_read(bag, mapping, out) -> None:
    try:
        import_bag(bag, mapping, out)
    except Exception:
        assert not out.exists(), "a failed import left a file under the output's name"
        assert not [p for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.")], "temporary file left"
        raise
    with load(out) as demo:
        assert demo.streams.all()


@pytest.mark.parametrize("examples", EXAMPLES)
def test_damaged_mcap_bytes_import_or_are_named(pristine_bag, tmp_path_factory, tally, examples):
    mcap = next(pristine_bag.glob("*.mcap"))
    size = mcap.stat().st_size

    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.lists(st.tuples(st.integers(0, size - 1), st.binary(min_size=1, max_size=16)), min_size=1, max_size=6))
    def check(patches):
        folder = tmp_path_factory.mktemp("bag")
        bag = shutil.copytree(pristine_bag, folder / "bag")
        target = next(bag.glob("*.mcap"))
        data = bytearray(target.read_bytes())
        for offset, patch in patches:
            data[offset : offset + len(patch)] = patch
        target.write_bytes(bytes(data[:size]))
        out = folder / "out.h5"
        run = lambda: _import_and_read(bag, mapping_from_dict(MAPPING), out)  # noqa: E731
        tally.attempt("bag bytes", run, source=(str(bag), str(out)))  # the bag, or the stream it would write

    check()


@pytest.mark.parametrize("examples", EXAMPLES)
def test_a_mapping_field_set_to_any_value_imports_or_is_named(pristine_bag, tmp_path_factory, tally, examples):
    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.sampled_from(FIELDS), VALUES)
    def check(field, value):
        folder = tmp_path_factory.mktemp("mapping")
        data = yaml.safe_load(yaml.safe_dump(MAPPING))
        node = data
        for key in field[:-1]:
            node = node.setdefault(key, {}) if isinstance(node, dict) else node
        if isinstance(node, dict):
            node[field[-1]] = value
        mapping = folder / "mapping.yaml"
        mapping.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
        tally.attempt("bag mapping", lambda: _import_and_read(pristine_bag, mapping, folder / "out.h5"))

    check()
