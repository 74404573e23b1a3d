"""A usage error on the command line prints the usage and the problem and exits 2, as every typer program does;
lemmo's own errors print one line and exit 1. Neither prints a traceback."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

LEMMO = [sys.executable, "-c", "from lemmo.cli.main import run; run()"]


def lemmo(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*LEMMO, *args], capture_output=True, text=True, timeout=120, env={"COLUMNS": "120", "PATH": "/usr/bin:/bin"}
    )


@pytest.mark.parametrize(
    ("args", "problem"),
    [
        (("segment",), "Missing argument 'file'"),
        (("tactile", "eval", "--json"), "Option '--json' requires an argument"),
        (("eval", "--task", "cap", "--json", "o.json", "--ray", "extra"), "Got unexpected extra argument(s) (extra)"),
        (("scene", "random", "--goals", "many"), "Invalid value for '--goals'"),
        (("record", "--out", "d.h5", "--no-camera", "--preview", "p"), "a preview shows the camera"),
    ],
)
def test_a_usage_error_prints_the_usage_and_the_problem_and_exits_2(args, problem):
    done = lemmo(*args)
    assert done.returncode == 2, done.stderr
    assert problem in " ".join(done.stderr.split())  # rich boxes and wraps the message
    assert "Traceback" not in done.stderr + done.stdout


def test_lemmos_own_error_is_one_line_and_exits_1(tmp_path):
    done = lemmo("scene", "check", str(tmp_path / "missing.yaml"))
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.strip() == f"error: {tmp_path / 'missing.yaml'}: no such file"


def test_an_error_is_one_line_whatever_its_length_when_stderr_is_not_a_terminal(tmp_path):
    missing = tmp_path / ("a-long-folder-name-" * 8) / "scene.yaml"
    done = subprocess.run(
        [*LEMMO, "scene", "check", str(missing)],
        capture_output=True,
        text=True,
        timeout=120,
        env={"PATH": "/usr/bin", **{k: v for k, v in os.environ.items() if k == "PYTHONPATH"}},  # no COLUMNS
    )
    assert done.returncode == 1
    assert done.stderr == f"error: {missing}: no such file\n"  # not broken at 80 columns


def test_an_overlong_error_message_is_cut_saying_how_much_was_left_out():
    from lemmo.cli.main import MAX_MESSAGE_CHARS, bounded_message

    assert bounded_message("short") == "short"
    cut = bounded_message("x" * (MAX_MESSAGE_CHARS + 123))
    assert cut == "x" * MAX_MESSAGE_CHARS + "... (123 more characters)"
