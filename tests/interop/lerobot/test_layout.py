"""`layout`: a path a data set names stays inside its folder, a path template fills in only its own fields, and
info.json's fields have the types a reader relies on; each refusal is one line naming the file and the field."""

from __future__ import annotations

import json

import pytest

from lemmo.interop.lerobot import LeRobotError
from lemmo.interop.lerobot.layout import fill, inside, read_info


@pytest.fixture
def folder(tmp_path):
    root = tmp_path / "ds"
    (root / "data").mkdir(parents=True)
    (root / "data" / "file.parquet").write_bytes(b"x")
    (tmp_path / "outside.parquet").write_bytes(b"x")
    return root


def test_a_relative_path_inside_the_folder_is_taken(folder):
    assert inside(folder, "data/file.parquet", folder / "meta/info.json", "data_path") == folder / "data/file.parquet"
    (folder / "data" / "link.parquet").symlink_to(folder / "data" / "file.parquet")
    assert inside(folder, "data/link.parquet", folder, "data_path").is_file()  # a symlink within the folder


@pytest.mark.parametrize(
    "relative",
    ["/etc/passwd", "../outside.parquet", "data/../../outside.parquet", "data\\..\\..\\x", "", "a\x00b", 5, None],
)
def test_a_path_that_leads_out_or_is_no_path_is_refused(folder, relative):
    with pytest.raises(LeRobotError, match=r"info.json: data_path: ") as err:
        inside(folder, relative, folder / "meta/info.json", "data_path")
    assert "\n" not in str(err.value)


def test_a_symlink_out_of_the_folder_is_refused(folder, tmp_path):
    (folder / "data" / "out.parquet").symlink_to(tmp_path / "outside.parquet")
    (folder / "away").symlink_to(tmp_path)
    with pytest.raises(LeRobotError, match=r"out.parquet: data_path: a symlink to .*outside.parquet, outside the"):
        inside(folder, "data/out.parquet", folder, "data_path")
    with pytest.raises(LeRobotError, match=r"outside the data set"):
        inside(folder, "away/outside.parquet", folder, "data_path")


def test_a_template_fills_in_its_fields_with_lerobots_widths():
    template = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
    got = fill(template, "info.json", "video_path", video_key="observation.images.top", chunk_index=1, file_index=12)
    assert got == "videos/observation.images.top/chunk-001/file-012.mp4"


@pytest.mark.parametrize(
    ("template", "says"),
    [
        ("data/{chunk_index:>1500000000}", r"formats \{chunk_index\} as '>1500000000'"),  # a 1.5 GB string
        ("data/{chunk_index:01500000000d}", r"formats \{chunk_index\}"),
        ("{chunk_index.__class__.__mro__}", r"asks for \{chunk_index.__class__.__mro__\}"),
        ("{video_key:03d}", r"formats \{video_key\}"),
        ("{chunk_index!r}", r"asks for"),
        ("{0}", r"asks for \{0\}"),
        ("{}", r"asks for \{\}"),
        ("{chunk_index", r"is not a path template"),
        (5, r"expected a path template \(a string\), got 5"),
        ("x" * 5000, r"expected a path template"),
    ],
)
def test_a_template_asking_for_anything_else_is_refused(template, says):
    with pytest.raises(LeRobotError, match=r"^info.json: video_path: " + f".*{says}"):
        fill(template, "info.json", "video_path", video_key="top", chunk_index=0, file_index=0)


INFO = {"codebase_version": "v3.0", "fps": 20, "features": {"x": {"dtype": "float32", "shape": [2], "names": None}}}


@pytest.mark.parametrize(
    ("change", "says"),
    [
        ({"fps": float("nan")}, r"fps: expected a positive number of at most 100000, got nan"),
        ({"fps": float("inf")}, r"fps: .* got inf"),
        ({"fps": 1e12}, r"fps: .* got 1000000000000.0"),
        ({"fps": "20"}, r"fps: .* got '20'"),
        ({"fps": 10**400}, r"fps: .* got 1000"),
        ({"features": {"x": {"dtype": "float32", "shape": "abc"}}}, r"features.x.shape: expected a list of positive"),
        ({"features": {"x": {"dtype": "float32", "shape": [1e30]}}}, r"features.x.shape: "),
        ({"features": {"x": {"dtype": "float32", "shape": [True]}}}, r"features.x.shape: "),
        ({"features": {"x": {"dtype": 5, "shape": [2]}}}, r"features.x.dtype: expected a type name"),
        ({"features": {"x": {"dtype": "float32", "shape": [2], "names": 5}}}, r"features.x.names: expected a list"),
        ({"features": {"a\nb": {"dtype": 5, "shape": [2]}}}, r"features.'a\\nb'.dtype"),
    ],
)
def test_info_fields_of_the_wrong_type_or_out_of_range_are_named(tmp_path, change, says):
    (tmp_path / "meta").mkdir()
    (tmp_path / "meta/info.json").write_text(json.dumps(INFO | change))
    with pytest.raises(LeRobotError, match=r"meta/info.json: " + says) as err:
        read_info(tmp_path)
    assert "\n" not in str(err.value)


def test_an_info_record_too_large_or_too_deep_is_named(tmp_path, monkeypatch):
    (tmp_path / "meta").mkdir()
    (tmp_path / "meta/info.json").write_text("[" * 100_000)
    with pytest.raises(LeRobotError, match=r"info.json: not valid JSON: nested too deep"):
        read_info(tmp_path)
    monkeypatch.setattr("lemmo.interop.lerobot.layout.MAX_METADATA_BYTES", 1000)
    (tmp_path / "meta/info.json").write_text(json.dumps(INFO | {"pad": "x" * 2000}))
    with pytest.raises(LeRobotError, match=r"info.json: \d+ bytes; .* has at most 1000"):
        read_info(tmp_path)


def test_an_info_json_that_is_a_symlink_out_is_refused(tmp_path):
    root = tmp_path / "ds"
    (root / "meta").mkdir(parents=True)
    (tmp_path / "info.json").write_text(json.dumps(INFO))
    (root / "meta/info.json").symlink_to(tmp_path / "info.json")
    with pytest.raises(LeRobotError, match=r"a symlink to .*info.json, outside the data set"):
        read_info(root)
