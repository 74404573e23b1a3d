"""`lemmo analyze`: learn the demonstration task plan (DemoTaskPlan JSON) from one demonstration file."""

from __future__ import annotations

from pathlib import Path

import typer

from lemmo.cli.condition_options import conditions_option, deprecated_stateful_option, resolve_conditions
from lemmo.cli.llm_options import apply_llm_timeout, llm_timeout_option
from lemmo.reasoning.registry import ConditionStyle


def analyze(
    demo: Path = typer.Argument(..., help="Demonstration file (HDF5)."),
    out: Path = typer.Option(..., "--out", "-o", help="DemoTaskPlan JSON to write."),
    reasoner: str = typer.Option(
        "symbolic", "--reasoner", help="A registered reasoner: symbolic, llm:MODEL, or one a package registers."
    ),
    llm_timeout: float | None = llm_timeout_option(),
    ablation: str = typer.Option("none", "--ablation", help="none | A | B | C | D (the paper's control groups)."),
    library: str | None = typer.Option(None, "--library", help="Skill library (default: the demonstration's task)."),
    conditions: ConditionStyle | None = conditions_option(
        "Symbolic: 'force below' conditions as the peak-then-drop indicator (stateful), or the paper's plain "
        "threshold (plain)."
    ),
    stateful: bool | None = deprecated_stateful_option(),
    segmentation: Path | None = typer.Option(
        None,
        "--segmentation",
        help="Use this segmentation (JSON, from `lemmo segment --json`) instead of segmenting with the analytic classifier.",
    ),
    strict: bool = typer.Option(
        False,
        "--strict",
        help="Refuse (exit 1, no plan written) when a demonstrated span maps to no step: one line per span.",
    ),
) -> None:
    """Segment, reason the skill sequence and the success conditions, and write the task plan; every demonstrated
    span no step explains is listed (and kept in the plan's `unexplained`)."""
    apply_llm_timeout(llm_timeout)
    style = resolve_conditions(conditions, stateful)
    from lemmo.pipeline import analyze as analyze_demonstration
    from lemmo.tactile.segment import load_segmentation

    given = load_segmentation(segmentation) if segmentation is not None else None
    plan = analyze_demonstration(demo, library, reasoner, style, ablation, segmentation=given, progress=typer.echo)
    if strict and plan.unexplained:
        for span in plan.unexplained:
            typer.echo(f"unexplained: {span.line()}", err=True)
        typer.echo(f"{demo}: {len(plan.unexplained)} demonstrated span(s) map to no step (--strict)", err=True)
        raise typer.Exit(1)
    plan.save(out)
    unexplained = f", {len(plan.unexplained)} unexplained span(s)" if plan.unexplained else ""
    typer.echo(f"wrote {out}: {len(plan.steps)} steps, {len(plan.conditions)} conditions{unexplained}")


def register(app: typer.Typer) -> None:
    app.command("analyze")(analyze)
