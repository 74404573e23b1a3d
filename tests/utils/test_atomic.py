"""Atomic writes: the final file is either the old one or the complete new one."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import textwrap

import pytest

from lemmo.utils.atomic import TEMP_SUFFIX, atomic_dir, atomic_path, write_text_atomic


def test_success_replaces_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "plan.json"
    target.write_text("old")
    write_text_atomic(target, "new")
    assert target.read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["plan.json"]


def test_failure_keeps_the_old_file(tmp_path):
    target = tmp_path / "plan.json"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("crash")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["plan.json"]


def test_parent_folders_are_created(tmp_path):
    assert write_text_atomic(tmp_path / "a" / "b" / "c.txt", "x").read_text() == "x"


def test_the_output_has_the_mode_of_a_plainly_created_file(tmp_path):
    old = os.umask(0o027)
    try:
        write_text_atomic(tmp_path / "plan.json", "x")
        plain = tmp_path / "plain.txt"
        plain.write_text("x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "plan.json").stat().st_mode) == 0o640 == stat.S_IMODE(plain.stat().st_mode)


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_temporary_files_of_dead_processes_are_removed_by_the_next_write(tmp_path):
    target = tmp_path / "demo.h5"
    stale = tmp_path / f".demo.h5.{_dead_pid()}.0123abcd{TEMP_SUFFIX}"
    stale.write_bytes(b"half a recording")
    alive = tmp_path / f".demo.h5.{os.getpid()}.89abcdef{TEMP_SUFFIX}"  # this process: still writing it
    alive.write_bytes(b"in progress")
    other = tmp_path / f".other.h5.{_dead_pid()}.0123abcd{TEMP_SUFFIX}"  # another output's: left to its next write
    other.write_bytes(b"x")
    write_text_atomic(target, "new")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["demo.h5", alive.name, other.name])


def test_sigterm_during_a_write_removes_the_temporary_file(tmp_path):
    script = textwrap.dedent(
        f"""
        import sys, time
        from lemmo.utils.atomic import atomic_path
        with atomic_path({str(tmp_path / "big.h5")!r}) as tmp:
            tmp.write_bytes(b"x" * 1000)
            print("writing", flush=True)
            time.sleep(60)
        """
    )
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "writing"
    child.send_signal(signal.SIGTERM)
    assert child.wait(timeout=30) == -signal.SIGTERM
    assert list(tmp_path.iterdir()) == []


def test_an_error_while_closing_keeps_the_old_file(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")

    class FailingClose:
        def __init__(self, path):
            self.fh = open(path, "w")  # noqa: SIM115 - closed below, then fails as a full disk would

        def close(self):
            self.fh.close()
            raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space left"):
        with atomic_path(target) as tmp:
            out = FailingClose(tmp)
            out.fh.write("half")
            out.close()
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_a_folder_appears_only_when_complete_and_stale_folders_are_removed(tmp_path):
    target = tmp_path / "bag"
    stale = tmp_path / f".bag.{_dead_pid()}.0123abcd{TEMP_SUFFIX}"
    (stale / "inner").mkdir(parents=True)
    with pytest.raises(RuntimeError):
        with atomic_dir(target) as tmp:
            (tmp / "part.mcap").write_bytes(b"half")
            raise RuntimeError("export failed")
    assert list(tmp_path.iterdir()) == []  # the failed folder and the stale one are gone
    with atomic_dir(target) as tmp:
        (tmp / "bag.mcap").write_bytes(b"whole")
    assert [p.name for p in tmp_path.iterdir()] == ["bag"] and (target / "bag.mcap").read_bytes() == b"whole"
