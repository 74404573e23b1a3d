"""`lemmo robot ...`: the registered robots (`lemmo.robots`), the conformance suite, and serving a robot to a
planning computer (`lemmo robot serve`, the other end of `--robot remote:HOST:PORT`)."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from lemmo.robots import RobotError, get_robot, robot_names
from lemmo.tasks import DEFAULT_TASK

app = typer.Typer(
    help="Robots: list the registered ones, check one against the conformance suite, serve one to a planning computer.",
    no_args_is_help=True,
)

ROBOT_HELP = "NAME or NAME:OPTIONS of a registered robot (lemmo robot list), e.g. sim or remote:HOST:PORT."


def _scene(scene: Path | None):
    from lemmo.scene import default_scene_path, load_scene

    return load_scene(scene if scene is not None else default_scene_path(DEFAULT_TASK))


@app.command("list")
def list_cmd() -> None:
    """One line per registered robot: its name, its OPTIONS, what it is."""
    table = Table("robot", "options", "description")
    broken = []
    for name in robot_names():
        try:
            spec = get_robot(name)
        except RobotError as err:
            broken.append(name)
            table.add_row(name, "?", f"[red]{escape(str(err))}[/red]")
            continue
        table.add_row(name, escape(spec.options) or "-", escape(spec.description))
    Console(highlight=False).print(table)
    if broken:
        raise RobotError(f"registered but not loadable: {', '.join(broken)}")


@app.command("check")
def check_cmd(
    robot: str = typer.Argument(..., help=ROBOT_HELP),
    scene: Path | None = typer.Option(
        None, "--scene", help="The scene the robot stands in (YAML; default: the default task's demonstration scene)."
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of a simulator's noise."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead of a table."),
) -> None:
    """Run the conformance suite on a robot: small moves from where each hand is (docs/robots.md); exit 1 on a failure."""
    from lemmo.robots import open_robot
    from lemmo.robots.conformance import run_checks

    loaded = _scene(scene)
    with open_robot(robot, loaded, seed) as session:
        results = run_checks(session.robot, loaded)
    failed = [r for r in results if not r.passed]
    if as_json:
        typer.echo(
            json.dumps({"robot": robot, "passed": not failed, "checks": [r.__dict__ for r in results]}, indent=1)
        )
    else:
        table = Table("check", "", "what was measured")
        for r in results:
            table.add_row(r.name, "[green]pass[/green]" if r.passed else "[red]FAIL[/red]", escape(r.detail))
        console = Console(highlight=False)
        console.print(table)
        console.print(f"{robot}: {len(results) - len(failed)}/{len(results)} checks passed")
    if failed:
        raise typer.Exit(1)


@app.command("serve")
def serve_cmd(
    robot: str = typer.Option(..., "--robot", help=ROBOT_HELP + " The robot this computer drives."),
    port: int = typer.Option(..., "--port", min=1, max=65535, help="TCP port to listen on."),
    host: str = typer.Option("*", "--host", help="Interface to listen on (* for all)."),
    link_timeout_ms: float = typer.Option(
        50.0, "--link-timeout-ms", min=1.0, help="Stop a motion when the planning side is silent this long."
    ),
) -> None:
    """Serve a robot to a planning computer (`--robot remote:HOST:PORT` there); the control loop and the success
    condition run here. Ctrl-C stops."""
    from lemmo.robots import parse_robot
    from lemmo.robots.remote import serve

    spec, options = parse_robot(robot)
    console = Console(highlight=False)
    server = serve(spec, options, port, host, link_timeout_ms / 1000.0, say=console.print)
    console.print(f"serving robot '{robot}' on {host}:{port} (link timeout {link_timeout_ms:g} ms); Ctrl-C stops")
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        console.print("stopped")
