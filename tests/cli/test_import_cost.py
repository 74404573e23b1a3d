"""`lemmo --help` and `lemmo --version` start fast: importing the command line and building every command imports
none of the heavy stacks; a command imports what it needs when it runs. (The time itself: bench/bench_cli.py.)"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import typer.main

HEAVY = (
    "numpy",
    "scipy",
    "pydantic",
    "h5py",
    "mujoco",
    "cv2",
    "av",
    "PIL",
    "matplotlib",
    "torch",
    "openai",
    "rosbags",
    "unified_planning",
    "rerun",
    "yaml",
    "jinja2",
)
BUILD_EVERY_COMMAND = "import typer.main; from lemmo.cli.main import app; typer.main.get_command(app)"
LEMMO = "import sys; sys.argv[0] = 'lemmo'; from lemmo.cli.main import run; run()"


# Run first: at the interpreter's exit, print which of HEAVY were imported (one JSON line on stderr).
REPORT_AT_EXIT = (
    "import atexit, json, sys\n"
    f"atexit.register(lambda: print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]), file=sys.stderr))\n"
)


def _heavy_after(code: str, *args: str) -> list[str]:
    """The heavy modules in sys.modules once `code` ran (with `args`) in a fresh interpreter, at its exit."""
    done = subprocess.run([sys.executable, "-c", REPORT_AT_EXIT + code, *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stderr.strip().splitlines()[-1])


@pytest.mark.parametrize(
    ("code", "args"),
    [("import lemmo.cli.main", ()), (BUILD_EVERY_COMMAND, ()), (LEMMO, ("--help",)), (LEMMO, ("--version",))],
    ids=["import", "build every command", "--help", "--version"],
)
def test_starting_the_command_line_imports_no_heavy_stack(code, args):
    assert _heavy_after(code, *args) == []


def test_a_command_imports_its_stack_when_it_runs():
    from lemmo.scene import default_scene_path

    assert {"numpy", "pydantic", "yaml"} <= set(_heavy_after(LEMMO, "scene", "check", str(default_scene_path("cable"))))


def _option_help(*path: str) -> dict[str, str]:
    from lemmo.cli.main import app

    command = typer.main.get_command(app)
    for name in path:
        command = command.commands[name]
    return {param.name: param.help or "" for param in command.params} | {
        f"{param.name}.default": str(param.default) for param in command.params
    }


def test_the_help_names_what_the_library_defines():
    """The values a help text spells out (so that it needs no import) are the library's."""
    from lemmo.eval.tactile import HELD_OUT_SEEDS
    from lemmo.interop.rosbag import MAPPING_NAME
    from lemmo.llm.config import ENV_TIMEOUT
    from lemmo.pddl.planner import ENGINES

    assert f"{MAPPING_NAME} inside the bag folder" in _option_help("import", "bag")["mapping"]
    assert _option_help("tactile", "eval")["seeds.default"] == ",".join(map(str, HELD_OUT_SEEDS))
    assert f"${ENV_TIMEOUT}" in _option_help("analyze")["llm_timeout"]
    assert _option_help("pddl", "plan")["engine"] == f"auto, {', '.join(ENGINES)}"
