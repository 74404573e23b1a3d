"""`lemmo export lerobot` and `lemmo import lerobot`: demonstration files to LeRobotDataset v3.0 folders and back
(docs/formats.md)."""

from __future__ import annotations

from pathlib import Path

import typer

from lemmo.cli.record import ImageStorageOption


def export_lerobot_command(
    file: Path = typer.Argument(..., help="Demonstration file (.h5)."),
    out: Path = typer.Option(..., "--out", help="Data set folder to create (must not exist)."),
    fps: float | None = typer.Option(None, "--fps", help="Frame rate (default: the fastest image stream's)."),
    segmentation: Path | None = typer.Option(
        None, "--segmentation", help="Events to annotate (JSON from `lemmo segment --json`; default: segment now)."
    ),
    events: bool = typer.Option(True, "--events/--no-events", help="Annotate the tactile events per frame."),
) -> None:
    """Write a demonstration as a one-episode LeRobotDataset v3.0: videos, float32 features, per-frame events."""
    from lemmo.demonstration import load
    from lemmo.interop.lerobot import export_lerobot
    from lemmo.tactile.pipeline import segment_demonstration
    from lemmo.tactile.segment import load_segmentation

    seg = None
    if events and segmentation is not None:
        seg = load_segmentation(segmentation)
    elif events:
        with load(file) as demo:
            seg = segment_demonstration(demo, "analytic") if demo.tactile else None
    result = export_lerobot(file, out, fps=fps, segmentation=seg)
    typer.echo(
        f"wrote {result.out}: 1 episode, {result.frames} frames at {result.fps:g} fps; "
        f"{len(result.videos)} videos, {len(result.features)} features"
    )


def import_lerobot_command(
    folder: Path = typer.Argument(..., help="LeRobotDataset v3.0 folder."),
    mapping: Path | None = typer.Option(
        None, "--map", help="Mapping YAML (default: meta/lemmo_mapping.yaml, which `lemmo export lerobot` writes)."
    ),
    out: Path = typer.Option(..., "--out", help="Demonstration file to write (.h5)."),
    images: ImageStorageOption = typer.Option(
        ImageStorageOption.video, "--images", help="Image streams as video (lossy), lossless or raw frames."
    ),
) -> None:
    """Convert one episode of a LeRobot data set into a demonstration file."""
    from lemmo.interop.lerobot import import_lerobot

    result = import_lerobot(folder, mapping, out, images=images.value)
    typer.echo(
        f"wrote {result.out}: episode {result.episode}, {result.frames} frames at {result.fps:g} fps; "
        f"streams: {', '.join(result.streams)}"
    )


def register(import_app: typer.Typer, export_app: typer.Typer) -> None:
    import_app.command("lerobot")(import_lerobot_command)
    export_app.command("lerobot")(export_lerobot_command)
