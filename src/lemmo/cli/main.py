"""Entry point of the `lemmo` command. Each stage adds its commands here; the work is done by library calls."""

from __future__ import annotations

import sys

import typer
from rich.console import Console
from rich.markup import escape

from lemmo import __version__
from lemmo.errors import LemmoError

app = typer.Typer(
    name="lemmo",
    help="Learn a task plan for contact-rich manipulation from one multi-modal demonstration, and plan new scenes.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)
err_console = Console(stderr=True)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"lemmo {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Print the version."),
) -> None:
    """lemmo command line."""


from lemmo.cli import analyze as _analyze  # noqa: E402
from lemmo.cli import bag as _bag  # noqa: E402
from lemmo.cli import demo as _demo  # noqa: E402
from lemmo.cli import eval as _eval  # noqa: E402
from lemmo.cli import execute as _execute  # noqa: E402
from lemmo.cli import inspect as _inspect  # noqa: E402
from lemmo.cli import lerobot as _lerobot  # noqa: E402
from lemmo.cli import pddl as _pddl  # noqa: E402
from lemmo.cli import plan as _plan  # noqa: E402
from lemmo.cli import record as _record  # noqa: E402
from lemmo.cli import robot as _robot  # noqa: E402
from lemmo.cli import scene as _scene  # noqa: E402
from lemmo.cli import tactile as _tactile  # noqa: E402
from lemmo.cli import task as _task  # noqa: E402
from lemmo.cli import view as _view  # noqa: E402

_inspect.register(app)
app.add_typer(_scene.app, name="scene")
_tactile.register(app)
app.add_typer(_tactile.app, name="tactile")
app.add_typer(_pddl.app, name="pddl")
_bag.register(app)
_lerobot.register(_bag.import_app, _bag.export_app)
_record.register(app)
_view.register(app)
_analyze.register(app)
_plan.register(app)
_execute.register(app)
_demo.register(app)
_eval.register(app)
app.add_typer(_task.app, name="task")
app.add_typer(_robot.app, name="robot")


def run() -> None:
    """Console-script entry: usage errors print the usage and the problem and exit 2 (typer's own handling);
    lemmo's errors print in colour, without a traceback, and exit 1 (or the error's own `exit_code`: 3 when the
    link to a remote robot dropped, docs/robots.md)."""
    try:
        app()
    except LemmoError as err:
        err_console.print(f"[bold red]error:[/bold red] {escape(str(err))}", highlight=False)
        sys.exit(getattr(err, "exit_code", 1))
