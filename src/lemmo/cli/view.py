"""`lemmo view FILE.h5`: a demonstration in Rerun (a spawned viewer, or an .rrd file with --save)."""

from __future__ import annotations

from pathlib import Path

import typer

from lemmo.viz import view_demonstration


def view(
    file: Path = typer.Argument(..., help="Demonstration file (.h5)."),
    events: bool = typer.Option(False, "--events", help="Run the tactile segmentation and show its events."),
    markers: bool = typer.Option(True, "--markers/--no-markers", help="Marker arrows on tactile images."),
    save: Path = typer.Option(None, "--save", help="Write this .rrd file instead of spawning a viewer."),
) -> None:
    """Camera and tactile images, marker arrows, wrench, gripper widths, poses and events on one timeline."""
    logged = view_demonstration(file, save=save, events=events, markers=markers)
    where = f"wrote {save}" if save is not None else "sent to the viewer"
    typer.echo(f"{where}: {len(logged.rows)} entities, {sum(logged.rows.values())} rows")


def register(app: typer.Typer) -> None:
    app.command("view")(view)
