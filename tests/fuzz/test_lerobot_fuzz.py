"""Mutated LeRobot data sets: every import ends in a demonstration that loads or in a LeRobotError naming the data
set's folder; a file symlinked out of the folder is never read, and the good demonstration already at the output is
never replaced by one lemmo cannot load."""

from __future__ import annotations

import json
import math
import shutil

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES
from lemmo.demonstration import save
from lemmo.demonstration.hdf5 import read_back
from lemmo.interop.lerobot import export_lerobot, import_lerobot
from support.lerobot_demo import tiny_demonstration

EPISODES = "meta/episodes/chunk-000/file-000.parquet"
DATA = "data/chunk-000/file-000.parquet"
TOP = "videos/observation.images.top/chunk-000/file-000.mp4"
TACTILE = "videos/observation.images.tactile_leader_left/chunk-000/file-000.mp4"
REFERENCE = "meta/lemmo_references/observation.images.tactile_leader_left.png"
READ = ["meta/info.json", "meta/lemmo_meta.json", "meta/lemmo_mapping.yaml", EPISODES, DATA, TOP, TACTILE, REFERENCE]
FEATURES = ["observation.images.top", "observation.images.tactile_leader_left", "observation.wrench.leader"]
FLOATS = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([0.0, -1.0, 1e300, 1e-300])
HOSTILE_TEXT = st.sampled_from(
    [
        "../outside/" + DATA,
        "/etc/passwd",
        "data/{chunk_index:>999999999}",
        "{chunk_index.__class__}",
        "{video_key:03d}",
        "{file_index}/{chunk_index}",
        "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
        "v3.0",
        "",
        "\n",
    ]
)
VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**70), 2**70) | FLOATS | st.text(max_size=8) | HOSTILE_TEXT,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=3),
    max_leaves=8,
)
COLUMN_VALUES = st.sampled_from(["strings", "nan", "nulls", "ragged", "huge", "negative", "reversed"])

MUTATIONS = st.one_of(
    st.tuples(
        st.just("info"), st.sampled_from(["fps", "data_path", "video_path", "codebase_version", "features"]), VALUES
    ),
    st.tuples(st.just("feature"), st.sampled_from(FEATURES), st.sampled_from(["dtype", "shape", "names"]), VALUES),
    st.tuples(
        st.just("episodes"),
        st.sampled_from(
            [
                "episode_index",
                "data/chunk_index",
                "data/file_index",
                "tasks",
                "videos/observation.images.top/from_timestamp",
            ]
        ),
        VALUES,
    ),
    st.tuples(
        st.just("data"),
        st.sampled_from(["episode_index", "frame_index", "timestamp", "observation.wrench.leader"]),
        COLUMN_VALUES,
    ),
    st.tuples(st.just("bytes"), st.sampled_from(READ), st.integers(0, 10**6), st.binary(min_size=1, max_size=32)),
    st.tuples(st.just("truncate"), st.sampled_from(READ), st.floats(0.0, 0.99)),
    st.tuples(st.just("symlink"), st.sampled_from(READ)),
    st.tuples(st.just("reference"), VALUES),
)


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    """(the export of the tiny demonstration, a good copy outside it, the bytes of its good import)."""
    folder = tmp_path_factory.mktemp("fuzz-lerobot")
    export_lerobot(save(tiny_demonstration(), folder / "demo.h5"), folder / "dataset")
    shutil.copytree(folder / "dataset", folder / "outside")
    import_lerobot(folder / "dataset", None, folder / "good.h5", images="raw")
    return folder / "dataset", folder / "outside", (folder / "good.h5").read_bytes()


def _column(table: pa.Table, name: str, kind: str) -> pa.Table:
    n = table.num_rows
    values = {
        "strings": lambda: pa.array(["x"] * n),
        "nan": lambda: pa.array([math.nan] * n),
        "nulls": lambda: pa.array([None] * n, pa.float64()),
        "ragged": lambda: pa.array([[1.0] * (k % 3) for k in range(n)]),
        "huge": lambda: pa.array([2**62] * n),
        "negative": lambda: pa.array([-1] * n),
        "reversed": lambda: table[name][::-1],
    }[kind]()
    return table.set_column(table.column_names.index(name), name, values)


def _apply(root, outside, mutation) -> bool:
    """Apply one mutation; True when it symlinked a file the import reads out of the folder."""
    kind = mutation[0]
    if kind in ("info", "feature"):
        try:
            info = json.loads((root / "meta/info.json").read_text())
        except ValueError:  # damaged by an earlier mutation
            return False
        if kind == "info":
            info[mutation[1]] = mutation[2]
        elif isinstance(info.get("features"), dict) and isinstance(info["features"].get(mutation[1]), dict):
            info["features"][mutation[1]][mutation[2]] = mutation[3]
        (root / "meta/info.json").write_text(json.dumps(info, allow_nan=True))
    elif kind in ("episodes", "data"):
        path = root / (EPISODES if kind == "episodes" else DATA)
        try:
            table = pq.read_table(path)
        except (pa.ArrowException, OSError):  # damaged by an earlier mutation
            return False
        if kind == "episodes":
            try:
                values = pa.array([mutation[2]] * table.num_rows)
            except (pa.ArrowException, OverflowError, TypeError, ValueError):
                assume(False)
            table = table.set_column(table.column_names.index(mutation[1]), mutation[1], values)
        else:
            table = _column(table, mutation[1], mutation[2])
        try:
            pq.write_table(table, path)
        except pa.ArrowException:  # a value parquet cannot store (an empty struct)
            assume(False)
    elif kind == "bytes":
        path = root / mutation[1]
        data = bytearray(path.read_bytes())
        offset = mutation[2] % max(1, len(data))
        data[offset : offset + len(mutation[3])] = mutation[3]
        path.write_bytes(bytes(data))
    elif kind == "truncate":
        path = root / mutation[1]
        path.write_bytes(path.read_bytes()[: int(path.stat().st_size * mutation[2])])
    elif kind == "symlink":
        (root / mutation[1]).unlink(missing_ok=True)
        (root / mutation[1]).symlink_to(outside / mutation[1])
        return True
    else:
        mapping = root / "meta/lemmo_mapping.yaml"
        mapping.write_bytes(mapping.read_bytes().replace(REFERENCE.encode(), json.dumps(mutation[1]).encode()))
    return False


@pytest.mark.parametrize("examples", EXAMPLES)
def test_mutated_data_sets_import_or_are_named(pristine, tmp_path_factory, tally, examples):
    root, outside, good = pristine

    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.lists(MUTATIONS, min_size=1, max_size=3))
    def check(mutations):
        folder = tmp_path_factory.mktemp("mutant")
        copy = folder / "dataset"
        shutil.copytree(root, copy)
        linked_out = any([_apply(copy, outside, m) for m in mutations])
        out = folder / "out.h5"
        out.write_bytes(good)
        err = tally.attempt("lerobot import", lambda: import_lerobot(copy, None, out, images="raw"), source=str(copy))
        assert err is not None or not linked_out, "a file symlinked out of the data set was read"
        assert err is None or out.read_bytes() == good, "a refused import changed the output"
        read_back(out)  # the good file, or what replaced it, loads
        assert sorted(p.name for p in folder.iterdir()) == ["dataset", "out.h5"], "a temporary file was left"

    check()
