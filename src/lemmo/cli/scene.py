"""`lemmo scene ...`: check scene files and draw random ones."""

from __future__ import annotations

from pathlib import Path

import typer

app = typer.Typer(help="Scene files: check one, or draw a random new-task scene.", no_args_is_help=True)


@app.command("check")
def check(file: Path = typer.Argument(..., help="Scene YAML file.")) -> None:
    """Validate a scene file; prints what is wrong, field by field, or 'ok'."""
    from lemmo.scene import load_scene

    scene = load_scene(file)
    typer.echo(f"ok: {scene.task} scene, {len(scene.objects)} objects, goal {' -> '.join(scene.goal_order)}")


@app.command("random")
def random(
    task: str | None = typer.Option(
        None, help="A registered task (lemmo task list) (default: the registered default task)."
    ),
    seed: int = typer.Option(0, min=0, help="Seed of the draw (positions, kinds, physics)."),
    goals: int | None = typer.Option(
        None,
        "--goals",
        "--clips",
        help="Number of goal objects (a cable scene's clips), where the task takes one; default: the task's.",
    ),
    out: Path | None = typer.Option(None, help="Write the scene here instead of printing it."),
) -> None:
    """A random new-task scene inside the workspace (`lemmo task show TASK` gives the ranges)."""
    from lemmo.registry import default_task
    from lemmo.scene import random_scene, save_scene, scene_to_yaml

    scene = random_scene(task if task is not None else default_task(), seed, goals)
    if out is None:
        typer.echo(scene_to_yaml(scene), nl=False)
    else:
        save_scene(scene, out)
        typer.echo(f"wrote {out}")


@app.command("ranges")
def ranges(
    task: str | None = typer.Option(None, "--task", help="One registered task's ranges (default: every task's)."),
    markdown: bool = typer.Option(False, "--markdown", help="Print the table docs/formats.md holds."),
) -> None:
    """The ranges the simulator draws each physical parameter from (fix one in a scene's `physics:` block)."""
    from lemmo.errors import LemmoError
    from lemmo.registry import TaskError, get_task, task_names

    try:
        tasks = [get_task(name) for name in ([task] if task is not None else task_names())]
    except TaskError as err:
        raise LemmoError(f"--task: {err}") from None
    drawn = {
        name: (rng, [t.name for t in tasks if name in t.physics_ranges])
        for t in tasks
        for name, rng in t.physics_ranges.items()
    }
    if markdown:
        typer.echo("| parameter | low | high | unit | meaning |\n| --- | --- | --- | --- | --- |")
        for n, (r, _) in drawn.items():
            typer.echo(f"| `{n}` | {r.low:g} | {r.high:g} | {r.unit} | {r.doc} |")
        return
    from rich.console import Console
    from rich.table import Table

    table = Table("parameter", "low", "high", "unit", "meaning", "tasks")
    for n, (r, names) in drawn.items():
        table.add_row(n, f"{r.low:g}", f"{r.high:g}", r.unit, r.doc, ", ".join(names))
    Console().print(table)


def register(main: typer.Typer) -> None:
    """Add the `scene` group to the main app."""
    main.add_typer(app, name="scene")
