"""Mutated scene files: the shipped cable scene with bytes damaged or a field set to an arbitrary YAML value ends
in a Scene or a SceneError naming the file; an accepted scene writes back to a file that reads as the same scene."""

from __future__ import annotations

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES
from lemmo.scene import default_scene_path, load_scene, save_scene

SHIPPED = default_scene_path("cable").read_text(encoding="utf-8")
VALUES = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**30), 10**30)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=16,
)
FIELDS = [
    ("version",),
    ("task",),
    ("goal",),
    ("physics",),
    ("physics", "seed"),
    ("physics", "cable_friction"),
    ("objects",),
    ("objects", 0, "length_m"),
    ("objects", 0, "fixture_position"),
    ("objects", 1, "name"),
    ("objects", 1, "kind"),
    ("objects", 1, "position"),
    ("objects", 2, "yaw_deg"),
    ("objects", 2, "type"),
]


def _set(data, path, value):
    for key in path[:-1]:
        data = data[key]
    data[path[-1]] = value


def _load_and_round_trip(path, tmp_path):
    scene = load_scene(path)
    again = load_scene(save_scene(scene, tmp_path / "again.yaml"))
    assert again == scene


@pytest.mark.parametrize("examples", EXAMPLES)
def test_a_field_set_to_any_value_loads_or_is_named(tmp_path_factory, tally, examples):
    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.sampled_from(FIELDS), VALUES)
    def check(field, value):
        folder = tmp_path_factory.mktemp("scene")
        data = yaml.safe_load(SHIPPED)
        _set(data, field, value)
        path = folder / "scene.yaml"
        path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
        tally.attempt("scene field", lambda: _load_and_round_trip(path, folder), source=str(path))

    check()


@pytest.mark.parametrize("examples", EXAMPLES)
def test_damaged_scene_bytes_load_or_are_named(tmp_path_factory, tally, examples):
    raw = SHIPPED.encode("utf-8")

    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(
        st.lists(
            st.tuples(st.integers(0, len(raw)), st.integers(0, 8), st.binary(max_size=12)),
            min_size=1,
            max_size=6,
        )
    )
    def check(edits):
        folder = tmp_path_factory.mktemp("scene")
        data = bytearray(raw)
        for offset, removed, inserted in edits:
            data[offset : offset + removed] = inserted
        path = folder / "scene.yaml"
        path.write_bytes(bytes(data))
        tally.attempt("scene bytes", lambda: _load_and_round_trip(path, folder), source=str(path))

    check()
