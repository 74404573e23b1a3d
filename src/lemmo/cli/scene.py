"""`lemmo scene ...`: check scene files and draw random ones."""

from __future__ import annotations

from pathlib import Path

import typer

from lemmo.scene import load_scene, random_cable_scene, random_cap_scene, save_scene, scene_to_yaml
from lemmo.scene.workspace import MAX_RANDOM_CLIPS

app = typer.Typer(help="Scene files: check one, or draw a random new-task scene.", no_args_is_help=True)


@app.command("check")
def check(file: Path = typer.Argument(..., help="Scene YAML file.")) -> None:
    """Validate a scene file; prints what is wrong, field by field, or 'ok'."""
    scene = load_scene(file)
    typer.echo(f"ok: {scene.task} scene, {len(scene.objects)} objects, goal {' -> '.join(scene.goal_order)}")


@app.command("random")
def random(
    task: str = typer.Option("cable", help="cable | cap"),
    seed: int = typer.Option(0, help="Seed of the draw (positions, kinds, physics)."),
    clips: int = typer.Option(4, min=1, max=MAX_RANDOM_CLIPS, help="Number of clips (cable task)."),
    out: Path | None = typer.Option(None, help="Write the scene here instead of printing it."),
) -> None:
    """A random new-task scene inside the workspace (docs/formats.md gives the ranges)."""
    if task not in ("cable", "cap"):
        raise typer.BadParameter(f"task must be 'cable' or 'cap', got '{task}'", param_hint="--task")
    scene = random_cable_scene(seed, n_clips=clips) if task == "cable" else random_cap_scene(seed)
    if out is None:
        typer.echo(scene_to_yaml(scene), nl=False)
    else:
        save_scene(scene, out)
        typer.echo(f"wrote {out}")


@app.command("ranges")
def ranges(markdown: bool = typer.Option(False, "--markdown", help="Print the table docs/formats.md holds.")) -> None:
    """The ranges the simulator draws each physical parameter from (fix one in a scene's `physics:` block)."""
    from lemmo.scene.physics import PHYSICS_RANGES

    rows = [(f"`{n}`" if markdown else n, f"{r.low:g}", f"{r.high:g}", r.unit, r.doc) for n, r in PHYSICS_RANGES.items()]
    if markdown:
        typer.echo("| parameter | low | high | unit | meaning |\n| --- | --- | --- | --- | --- |")
        for row in rows:
            typer.echo("| " + " | ".join(row) + " |")
        return
    from rich.console import Console
    from rich.table import Table

    table = Table("parameter", "low", "high", "unit", "meaning")
    for row in rows:
        table.add_row(*row)
    Console().print(table)
