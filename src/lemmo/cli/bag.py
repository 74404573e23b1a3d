"""`lemmo import bag` and `lemmo export bag`: ROS bags to demonstration files and back (docs/ros.md)."""

from __future__ import annotations

import warnings
from enum import Enum
from pathlib import Path

import typer
from rich.console import Console

from lemmo.cli import lerobot

# `lemmo.interop.rosbag.MAPPING_NAME`, written out so that the help needs no rosbags import.
MAPPING_NAME = "lemmo_mapping.yaml"

import_app = typer.Typer(help="Bring recordings made with other tools into lemmo.", no_args_is_help=True)
export_app = typer.Typer(help="Write lemmo files for other tools.", no_args_is_help=True)
err_console = Console(stderr=True)


class OnDisorder(str, Enum):
    error = "error"
    drop = "drop"


class Storage(str, Enum):
    mcap = "mcap"
    sqlite3 = "sqlite3"


class Images(str, Enum):
    raw = "raw"
    png = "png"
    jpeg = "jpeg"


def _mapping_for(bag: Path, mapping: Path | None) -> Path:
    from lemmo.interop.rosbag import MappingError

    if mapping is not None:
        return mapping
    if (bag / MAPPING_NAME).is_file():
        return bag / MAPPING_NAME
    raise MappingError(None, "--map", f"give the mapping file (a bag exported by lemmo has {MAPPING_NAME} inside)")


@import_app.command("bag")
def import_bag_command(
    bag: Path = typer.Argument(..., help="ROS 2 bag folder (sqlite3 or MCAP) or ROS 1 .bag file."),
    mapping: Path = typer.Option(None, "--map", help=f"Mapping YAML (default: {MAPPING_NAME} inside the bag folder)."),
    out: Path = typer.Option(..., "--out", help="Demonstration file to write (.h5)."),
    on_disorder: OnDisorder = typer.Option(
        OnDisorder.error, "--on-disorder", help="Header stamps that do not increase: fail, or drop the message."
    ),
    msg_dir: Path = typer.Option(
        None,
        "--msg-dir",
        help="Folder of .msg files (<package>/msg/<Name>.msg) for message types the bag does not define.",
    ),
) -> None:
    """Convert a ROS bag into a demonstration file, streaming message by message."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from lemmo.interop.rosbag import import_bag

    columns = (TextColumn("reading"), BarColumn(), MofNCompleteColumn(), TextColumn("messages"), TimeRemainingColumn())
    with warnings.catch_warnings(record=True) as caught, Progress(*columns, console=err_console, transient=True) as bar:
        warnings.simplefilter("always")
        task = bar.add_task("import", total=None)
        result = import_bag(
            bag,
            _mapping_for(bag, mapping),
            out,
            on_disorder=on_disorder.value,
            msg_dir=msg_dir,
            progress=lambda done, total: bar.update(task, completed=done, total=total),
        )
    for warning in caught:
        err_console.print(f"[yellow]warning:[/yellow] {warning.message}", highlight=False)
    samples = ", ".join(f"{path} {n}" for path, n in result.samples.items())
    typer.echo(
        f"wrote {result.out}: {result.messages} messages from a {result.storage} bag "
        f"({result.bag_bytes / 1e6:.1f} MB, {result.mb_per_s:.0f} MB/s); samples: {samples}"
    )


@export_app.command("bag")
def export_bag_command(
    file: Path = typer.Argument(..., help="Demonstration file (.h5)."),
    out: Path = typer.Option(..., "--out", help="Bag folder to create (must not exist)."),
    storage: Storage = typer.Option(Storage.mcap, "--storage", help="ROS 2 storage plugin."),
    images: Images = typer.Option(Images.raw, "--images", help="raw Image (exact), png (exact) or jpeg (lossy)."),
) -> None:
    """Write a demonstration as a ROS 2 bag, with the mapping that imports it back."""
    from lemmo.interop.rosbag import export_bag

    result = export_bag(file, out, storage=storage.value, images=images.value)
    typer.echo(
        f"wrote {result.out}: {result.messages} messages on {len(result.topics)} topics; mapping {result.mapping_path}"
    )


def register(app: typer.Typer) -> None:
    """Add the `import` and `export` groups to the main app: bags, and LeRobot data sets (`lemmo.cli.lerobot`)."""
    lerobot.register(import_app, export_app)
    app.add_typer(import_app, name="import")
    app.add_typer(export_app, name="export")
