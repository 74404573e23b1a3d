"""`lemmo view FILE.h5 | RUN_DIR`: a demonstration or an execution run in Rerun (a spawned viewer, or an .rrd file
with --save)."""

from __future__ import annotations

from pathlib import Path

import typer

from lemmo.errors import LemmoError


def view(
    path: Path = typer.Argument(..., help="A demonstration file (.h5) or a run folder (runs/<id>/)."),
    events: bool = typer.Option(
        False,
        "--events",
        help="Demonstration: run the tactile segmentation and show its events (a run shows its segmentation.json).",
    ),
    markers: bool = typer.Option(True, "--markers/--no-markers", help="Marker arrows on tactile images."),
    demonstration: bool = typer.Option(
        True, "--demonstration/--no-demonstration", help="Run folder: also show the run's demonstration."
    ),
    save: Path = typer.Option(None, "--save", help="Write this .rrd file instead of spawning a viewer."),
) -> None:
    """Demonstration: every stream and its events. Run folder: each executed skill, its F/T samples, condition and
    thresholds, the video and the demonstration. One timeline."""
    from lemmo.viz import view_demonstration, view_run  # rerun takes half a second to import: only when viewing

    if not path.exists():
        raise LemmoError(f"{path}: no such file or folder")
    if path.is_dir():
        logged = view_run(path, save=save, demonstration=demonstration, markers=markers)
    elif path.suffix == ".h5":
        logged = view_demonstration(path, save=save, events=events, markers=markers)
    else:
        raise LemmoError(f"{path}: expected a demonstration file (.h5) or a run folder")
    where = f"wrote {save}" if save is not None else "sent to the viewer"
    typer.echo(f"{where}: {len(logged.rows)} entities, {sum(logged.rows.values())} rows")
    for note in logged.left_out:
        typer.echo(f"left out: {note}")


def register(app: typer.Typer) -> None:
    app.command("view")(view)
