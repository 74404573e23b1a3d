"""`lemmo inspect FILE`: what a demonstration (.h5) or scene (.yaml) file holds."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.console import Console
from rich.table import Table

from lemmo.utils.units import format_bytes

if TYPE_CHECKING:
    from lemmo.demonstration.summary import DemonstrationSummary

# Piped output gets a wide table instead of rich's 80-column default.
console = Console() if sys.stdout.isatty() else Console(width=140)


def _print_demonstration(s: DemonstrationSummary) -> None:
    console.print(f"[bold]{s.file}[/bold]  {format_bytes(s.file_bytes)}, schema v{s.schema_version}, source {s.source}")
    console.print(f"task [cyan]{s.task}[/cyan]: {s.task_description or '(no description)'}")
    console.print(
        f"robots {', '.join(s.robots) or '-'}; objects {', '.join(s.objects) or '-'}; "
        f"duration {s.duration_s:.2f} s; ground truth {'yes' if s.has_ground_truth else 'no'}"
    )
    table = Table(show_lines=False, pad_edge=False)
    for col, justify in [
        ("stream", "left"),
        ("n", "right"),
        ("Hz", "right"),
        ("nominal", "right"),
        ("span s", "right"),
        ("fields", "left"),
        ("size", "right"),
    ]:
        table.add_column(col, justify=justify, no_wrap=True)
    for st in s.streams:
        fields = ", ".join(
            f"{k} {'x'.join(map(str, v['shape'])) or 'scalar'} {v['dtype']}{' ' + v['codec'] if 'codec' in v else ''}"
            for k, v in st.fields.items()
        )
        table.add_row(
            st.path,
            str(st.samples),
            f"{st.rate_hz:.1f}" if st.rate_hz else "-",
            f"{st.nominal_rate_hz:g}" if st.nominal_rate_hz else "-",
            f"{st.duration_s:.2f}",
            fields,
            format_bytes(st.stored_bytes),
        )
    console.print(table)


def inspect(
    file: Path = typer.Argument(..., help="A demonstration (.h5) or scene (.yaml) file."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead of a table."),
) -> None:
    """Streams, rates, durations, shapes and sizes of a demonstration; or the validated content of a scene file."""
    if file.suffix.lower() in (".yaml", ".yml"):
        from lemmo.scene import load_scene, scene_to_yaml

        scene = load_scene(file)
        typer.echo(json.dumps(scene.model_dump(mode="json")) if as_json else scene_to_yaml(scene).rstrip())
        return
    from lemmo.demonstration.summary import summarize

    summary = summarize(file)
    if as_json:
        typer.echo(summary.model_dump_json())
    else:
        _print_demonstration(summary)


def register(app: typer.Typer) -> None:
    app.command("inspect")(inspect)
