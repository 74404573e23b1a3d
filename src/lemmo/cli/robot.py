"""`lemmo robot ...`: the registered robots (`lemmo.robots`), the conformance suite, serving a robot to a
planning computer (`lemmo robot serve`, the other end of `--robot remote:HOST:PORT`), and the simulator behind a
rosbridge (`lemmo robot serve-rosbridge-sim`, the other end of `--robot ros2:CONFIG.yaml` without a robot)."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from lemmo.robots import RobotError, get_robot, robot_names

app = typer.Typer(
    help="Robots: list the registered ones, check one against the conformance suite, serve one to a planning computer, "
    "simulate a ROS 2 robot behind rosbridge.",
    no_args_is_help=True,
)

ROBOT_HELP = "NAME or NAME:OPTIONS of a registered robot (lemmo robot list), e.g. sim or remote:HOST:PORT."


def _scene(scene: Path | None):
    from lemmo.registry import default_task
    from lemmo.scene import default_scene_path, load_scene

    return load_scene(scene if scene is not None else default_scene_path(default_task()))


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


@app.command("keygen")
def keygen_cmd(
    directory: Path = typer.Argument(..., help="Folder for the keys (made if missing)."),
    force: bool = typer.Option(False, "--force", help="Replace keys already there (their clients are then refused)."),
) -> None:
    """Write the CURVE keys of a served robot: a server and a client key pair, readable by you only
    (docs/bad_input.md#security). Serve with `--keys DIR`; copy `client.key_secret` and `server.key` to the planning
    computer and give it `--robot remote:HOST:PORT,DIR`."""
    from lemmo.robots.remote.keys import generate

    written = generate(directory, force)
    typer.echo(f"wrote {', '.join(path.name for path in written)} to {directory}")
    typer.echo(
        f"robot's computer: lemmo robot serve --keys {directory} ...; planning computer: copy "
        f"{directory}/client.key_secret and {directory}/server.key into a folder KEYS of its own (mode 600) and "
        "use --robot remote:HOST:PORT,KEYS"
    )


@app.command("serve")
def serve_cmd(
    robot: str = typer.Option(..., "--robot", help=ROBOT_HELP + " The robot this computer drives."),
    port: int = typer.Option(..., "--port", min=1, max=65535, help="TCP port to listen on."),
    host: str = typer.Option(
        "127.0.0.1",
        "--host",
        help="Interface to listen on: loopback by default; another (an address, or * for all) needs --keys or "
        "--insecure, and is named in a warning.",
    ),
    keys: Path | None = typer.Option(
        None, "--keys", help="Folder from `lemmo robot keygen`: only the holder of its client key is served."
    ),
    insecure: bool = typer.Option(
        False, "--insecure", help="Listen beyond loopback without keys: anyone who reaches the port commands the robot."
    ),
    link_timeout_ms: float = typer.Option(
        50.0,
        "--link-timeout-ms",
        min=1.0,
        max=60_000.0,
        help="Stop a motion when the planning side is silent this long.",
    ),
) -> None:
    """Serve a robot to a planning computer (`--robot remote:HOST:PORT[,KEYS_DIR]` there); the control loop and the
    success condition run here. Ctrl-C (or SIGTERM) stops."""
    import signal

    from lemmo.robots import parse_robot
    from lemmo.robots.remote import serve

    spec, options = parse_robot(robot)
    console = Console(highlight=False, soft_wrap=True)  # one line per note, whatever the terminal's width

    def say(line: str) -> None:
        console.print(escape(line))  # what a client sends is text, never markup

    server = serve(spec, options, port, host, link_timeout_ms / 1000.0, say, keys, insecure)
    auth = f"clients need the keys of {keys}" if keys is not None else "no keys"
    say(f"serving robot '{robot}' on {host}:{port} ({auth}; link timeout {link_timeout_ms:g} ms); Ctrl-C stops")
    signal.signal(signal.SIGTERM, _interrupt)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        say("stopped")


@app.command("serve-rosbridge-sim")
def serve_rosbridge_sim_cmd(
    config: Path = typer.Argument(..., help="The ros2 robot's YAML (e.g. lemmo/robots/ros2/fr3.yaml)."),
    scene: Path | None = typer.Option(
        None, "--scene", help="The scene to simulate (YAML; default: the default task's demonstration scene)."
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the simulated sensors' noise."),
    real_time_factor: float = typer.Option(
        1.0, "--real-time-factor", min=0.01, help="Simulated seconds per wall-clock second (at most)."
    ),
    host: str | None = typer.Option(
        None, "--host", help="Interface to listen on (default: the file's rosbridge.host)."
    ),
    port: int | None = typer.Option(
        None, "--port", min=0, max=65535, help="Port to listen on (default: the file's rosbridge.port)."
    ),
) -> None:
    """Play the robot side of a ros2 configuration with the simulator: a rosbridge whose topics and actions move
    the scene's simulated world, so that `--robot ros2:CONFIG.yaml` runs without a robot (docs/robots.md).
    Ctrl-C (or SIGTERM) stops and prints the world's outcome."""
    import signal

    from lemmo.robots.ros2.config import load_config
    from lemmo.sim.rosbridge import SimRosbridge

    loaded = load_config(config)
    console = Console(highlight=False)
    bridge = SimRosbridge(
        loaded,
        _scene(scene),
        seed,
        real_time_factor,
        host if host is not None else loaded.rosbridge.host,
        port if port is not None else loaded.rosbridge.port,
        say=lambda message: console.print(escape(message)),
    )
    arms = ", ".join(f"{name} (hand {arm.hand.name})" for name, arm in bridge.arms.items())
    console.print(
        f"simulated rosbridge for {escape(str(config))} on ws://{bridge.server.host}:{bridge.port}: {arms}, "
        f"{real_time_factor:g}x real time; Ctrl-C stops"
    )
    signal.signal(signal.SIGTERM, _interrupt)
    bridge.start()
    try:
        while bridge.error is None:
            bridge.wait(1.0)
    except KeyboardInterrupt:
        pass
    finally:
        outcome = bridge.outcome()
        bridge.close()
    console.print(f"stopped at t = {bridge.t_s:.2f} s simulated; outcome: {escape(json.dumps(outcome.to_dict()))}")
    if bridge.error is not None:
        raise RobotError(f"the simulation stopped: {bridge.error}")


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def register(main: typer.Typer) -> None:
    """Add the `robot` group to the main app."""
    main.add_typer(app, name="robot")
