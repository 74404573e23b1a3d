"""`lemmo record`: record a simulated demonstration (the scripted demonstrator in the MuJoCo world)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path

import typer


class ImageStorageOption(str, Enum):
    video = "video"
    lossless = "lossless"
    raw = "raw"


def record(
    out: Path = typer.Option(..., "--out", help="Demonstration file to write (HDF5)."),
    task: str | None = typer.Option(
        None,
        "--task",
        help="Task to demonstrate: a task with a simulator (lemmo task list) (default: the registered default task).",
    ),
    scene: Path | None = typer.Option(
        None, "--scene", help="Scene file (default: the task's shipped demonstration scene)."
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the demonstrator's variation and the sensor noise."),
    preview: Path | None = typer.Option(
        None, "--preview", help="Also write a contact sheet (PNG) and a video (MP4) into this folder."
    ),
    images: ImageStorageOption = typer.Option(
        ImageStorageOption.video,
        "--images",
        help="Image streams as video (H.264, lossy, small), lossless (FFV1, exact) or raw frames (exact, large).",
    ),
    lossless: bool = typer.Option(False, "--lossless", help="Shorthand for --images lossless."),
    camera: bool = typer.Option(
        True,
        "--camera/--no-camera",
        help="Record the camera (the symbolic reasoner reads none; about a quarter of a recording's time).",
    ),
) -> None:
    """Record the paper's demonstration in simulation: every sensor stream, plus ground truth for evaluation."""
    from lemmo.pipeline import record as record_demonstration
    from lemmo.registry import default_task, get_task

    task = task if task is not None else default_task()
    storage = "lossless" if lossless else images.value
    if preview is not None and not camera:
        raise typer.BadParameter("a preview shows the camera: drop --no-camera or --preview", param_hint="--preview")
    report = record_demonstration(task, out, scene, seed, camera, storage, preview)
    word = get_task(task).done_word
    done = ", ".join(f"{k}: {word if v else f'not {word}'}" for k, v in report.seated.items())
    typer.echo(f"wrote {report.path} ({report.duration_s:.1f} s simulated in {report.wall_s:.1f} s; {done})")
    if report.preview is not None:
        typer.echo(f"preview: {report.preview[0]}, {report.preview[1]}")


def register(app: typer.Typer) -> None:
    app.command("record")(record)
