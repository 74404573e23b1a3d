"""`lemmo execute`: run a plan on a registered robot, skill by skill, with the planner monitoring each return.

The robot is `--robot NAME[:OPTIONS]` (`lemmo.robots`; default `sim`, a `lemmo.sim.session.SimSession` of the
task's world). Where the robot's session knows the world's truth about the goals (a simulator) it is reported
beside the executor's belief; the pipeline never sees it.
"""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console

from lemmo.cli.library_option import library_option
from lemmo.cli.llm_options import apply_llm_timeout, llm_timeout_option
from lemmo.robots import DEFAULT_ROBOT


def print_record(console: Console, record) -> None:
    """One line per executed skill; a demonstrated recovery (an expected end) in yellow, a skill error in red."""
    colour = "green" if record.ok else ("yellow" if record.recovery else "red")
    line = (
        f"{record.index + 1:3d} {record.step:<28} [{colour}]{record.outcome}[/{colour}] "
        f"{record.end_s - record.start_s:6.2f} s  -> {record.decision}"
        + (" (the demonstrated recovery)" if record.recovery else "")
    )
    console.print(line, highlight=False)
    early = (record.diagnosis or "").startswith("condition met too early")
    if record.diagnosis and (early or not record.ok):
        console.print(f"      {record.diagnosis}", style="yellow", highlight=False)


def summary_json(log, outcome) -> dict:
    """The object `--json` prints: per-skill returns, how the execution ended, the world's ground truth."""
    return {
        "status": log.status,
        "reason": log.reason,
        "planner": log.planner,
        "retries": log.retries,
        "replans": log.replans,
        "duration_s": round(log.duration_s, 3),
        "wall_s": round(log.wall_s, 3),
        "skills": [
            {
                "step": s.step,
                "attempt": s.attempt,
                "outcome": s.outcome,
                "message": s.message,
                "diagnosis": s.diagnosis,
                "decision": s.decision,
                "recovery": s.recovery,
            }
            for s in log.skills
        ],
        "skill_errors": len(log.skill_errors),
        "recoveries": len(log.recoveries),
        "goals_believed_reached": log.goals_believed_reached,
        "outcome": None if outcome is None else outcome.to_dict(),
    }


def execute(
    plan: Path = typer.Argument(..., help="Plan file (JSON, from `lemmo plan`)."),
    scene: Path = typer.Option(..., "--scene", help="The scene the plan was made for (YAML)."),
    seed: int = typer.Option(0, "--seed", min=0, help="Seed of the simulated sensors' noise."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead of progress lines."),
    reasoner: str | None = typer.Option(
        None,
        "--reasoner",
        help="Planner monitoring the returns (default: the plan's; an LLM planner only when named here and "
        "LEMMO_LLM_BASE_URL is set, the symbolic planner otherwise).",
    ),
    llm_timeout: float | None = llm_timeout_option(),
    log_out: Path | None = typer.Option(None, "--log", help="Also write the execution log (JSON)."),
    robot: str = typer.Option(
        DEFAULT_ROBOT,
        "--robot",
        help="NAME[:OPTIONS] of a registered robot (lemmo robot list): sim, remote:HOST:PORT.",
    ),
    library: str | None = library_option("the plan's"),
) -> None:
    """Execute a plan on a robot (the simulator by default); each skill's return goes to the planner
    (continue/retry/re-plan). Exit 1 when the task failed, 3 when the link to a remote robot dropped."""
    apply_llm_timeout(llm_timeout)
    from lemmo.pipeline import execute as execute_plan

    console = Console()
    progress = None if as_json else (lambda r: print_record(console, r))
    execution = execute_plan(
        plan, scene, robot, seed, reasoner, progress=progress, library=library, say=lambda m: typer.echo(m, err=True)
    )
    log, outcome = execution.log, execution.outcome
    if log_out is not None:
        log.save(log_out)
    if as_json:
        typer.echo(json.dumps(summary_json(log, outcome), indent=1))
        return
    console.print(
        f"execution {log.status}{': ' + log.reason if log.reason else ''}; {log.summary()}; "
        + (f"{robot}: no ground truth" if outcome is None else f"ground truth from {robot}: " + _truth(outcome)),
        highlight=False,
    )
    if not (log.status == "completed" if outcome is None else outcome.success):
        raise typer.Exit(1)


def _truth(outcome) -> str:
    done = ", ".join(f"{k}: {'done' if v else 'not done'}" for k, v in outcome.done.items())
    return f"{'success' if outcome.success else 'failure'} ({done})"


def register(app: typer.Typer) -> None:
    app.command("execute")(execute)
