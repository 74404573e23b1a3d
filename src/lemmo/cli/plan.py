"""`lemmo plan`: a demonstration task plan and a new scene -> a validated plan (JSON, or a Python script)."""

from __future__ import annotations

from pathlib import Path

import typer

from lemmo.cli.library_option import library_option
from lemmo.cli.llm_options import apply_llm_timeout, llm_timeout_option


def plan(
    demo_plan: Path = typer.Argument(..., help="Demonstration task plan (JSON, from `lemmo analyze`)."),
    scene: Path = typer.Option(..., "--scene", help="The new scene (YAML)."),
    out: Path = typer.Option(..., "--out", help="Plan file to write (JSON, or Python with --format python)."),
    format_: str = typer.Option(
        "json",
        "--format",
        help="json (for lemmo execute) or python (a script calling the skill library, one line per step).",
    ),
    reasoner: str = typer.Option(
        "symbolic", "--reasoner", help="A registered planner: 'symbolic', 'llm:MODEL', or one a package registers."
    ),
    llm_timeout: float | None = llm_timeout_option(),
    max_rounds: int = typer.Option(3, "--max-rounds", min=1, help="LLM planner: answers checked before giving up."),
    engine: str = typer.Option("auto", "--engine", help="Symbolic planner engine: auto, fast-downward, pyperplan."),
    library: str | None = library_option("the task plan's"),
) -> None:
    """Plan a new scene from one demonstration; the plan is validated against the learned domain."""
    apply_llm_timeout(llm_timeout)
    from lemmo.pipeline import plan as plan_scene

    if format_ not in ("json", "python"):
        raise typer.BadParameter(f"'{format_}': expected json or python", param_hint="--format")
    from lemmo.scene import load_scene
    from lemmo.skills.loading import load_library

    loaded = load_scene(scene)
    chosen = load_library(library) if library else None  # loaded once: a library file's code runs once
    result = plan_scene(demo_plan, loaded, reasoner, engine=engine, max_rounds=max_rounds, library=chosen)
    if format_ == "python":
        from lemmo.planning.script import plan_script
        from lemmo.utils.atomic import write_text_atomic

        write_text_atomic(out, plan_script(result, scene, chosen))
    else:
        result.save(out)
    typer.echo(
        f"wrote {out}: {len(result.steps)} steps for {len(result.goal)} goal(s), "
        f"{result.provenance.rounds} round(s) with {result.provenance.reasoner}"
    )
    for i, step in enumerate(result.steps, start=1):
        typer.echo(f"  {i:3d} {step}")


def register(app: typer.Typer) -> None:
    app.command("plan")(plan)
