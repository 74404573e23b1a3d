"""A seed is a non-negative integer: every command that takes `--seed` (or `--seeds`) refuses a negative one as a
usage error (exit 2, naming the option), before anything runs."""

from __future__ import annotations

import typer
from typer.testing import CliRunner

from lemmo.cli.main import app


def _commands(command, path=()):
    if hasattr(command, "commands"):
        for name, sub in command.commands.items():
            yield from _commands(sub, (*path, name))
    else:
        yield path, command


def _seed_options() -> list[tuple[tuple[str, ...], str]]:
    found = []
    for path, command in _commands(typer.main.get_command(app)):
        found += [(path, param.opts[0]) for param in command.params if param.name in ("seed", "seeds")]
    return found


def test_the_commands_that_take_a_seed_are_found():
    found = {" ".join(path) for path, _ in _seed_options()}
    assert {"record", "execute", "demo", "eval", "scene random", "tactile eval"} <= found


def test_a_negative_seed_is_a_usage_error_on_every_command_that_takes_one():
    runner = CliRunner()
    for path, option in _seed_options():
        done = runner.invoke(app, [*path, option, "-1"])
        said = " ".join(done.output.split())
        assert done.exit_code == 2, (path, done.output)
        assert option in said and ("greater than or equal to 0" in said or ">= 0" in said), (path, said)
