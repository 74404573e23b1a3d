"""Entry point of the `lemmo` command. Each command module adds its commands here; the work is done by library calls.

Every module in `COMMANDS` has a `register(app)` that adds its commands (module-level functions) or its command
group (a module-level `typer.Typer` named `app`) to the root. A module imports only typer, rich and light lemmo
modules at its top; what a command needs to run (numpy, h5py, MuJoCo, the LLM client, rosbags, ...) it imports in
its body, so that `lemmo --help` and `lemmo --version` start fast (tests/cli/test_import_cost.py).
"""

from __future__ import annotations

import sys
import warnings

import typer

from lemmo import __version__
from lemmo.cli import (
    analyze,
    bag,
    demo,
    eval,
    execute,
    inspect,
    pddl,
    plan,
    record,
    robot,
    scene,
    tactile,
    task,
    view,
)
from lemmo.errors import LemmoError
from lemmo.registry import PluginWarning

# The order `lemmo --help` lists the commands in.
COMMANDS = (inspect, scene, tactile, pddl, bag, record, view, analyze, plan, execute, demo, eval, task, robot)

MAX_MESSAGE_CHARS = 4000
"""The most characters of an error message the command prints: the messages list at most `MAX_PROBLEMS` problems
(`lemmo.errors`), and this bounds what a value quoted in one of them can add."""

app = typer.Typer(
    name="lemmo",
    help="Learn a task plan for contact-rich manipulation from one multi-modal demonstration, and plan new scenes.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"lemmo {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Print the version."),
) -> None:
    """lemmo command line."""


for _module in COMMANDS:
    _module.register(app)


def run() -> None:
    """Console-script entry: usage errors print the usage and the problem and exit 2 (typer's own handling);
    lemmo's errors print in colour, without a traceback, and exit 1 (or the error's own `exit_code`: 3 when the
    link to a remote robot dropped, docs/robots.md)."""
    warnings.showwarning = _show_warning
    try:
        app()
    except LemmoError as err:
        from rich.console import Console
        from rich.markup import escape

        # soft_wrap: the line is written whole, never broken at the console's width (80 columns where stderr is a
        # file or a pipe), so that a log or a script sees the message as one line
        Console(stderr=True, soft_wrap=True).print(
            f"[bold red]error:[/bold red] {escape(bounded_message(str(err)))}", highlight=False
        )
        sys.exit(getattr(err, "exit_code", 1))


_SHOW_WARNING = warnings.showwarning


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A `PluginWarning` as one line, 'warning: ...' (a plugin skipped, named with why); others as Python shows
    them."""
    if issubclass(category, PluginWarning):
        print(f"warning: {bounded_message(str(message))}", file=file or sys.stderr)
    else:
        _SHOW_WARNING(message, category, filename, lineno, file, line)


def bounded_message(text: str, limit: int = MAX_MESSAGE_CHARS) -> str:
    """`text` cut to `limit` characters, saying how many were left out.

    Args:
        text: an error's message.
        limit: the most characters printed of it.

    Returns:
        `text`, or its first `limit` characters and '... (N more characters)'.
    """
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text) - limit} more characters)"
