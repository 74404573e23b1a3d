"""The paper's Table I: success of skills under their learned success conditions, before and after the F/T update.

A task's benchmark declares its rows (`lemmo.eval.benchmark`: the skills judged together; its simulator's
`condition_trial` judges them: the cable task's stretch + insert at a U and at a C clip, the cap task's tighten). "before" is
each condition as first written (group C keeps it), "after" the one updated on the demonstrated F/T signal. A
trial succeeds when every skill of the row returns success and the simulator says the goal is done: "met too
early" (success returned, goal not done) and "force limit" (an error) both fail.
"""

from __future__ import annotations

import time

import numpy as np
from pydantic import BaseModel, Field

from lemmo.errors import LemmoError
from lemmo.eval.benchmark import ConditionRow, benchmark
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.registry import simulated_task

VERSIONS = ("before", "after", "after_plain")
"""before: each condition as first written (what group C keeps); after: updated on the demonstrated F/T by ours
(the stateful indicator); after_plain: updated by ours_plain (the paper's plain threshold)."""


class ConditionSpec(BaseModel):
    """One condition trial: the task and row, the version, its index and seed, and the conditions' sources."""

    task: str
    row: str
    version: str
    index: int
    seed: int
    conditions: dict[str, str] = Field(description="'skill' or 'skill/variant' -> sandbox source")
    params: dict[str, dict] = Field(default_factory=dict, description="per skill, the demonstrated parameters")


class ConditionTrial(BaseModel):
    """How one condition trial ended."""

    row: str
    version: str
    index: int
    success: bool
    returns: list[str] = Field(default_factory=list, description="'skill: outcome' in order")
    seated: bool | None = None
    error: str | None = None
    wall_s: float = 0.0


def _key(skill: str, variant: str) -> str:
    return f"{skill}/{variant}" if variant else skill


def condition_rows(task: str) -> dict[str, ConditionRow]:
    """The task's Table I rows by name (its benchmark's, `lemmo.eval.benchmark`; the task must have a simulator)."""
    simulated_task(task)
    return dict(benchmark(task).rows)


def condition_text(demo_plan: DemoTaskPlan, row: str, version: str) -> tuple[str, dict[str, str]] | None:
    """The row's conditions in a version of one plan ('before': as first written, 'after': as updated), as
    (display text, key -> source); None when the plan lacks one."""
    texts, sources = [], {}
    for skill, variant in condition_rows(demo_plan.task)[row].skills:
        learned = demo_plan.condition(skill, variant)
        chosen = None if learned is None else (learned.initial if version == "before" else learned.updated)
        if chosen is None:
            return None
        values = ", ".join(f"{k} = {v:.3g}" for k, v in chosen.thresholds.items())
        texts.append(f"{_key(skill, variant)}: {learned.signal} ({values})")
        sources[_key(skill, variant)] = chosen.source
    return "; ".join(texts), sources


def versions(ours: DemoTaskPlan, plain: DemoTaskPlan | None, row: str) -> dict[str, tuple[str, dict[str, str]]]:
    """Each version of the row that the plans have: 'before' and 'after' from ours' plan, 'after_plain' from
    ours_plain's (the paper's plain threshold), as (display text, key -> source)."""
    found = {v: condition_text(ours, row, v) for v in ("before", "after")}
    if plain is not None:
        found["after_plain"] = condition_text(plain, row, "after")
    return {v: text for v, text in found.items() if text is not None}


def texts(ours: DemoTaskPlan, plain: DemoTaskPlan | None, row: str) -> dict[str, str]:
    """The row's condition per version, as displayed."""
    return {v: text for v, (text, _) in versions(ours, plain, row).items()}


def same_as(ours: DemoTaskPlan, plain: DemoTaskPlan | None, row: str) -> dict[str, str]:
    """Versions of the row whose conditions (their sources) are an earlier version's: version -> that version."""
    seen: dict[str, str] = {}
    out = {}
    for version, (_, sources) in versions(ours, plain, row).items():
        key = repr(sorted(sources.items()))
        if key in seen:
            out[version] = seen[key]
        else:
            seen[key] = version
    return out


def specs(
    ours: DemoTaskPlan, plain: DemoTaskPlan | None, rows: tuple[str, ...], trials: int, seed: int
) -> list[ConditionSpec]:
    """The condition trials of each row and version; the same positions (seeds) in every version. A version whose
    conditions are those of an earlier one (ours_plain's where the row has no stateful indicator) is not run again:
    the report gives it the earlier one's trials."""
    out = []
    known = condition_rows(ours.task)
    for row in rows:
        if row not in known:
            raise LemmoError(f"conditions: row '{row}' is unknown; expected one of {', '.join(known)}")
        params = {s.skill: dict(s.params) for s in reversed(ours.steps) if s.params}
        repeated = same_as(ours, plain, row)
        for version, (_, sources) in versions(ours, plain, row).items():
            if version in repeated:
                continue
            for i in range(trials):
                trial_seed = int(
                    np.random.SeedSequence([seed, 7, known[row].seed_stream, i]).generate_state(1)[0] % 2**31
                )
                out.append(
                    ConditionSpec(
                        task=ours.task,
                        row=row,
                        version=version,
                        index=i,
                        seed=trial_seed,
                        conditions=sources,
                        params=params,
                    )
                )
    return out


def run_condition_trial(spec: ConditionSpec) -> ConditionTrial:
    """Run one condition trial (top-level, for worker processes and Ray). A failure is recorded, never raised."""
    started = time.perf_counter()
    try:
        row = condition_rows(spec.task)[spec.row]
        trial = simulated_task(spec.task).simulator.condition_trial(spec, row)
    except Exception as err:  # noqa: BLE001 - recorded as this trial's failure
        trial = ConditionTrial(
            row=spec.row,
            version=spec.version,
            index=spec.index,
            success=False,
            error=str(err) if isinstance(err, LemmoError) else f"{type(err).__name__}: {err}",
        )
    return trial.model_copy(update={"wall_s": time.perf_counter() - started})


def row_condition(spec: ConditionSpec, skill: str, variant: str = ""):
    """The trial's condition for a skill (and variant), compiled through the sandbox."""
    from lemmo.conditions.sandbox.compiled import compile_condition

    return compile_condition(spec.conditions[_key(skill, variant)], f"{skill}{'_' + variant if variant else ''}")
