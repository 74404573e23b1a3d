"""`import_lerobot`: an exported episode comes back as the demonstration it was (values to float32, images to the
lossy video's precision, meta and tactile references exactly); a folder lemmo cannot read is named."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from typer.testing import CliRunner

from lemmo.cli.main import app
from lemmo.demonstration import load
from lemmo.interop.lerobot import LeRobotError, import_lerobot

runner = CliRunner()


def test_an_exported_demonstration_round_trips(tiny, tmp_path):
    demo, _, root = tiny
    import_lerobot(root, None, tmp_path / "back.h5", images="lossless")  # the mapping the export wrote
    with load(tmp_path / "back.h5") as back:
        assert {s.path for s in back.streams.all()} == {s.path for s in demo.streams.all()}
        for stream in demo.streams.all():
            again = back.streams.get(stream.path)
            np.testing.assert_allclose(again.t_s, stream.t_s, atol=1e-5)
            for key, value in stream.arrays().items():
                got = np.asarray(getattr(again, key)[:])
                if key == "frames":
                    assert got.shape == value.shape
                    assert np.abs(got.astype(int) - value).mean() < 3.0
                else:
                    np.testing.assert_allclose(got, value, rtol=1e-6, atol=1e-6)
        np.testing.assert_array_equal(back.tactile["leader/left"].reference, demo.tactile["leader/left"].reference)
        assert back.wrench["leader"].frame == "leader_wrist"
        assert back.meta.cameras == demo.meta.cameras and back.meta.task_description == "mount the cable"


def test_a_mapping_picks_named_values_of_a_foreign_feature(tiny, tmp_path):
    _, _, root = tiny
    mapping = tmp_path / "map.yaml"
    mapping.write_text(
        "task: cable\nstreams:\n"
        "  gripper/leader: {feature: observation.ee_pose.leader, names: [x_m, x_m]}\n"
        "  tactile/leader/left: {feature: observation.images.tactile_leader_left, channels: 1}\n"
    )
    import_lerobot(root, mapping, tmp_path / "back.h5", images="raw")
    with load(tmp_path / "back.h5") as back:
        assert back.meta.rates_hz == {"gripper/leader": 20.0, "tactile/leader/left": 20.0}
        np.testing.assert_array_equal(back.gripper["leader"].width_m, back.gripper["leader"].command_width_m)
        assert back.tactile["leader/left"].frames.shape[1:] == (32, 48)


def _copy(root, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(root, copy)
    return copy


def test_a_folder_without_info_or_with_another_version_is_named(tiny, tmp_path):
    _, _, root = tiny
    copy = _copy(root, tmp_path)
    info = json.loads((copy / "meta/info.json").read_text())
    (copy / "meta/info.json").write_text(json.dumps(info | {"codebase_version": "v2.1"}))
    with pytest.raises(
        LeRobotError, match=r"copy/meta/info.json: codebase_version: unknown version 'v2.1'; this lemmo reads 'v3.0'"
    ):
        import_lerobot(copy, None, tmp_path / "x.h5")
    (copy / "meta/info.json").unlink()
    with pytest.raises(
        LeRobotError, match=r"copy/meta/info.json: missing; expected the info record of a LeRobotDataset v3.0"
    ):
        import_lerobot(copy, None, tmp_path / "x.h5")
    assert not (tmp_path / "x.h5").exists()


def test_a_video_that_cannot_be_decoded_or_a_feature_that_is_not_there_is_named(tiny, tmp_path):
    _, _, root = tiny
    copy = _copy(root, tmp_path)
    video = copy / "videos/observation.images.top/chunk-000/file-000.mp4"
    video.write_bytes(b"\x00" * 64)
    with pytest.raises(LeRobotError, match=r"file-000.mp4: cannot be decoded"):
        import_lerobot(copy, None, tmp_path / "x.h5")
    mapping = tmp_path / "map.yaml"
    mapping.write_text("streams:\n  wrench/leader: {feature: observation.force}\n")
    with pytest.raises(
        LeRobotError, match=r"info.json: features: no feature 'observation.force' \(mapped to wrench/leader\)"
    ):
        import_lerobot(copy, mapping, tmp_path / "x.h5")
    assert [p.name for p in tmp_path.iterdir() if p.suffix == ".h5" or p.name.startswith(".x")] == []


def test_export_then_import_on_the_command_line(tiny, tmp_path):
    _, path, _ = tiny
    result = runner.invoke(app, ["export", "lerobot", str(path), "--out", str(tmp_path / "ds"), "--no-events"])
    assert result.exit_code == 0, result.output
    assert "1 episode, 30 frames at 20 fps; 2 videos" in result.output
    result = runner.invoke(app, ["import", "lerobot", str(tmp_path / "ds"), "--out", str(tmp_path / "back.h5")])
    assert result.exit_code == 0, result.output
    assert "episode 0, 30 frames" in result.output


# A data set is input lemmo did not write: it reads nothing outside DIR, allocates nothing it merely claims, names
# every wrong type, and never puts a file lemmo cannot load where a good one was.

TOP = "videos/observation.images.top/chunk-000/file-000.mp4"
REFERENCE = "meta/lemmo_references/observation.images.tactile_leader_left.png"


def _edit_info(copy, change):
    info = json.loads((copy / "meta/info.json").read_text())
    change(info)
    (copy / "meta/info.json").write_text(json.dumps(info))


def _edit_parquet(path, change):
    import pyarrow.parquet as pq

    pq.write_table(change(pq.read_table(path)), path)


def _set_column(table, name, values):
    import pyarrow as pa

    return table.set_column(table.column_names.index(name), name, pa.array(values))


def _edit_mapping(copy, old, new):
    mapping = copy / "meta/lemmo_mapping.yaml"
    mapping.write_text(mapping.read_text().replace(old, new))


@pytest.fixture(scope="module")
def good(tiny, tmp_path_factory):
    """(a folder with good copies of the export's files, the bytes of the export imported)."""
    _, _, root = tiny
    folder = tmp_path_factory.mktemp("good")
    shutil.copytree(root, folder / "outside")
    import_lerobot(root, None, folder / "good.h5", images="raw")
    return folder / "outside", (folder / "good.h5").read_bytes()


@pytest.fixture
def hostile(tiny, good, tmp_path):
    """(a copy of the export to damage, a folder outside it with good copies of its files, a good import at out)."""
    _, _, root = tiny
    outside, imported = good
    out = tmp_path / "good.h5"
    out.write_bytes(imported)
    return _copy(root, tmp_path), outside, out


def _refused(copy, out, says):
    """The import is refused with a one-line error matching `says`, and the good file at `out` is as it was."""
    before = out.read_bytes()
    with pytest.raises(LeRobotError, match=says) as err:
        import_lerobot(copy, None, out, images="raw")
    assert "\n" not in str(err.value) and len(str(err.value)) < 2000
    assert out.read_bytes() == before
    assert [p.name for p in out.parent.iterdir() if p.name.startswith(".")] == []
    return err.value


PATHS_OUT = {
    "data_path absolute": lambda c, o: _edit_info(
        c, lambda i: i.update(data_path=str(o / "data/chunk-000/file-000.parquet"))
    ),
    "data_path with ..": lambda c, o: _edit_info(
        c, lambda i: i.update(data_path="../outside/data/chunk-000/file-000.parquet")
    ),
    "video_path with ..": lambda c, o: _edit_info(c, lambda i: i.update(video_path="../outside/" + TOP)),
    "data file a symlink out": lambda c, o: (
        (c / "data/chunk-000/file-000.parquet").unlink(),
        (c / "data/chunk-000/file-000.parquet").symlink_to(o / "data/chunk-000/file-000.parquet"),
    ),
    "video a symlink out": lambda c, o: ((c / TOP).unlink(), (c / TOP).symlink_to(o / TOP)),
    "videos folder a symlink out": lambda c, o: (shutil.rmtree(c / "videos"), (c / "videos").symlink_to(o / "videos")),
    "episodes a symlink out": lambda c, o: (
        (c / "meta/episodes/chunk-000/file-000.parquet").unlink(),
        (c / "meta/episodes/chunk-000/file-000.parquet").symlink_to(o / "meta/episodes/chunk-000/file-000.parquet"),
    ),
    "meta record a symlink out": lambda c, o: (
        (c / "meta/lemmo_meta.json").unlink(),
        (c / "meta/lemmo_meta.json").symlink_to(o / "meta/lemmo_meta.json"),
    ),
    "mapping a symlink out": lambda c, o: (
        (c / "meta/lemmo_mapping.yaml").unlink(),
        (c / "meta/lemmo_mapping.yaml").symlink_to(o / "meta/lemmo_mapping.yaml"),
    ),
    "reference with ..": lambda c, o: _edit_mapping(c, f"reference: {REFERENCE}", f"reference: ../outside/{REFERENCE}"),
    "reference absolute": lambda c, o: _edit_mapping(c, f"reference: {REFERENCE}", f"reference: {o / REFERENCE}"),
    "reference a symlink out": lambda c, o: ((c / REFERENCE).unlink(), (c / REFERENCE).symlink_to(o / REFERENCE)),
}


@pytest.mark.parametrize("case", sorted(PATHS_OUT))
def test_nothing_outside_the_folder_is_read(hostile, case):
    copy, outside, out = hostile
    PATHS_OUT[case](copy, outside)  # each points at a good copy of the file outside: it would import if read
    _refused(copy, out, r"leads out of the data set|outside the data set")


def test_a_feature_key_that_leads_out_of_the_folder_through_video_path_is_refused(hostile):
    copy, outside, out = hostile
    key = "../../outside/videos/observation.images.top"
    old = "observation.images.top"
    _edit_info(copy, lambda i: i["features"].update({key: i["features"].pop(old)}))
    _edit_parquet(
        copy / "meta/episodes/chunk-000/file-000.parquet",
        lambda t: t.rename_columns([c.replace(f"videos/{old}/", f"videos/{key}/") for c in t.column_names]),
    )
    _edit_mapping(copy, f"feature: {old}\n", f"feature: '{key}'\n")
    _refused(copy, out, r"video_path: '.*\.\./outside/videos/observation.images.top/chunk-000.*' leads out")


def test_a_path_template_that_would_build_a_huge_string_is_refused_before_it_is_filled(hostile):
    copy, _, out = hostile
    _edit_info(copy, lambda i: i.update(data_path="data/{chunk_index:>1500000000}"))
    _refused(copy, out, r"info.json: data_path: .* formats \{chunk_index\} as '>1500000000'")


def test_rows_are_counted_from_the_footer_before_they_are_read(hostile, monkeypatch):
    copy, _, out = hostile
    monkeypatch.setattr("lemmo.interop.lerobot.importer.MAX_SAMPLES", 29)  # the episode has 30 frames
    _refused(copy, out, r"file-000.parquet: claims 30 rows in the row groups that may hold episode 0; .* at most 29")


def test_column_bytes_are_counted_from_the_footer_before_they_are_read(hostile, monkeypatch):
    copy, _, out = hostile
    monkeypatch.setattr("lemmo.interop.lerobot.importer.MAX_TABLE_BYTES", 1000)
    _refused(copy, out, r"file-000.parquet: its columns claim \d+ bytes; an import reads at most 1000")


def test_only_the_row_groups_that_may_hold_the_episode_are_read(hostile, tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    copy, _, out = hostile
    data = copy / "data/chunk-000/file-000.parquet"
    table = pq.read_table(data)
    other = _set_column(table, "episode_index", np.ones(table.num_rows, np.int64))
    pq.write_table(pa.concat_tables([other] * 10 + [table]), data, row_group_size=table.num_rows)
    import_lerobot(copy, None, tmp_path / "back.h5", images="raw")
    with load(tmp_path / "back.h5") as back, load(out) as good:
        np.testing.assert_array_equal(back.wrench["leader"].wrench, good.wrench["leader"].wrench)


def test_a_video_whose_frames_are_over_the_frame_limits_is_refused_from_its_header(hostile):
    from lemmo.interop.lerobot.mp4 import Mp4Writer

    copy, _, out = hostile
    (copy / TOP).unlink()
    writer = Mp4Writer(copy / TOP, 20.0, 8200, 16)
    for _ in range(2):
        writer.append(np.zeros((16, 8200, 3), np.uint8))
    writer.close()
    _refused(copy, out, r"file-000.mp4: its header claims frames of 16x8200 px; a frame side has at most 8192 px")


def test_a_tactile_video_of_another_size_than_its_reference_is_refused_before_it_is_written(hostile):
    from lemmo.interop.lerobot.mp4 import Mp4Writer

    copy, _, out = hostile
    video = copy / "videos/observation.images.tactile_leader_left/chunk-000/file-000.mp4"
    video.unlink()
    writer = Mp4Writer(video, 20.0, 2, 2)
    for _ in range(30):
        writer.append(np.zeros((2, 2, 3), np.uint8))
    writer.close()
    _refused(copy, out, r"observation.images.tactile_leader_left.png: 48x32 px; expected the video's frames, 2x2 px")


def test_frames_are_written_a_bounded_block_at_a_time(hostile, monkeypatch, tmp_path):
    from lemmo.demonstration import DemonstrationWriter

    copy, _, _ = hostile
    blocks = []
    extend = DemonstrationWriter.extend
    monkeypatch.setattr("lemmo.interop.lerobot.importer.FRAME_BLOCK_BYTES", 32 * 48 * 3 * 5)
    monkeypatch.setattr(
        DemonstrationWriter,
        "extend",
        lambda self, path, t_s, **v: (blocks.append(len(t_s)), extend(self, path, t_s, **v)),
    )
    import_lerobot(copy, None, tmp_path / "back.h5", images="raw")
    # RGB camera frames 5 a block, grey tactile frames 15, the three vector features whole
    assert sorted(blocks) == sorted([5] * 6 + [15] * 2 + [30] * 3)


WRONG_TYPES = {
    "fps NaN": (lambda c: _edit_info(c, lambda i: i.update(fps=float("nan"))), r"info.json: fps: .* got nan"),
    "fps a string": (lambda c: _edit_info(c, lambda i: i.update(fps="20")), r"info.json: fps: .* got '20'"),
    "shape a string": (
        lambda c: _edit_info(c, lambda i: i["features"]["observation.wrench.leader"].update(shape="abc")),
        r"info.json: features.observation.wrench.leader.shape: expected a list of positive integers",
    ),
    "data_path a number": (
        lambda c: _edit_info(c, lambda i: i.update(data_path=5)),
        r"info.json: data_path: expected a path template \(a string\), got 5",
    ),
    "chunk_index a string": (
        lambda c: _edit_parquet(
            c / "meta/episodes/chunk-000/file-000.parquet", lambda t: _set_column(t, "data/chunk_index", ["a"])
        ),
        r"episodes/chunk-000/file-000.parquet: column 'data/chunk_index': 'a' for episode 0; expected an index",
    ),
    "from_timestamp a string": (
        lambda c: _edit_parquet(
            c / "meta/episodes/chunk-000/file-000.parquet",
            lambda t: _set_column(t, "videos/observation.images.top/from_timestamp", ["a"]),
        ),
        r"column 'videos/observation.images.top/from_timestamp': 'a' for episode 0; expected seconds",
    ),
    "episode_index strings": (
        lambda c: _edit_parquet(
            c / "data/chunk-000/file-000.parquet", lambda t: _set_column(t, "episode_index", ["0"] * t.num_rows)
        ),
        r"data/chunk-000/file-000.parquet: column 'episode_index': string values; expected integers",
    ),
    "timestamp strings": (
        lambda c: _edit_parquet(
            c / "data/chunk-000/file-000.parquet", lambda t: _set_column(t, "timestamp", ["0.1"] * t.num_rows)
        ),
        r"file-000.parquet: column 'timestamp': string values; expected seconds",
    ),
    "feature strings": (
        lambda c: _edit_parquet(
            c / "data/chunk-000/file-000.parquet",
            lambda t: _set_column(t, "observation.wrench.leader", ["x"] * t.num_rows),
        ),
        r"file-000.parquet: column 'observation.wrench.leader': string values; expected numbers \(6 a row\)",
    ),
    "feature rows of unequal length": (
        lambda c: _edit_parquet(
            c / "data/chunk-000/file-000.parquet",
            lambda t: _set_column(t, "observation.wrench.leader", [[1.0] * (6 + k % 2) for k in range(t.num_rows)]),
        ),
        r"column 'observation.wrench.leader': rows of other than 6 values",
    ),
    "t_start_s a string": (
        lambda c: (c / "meta/lemmo_meta.json").write_text(
            json.dumps(json.loads((c / "meta/lemmo_meta.json").read_text()) | {"t_start_s": "1e5"})
        ),
        r"lemmo_meta.json: t_start_s: expected seconds, got '1e5'",
    ),
    "reference not a PNG": (
        lambda c: (c / REFERENCE).write_bytes(b"GIF89a" + bytes(100)),
        r"tactile_leader_left.png: not a PNG image",
    ),
}


@pytest.mark.parametrize("case", sorted(WRONG_TYPES))
def test_a_field_of_the_wrong_type_is_one_line_naming_file_and_field(hostile, case):
    copy, _, out = hostile
    damage, says = WRONG_TYPES[case]
    damage(copy)
    _refused(copy, out, says)


def test_a_parquet_file_whose_values_are_damaged_is_named(hostile):
    copy, _, out = hostile
    episodes = copy / "meta/episodes/chunk-000/file-000.parquet"
    data = bytearray(episodes.read_bytes())
    data[121] = 0x80  # found by the fuzzing: a string value no longer UTF-8, which the footer does not show
    episodes.write_bytes(bytes(data))
    _refused(copy, out, r"episodes/chunk-000/file-000.parquet: not a readable parquet file: .*utf-8")


def test_a_demonstration_lemmo_cannot_load_never_replaces_a_good_file(hostile):
    copy, _, out = hostile
    # timestamps 3000 x apart: every check of the data set passes, the demonstration spans 4350 s (at most 3600)
    _edit_parquet(
        copy / "data/chunk-000/file-000.parquet",
        lambda t: _set_column(t, "timestamp", np.asarray(t["timestamp"].to_numpy(), np.float64) * 3000),
    )
    _refused(copy, out, r"copy: makes no demonstration lemmo can load: .*good.h5: .*a stream lasts at most 3600 s")
