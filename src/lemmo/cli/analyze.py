"""`lemmo analyze`: learn the demonstration task plan (DemoTaskPlan JSON) from one demonstration file."""

from __future__ import annotations

from pathlib import Path

import typer

from lemmo.cli.llm_options import apply_llm_timeout, llm_timeout_option


def register(app: typer.Typer) -> None:
    @app.command("analyze")
    def analyze_cmd(
        demo: Path = typer.Argument(..., help="Demonstration file (HDF5)."),
        out: Path = typer.Option(..., "--out", "-o", help="DemoTaskPlan JSON to write."),
        reasoner: str = typer.Option("symbolic", "--reasoner", help="symbolic | llm:MODEL"),
        llm_timeout: float | None = llm_timeout_option(),
        ablation: str = typer.Option("none", "--ablation", help="none | A | B | C | D (the paper's control groups)."),
        library: str | None = typer.Option(
            None, "--library", help="Skill library (default: the demonstration's task)."
        ),
        stateful: bool = typer.Option(
            True,
            "--stateful/--plain",
            help="Symbolic: peak-then-drop indicator for 'force below' conditions (default), or the paper's plain threshold.",
        ),
        segmentation: Path | None = typer.Option(
            None,
            "--segmentation",
            help="Use this segmentation (JSON, from `lemmo segment --json`) instead of segmenting with the analytic classifier.",
        ),
    ) -> None:
        """Segment, reason the skill sequence and the success conditions, and write the task plan."""
        apply_llm_timeout(llm_timeout)
        from lemmo.pipeline import analyze
        from lemmo.tactile.segment import load_segmentation

        given = load_segmentation(segmentation) if segmentation is not None else None
        plan = analyze(demo, library, reasoner, stateful, ablation, segmentation=given, progress=typer.echo)
        plan.save(out)
        typer.echo(f"wrote {out}: {len(plan.steps)} steps, {len(plan.conditions)} conditions")
