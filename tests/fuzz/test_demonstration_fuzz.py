"""Mutated demonstration files: every mutation ends in a loaded demonstration whose streams read, or in a
DemonstrationError naming the file; never another exception, never memory the claim asks for."""

from __future__ import annotations

import json
import math
import shutil

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from fuzz.conftest import EXAMPLES, damaged_copy
from lemmo.demonstration import load, save
from lemmo.demonstration.summary import summarize

DATASETS = [
    "camera/top/t_s",
    "camera/top/frames",
    "tactile/leader/left/frames",
    "tactile/leader/left/reference",
    "wrench/leader/t_s",
    "wrench/leader/wrench",
    "gripper/leader/width_m",
    "ee_pose/leader/pose",
    "objects/cable/t_s",
]
FLOATS = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([0.0, -1.0, 1e300, -1e300, 1e-300])
SHAPES = st.lists(st.sampled_from([0, 1, 2, 3, 6, 7, 24, 100_000, 3_000_000_000]), min_size=0, max_size=4)
DTYPES = st.sampled_from([np.uint8, np.float32, np.float64, np.int64, "S4"])


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    from conftest import build_demonstration

    return save(build_demonstration(seconds=0.5), tmp_path_factory.mktemp("fuzz-demo") / "demo.h5")


def _read_everything(path) -> None:
    """What the commands do with a file: summarise it, then read every stream, frames first and last."""
    summarize(path)
    with load(path) as demo:
        for stream in demo.streams.all():
            for array in stream.arrays().values():
                np.asarray(array[0]), np.asarray(array[len(array) - 1])


def _mutate_values(h5, name, index_draw, value):
    ds = h5[name]
    if ds.size == 0:
        return
    flat = np.unravel_index(index_draw % ds.size, ds.shape)
    ds[flat] = (
        np.asarray(value).astype(ds.dtype)
        if ds.dtype.kind != "u"
        else int(abs(value) % 256 if np.isfinite(value) else 0)
    )


def _replace(h5, name, shape, dtype):
    """The dataset replaced by one of `shape`: zeros when small, else claimed but unwritten (sparse)."""
    shape = tuple(shape)
    assume(math.prod(shape) < 2**40)  # what HDF5 can describe
    del h5[name]
    if 0 in shape or int(np.prod(shape, dtype=np.int64)) <= 10_000:
        h5.create_dataset(name, shape=shape, dtype=dtype)
    else:
        h5.create_dataset(name, shape=shape, dtype=dtype, chunks=tuple(1 for _ in shape))


MUTATIONS = st.one_of(
    st.tuples(st.just("value"), st.sampled_from(DATASETS), st.integers(0, 10**9), FLOATS),
    st.tuples(st.just("replace"), st.sampled_from(DATASETS), SHAPES, DTYPES),
    st.tuples(st.just("delete"), st.sampled_from([*DATASETS, "meta", "gripper", "tactile/leader"])),
    st.tuples(
        st.just("meta"),
        st.sampled_from(["task", "rates_hz", "cameras", "scene", "robots"]),
        st.recursive(
            st.none() | st.booleans() | st.integers() | FLOATS | st.text(max_size=8),
            lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=4),
            max_leaves=12,
        ),
    ),
    st.tuples(
        st.just("attr"),
        st.sampled_from(["format", "version"]),
        st.integers(-3, 3) | st.text(max_size=5).filter(lambda t: "\x00" not in t),  # HDF5 strings hold no NUL
    ),
)


def _apply(path, mutation) -> None:
    kind = mutation[0]
    with h5py.File(path, "r+") as h5:
        if kind in ("value", "replace", "delete") and mutation[1] not in h5:
            return  # removed by an earlier mutation
        if kind == "meta" and "meta" not in h5:
            return
        if kind == "value":
            _mutate_values(h5, *mutation[1:])
        elif kind == "replace":
            _replace(h5, *mutation[1:])
        elif kind == "delete":
            del h5[mutation[1]]
        elif kind == "meta":
            meta = json.loads(h5["meta"][()])
            meta[mutation[1]] = mutation[2]
            del h5["meta"]
            h5["meta"] = json.dumps(meta, allow_nan=True)
        else:
            h5.attrs[mutation[1]] = mutation[2]


@pytest.mark.parametrize("examples", EXAMPLES)
def test_mutated_structures_load_or_are_named(pristine, tmp_path_factory, tally, examples):
    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.lists(MUTATIONS, min_size=1, max_size=3))
    def check(mutations):
        path = tmp_path_factory.mktemp("mutant") / "demo.h5"
        shutil.copyfile(pristine, path)
        for mutation in mutations:
            _apply(path, mutation)
        tally.attempt("demonstration structure", lambda: _read_everything(path), source=str(path))

    check()


@pytest.mark.parametrize("examples", EXAMPLES)
def test_damaged_bytes_load_or_are_named(pristine, tmp_path_factory, tally, examples):
    size = pristine.stat().st_size

    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(st.lists(st.tuples(st.integers(0, size - 1), st.binary(min_size=1, max_size=64)), min_size=1, max_size=8))
    def check(patches):
        path = damaged_copy(pristine, patches, tmp_path_factory.mktemp("damaged"))
        tally.attempt("demonstration bytes", lambda: _read_everything(path), source=str(path))

    check()
