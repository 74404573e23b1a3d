"""The run folder: one new folder per run, named by UTC time, and files that stay inside it."""

from __future__ import annotations

from datetime import UTC, datetime

import pytest

from lemmo.errors import LemmoError
from lemmo.report.run import create_run


def test_each_run_gets_its_own_folder_named_by_utc_time(tmp_path):
    now = datetime(2026, 12, 13, 11, 22, 33, tzinfo=UTC)
    first, second = create_run(tmp_path, now), create_run(tmp_path, now)
    assert first.path.name == "20261213T112233Z" and second.path.name == "20261213T112233Z-1"
    written = first.write_text("notes/a.txt", "hello")
    assert written.read_text() == "hello" and written.parent.name == "notes"
    assert first.write_bytes("b.bin", b"\x00\x01").read_bytes() == b"\x00\x01"
    assert sorted(p.name for p in first.path.rglob("*")) == ["a.txt", "b.bin", "notes"]  # no temporary files left


def test_a_name_outside_the_run_folder_is_refused(tmp_path):
    run = create_run(tmp_path)
    with pytest.raises(LemmoError, match="outside the run folder"):
        run.write_text("../escape.txt", "x")
