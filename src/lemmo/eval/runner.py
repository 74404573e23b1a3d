"""Running an evaluation: the trials (then Table I's condition trials) sequentially, in worker processes, or as
Ray tasks - the same top-level trial functions everywhere, each trial seeded from the run's seed and its index, so
the results do not depend on where or in which order the trials ran."""

from __future__ import annotations

import multiprocessing
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from lemmo.errors import LemmoError
from lemmo.eval import protocol, table1
from lemmo.eval.trial import GROUPS, TrialResult, TrialSpec, check_groups, run_trial
from lemmo.eval.world import check_task, new_scene
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.reasoning.registry import ConditionStyle
from lemmo.registry import simulated_task
from lemmo.scene import Scene


class EvalConfig(BaseModel):
    """An evaluation run."""

    model_config = ConfigDict(extra="forbid")

    task: str
    trials: int = Field(20, ge=1)
    groups: tuple[str, ...] = tuple(GROUPS)
    reasoner: str = "symbolic"
    conditions: ConditionStyle = Field(
        ConditionStyle.STATEFUL,
        description="symbolic: peak-then-drop insert conditions (plain: the paper's thresholds)",
    )
    seed: int = 0
    scenes: list[dict[str, Any]] | None = Field(
        default=None, description="scene files' contents: trial i uses scene i mod n"
    )
    goals: tuple[int, int] | None = Field(
        default=None, description="goal objects per random scene (lowest, highest); None: the task's evaluation default"
    )
    condition_trials: int = Field(20, ge=0, description="per Table I row and version; 0 skips Table I")
    workers: int = Field(1, ge=1)
    ray_address: str | None = Field(default=None, description="'local' for a local cluster, else a cluster address")
    workdir: str | None = None
    cache_dir: str | None = Field(default=None, description="demonstrations cached by content in this folder")
    demonstration_seed: int | None = Field(
        default=None, description="every trial learns from the demonstration of this seed (scenes stay per trial)"
    )

    def check(self) -> None:
        check_task(self.task, self.condition_trials > 0)
        check_groups(self.groups)
        counts = simulated_task(self.task).goal_counts
        if self.goals is not None:
            if counts is None:
                raise LemmoError(f"--goals: the {self.task} task draws its own number of goals")
            if not counts[0] <= self.goals[0] <= self.goals[1] <= counts[1]:
                raise LemmoError(
                    f"--goals {self.goals[0]}-{self.goals[1]}: expected {counts[0]} <= min <= max <= {counts[1]}"
                )
        if self.ray_address is not None and self.workers > 1:
            raise LemmoError("--workers and --ray: choose one way to run trials in parallel")
        if self.scenes is not None:
            for i, scene in enumerate(self.scenes):
                if scene.get("task") != self.task:
                    raise LemmoError(
                        f"--scenes: scene {i} is a {scene.get('task')!r} scene, the evaluation is of {self.task!r}"
                    )


class EvalResult(BaseModel):
    """Everything an evaluation produced: its config, each trial, each condition trial, the wall time."""

    config: EvalConfig
    trials: list[TrialResult]
    condition_texts: dict[str, dict[str, str]] = Field(default_factory=dict, description="row -> version -> condition")
    condition_trials: list[table1.ConditionTrial] = Field(default_factory=list)
    condition_same: dict[str, dict[str, str]] = Field(
        default_factory=dict, description="row -> version -> the version whose trials it shares (the same conditions)"
    )
    condition_note: str = ""
    wall_s: float = 0.0
    commit: str = Field("", description="the code's git commit (lemmo.eval.protocol.commit)")
    fingerprint: str = Field("", description="the hash of every tunable parameter (lemmo.eval.protocol.fingerprint)")
    environment: dict[str, str] = Field(default_factory=dict, description="lemmo.eval.protocol.environment()")


def trial_specs(config: EvalConfig) -> list[TrialSpec]:
    """The trials of a run; trial 0 keeps its demonstration task plan (Table I's conditions)."""
    goals = config.goals if config.goals is not None else simulated_task(config.task).eval_goals
    return [
        TrialSpec(
            task=config.task,
            index=i,
            seed=config.seed,
            groups=config.groups,
            reasoner=config.reasoner,
            conditions=config.conditions,
            scene=config.scenes[i % len(config.scenes)] if config.scenes else None,
            goals=goals,
            workdir=config.workdir,
            cache_dir=config.cache_dir,
            keep_demo_plan=i == 0,
            demonstration_seed=config.demonstration_seed,
        )
        for i in range(config.trials)
    ]


def map_tasks(
    fn: Callable,
    items: Sequence,
    workers: int = 1,
    ray_address: str | None = None,
    on_result: Callable[[Any], None] | None = None,
    cost: Sequence[float] | None = None,
) -> list:
    """fn over items, the results in order of items: in this process, in `workers` processes, or as Ray tasks.
    With `cost` (an estimate per item) the costliest are started first, so that in parallel no long one is left
    to run alone at the end."""
    done = on_result or (lambda result: None)
    if ray_address is not None:
        return _ray_map(fn, items, ray_address, done)
    if workers <= 1:
        results = []
        for item in items:
            results.append(fn(item))
            done(results[-1])
        return results
    out: list = [None] * len(items)
    order = sorted(range(len(items)), key=lambda i: -cost[i]) if cost is not None else range(len(items))
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {pool.submit(fn, items[i]): i for i in order}
        for future in as_completed(futures):
            out[futures[future]] = future.result()
            done(out[futures[future]])
    return out


def _ray_map(fn: Callable, items: Sequence, address: str, done: Callable[[Any], None]) -> list:
    try:
        import ray
    except ImportError:
        raise LemmoError("--ray: the 'ray' package is not installed (pip install 'ray[default]')") from None
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(address=None if address == "local" else address, ignore_reinit_error=True, log_to_driver=False)
    try:
        remote = ray.remote(fn)
        refs = [remote.remote(item) for item in items]
        index = {ref: i for i, ref in enumerate(refs)}
        out: list = [None] * len(items)
        pending = list(refs)
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            out[index[ready[0]]] = ray.get(ready[0])
            done(out[index[ready[0]]])
        return out
    finally:
        if started_here:
            ray.shutdown()


def _goals(spec: TrialSpec) -> float:
    """A trial's cost estimate: its scene's goal objects (each one carried, grasped, stretched and inserted)."""
    scene = (
        Scene.model_validate(spec.scene)
        if spec.scene is not None
        else new_scene(spec.task, spec.seeds()["scene"], spec.goals)
    )
    return float(len(scene.goal_order))


class Tally:
    """Running tallies for the progress line: per group, successes so far of the trials done."""

    def __init__(self, groups: Sequence[str]):
        self.groups = list(groups)
        self.success = dict.fromkeys(self.groups, 0)
        self.trials = 0
        self.conditions: dict[str, list[int]] = {}

    def add(self, result: TrialResult | table1.ConditionTrial) -> None:
        if isinstance(result, TrialResult):
            self.trials += 1
            for g, trial in result.groups.items():
                self.success[g] += trial.success
        else:
            k = self.conditions.setdefault(f"{result.row} {result.version}", [0, 0])
            k[0] += result.success
            k[1] += 1

    def line(self) -> str:
        parts = [f"{g} {self.success[g]}/{self.trials}" for g in self.groups]
        parts += [f"{name} {k}/{n}" for name, (k, n) in self.conditions.items()]
        return "success: " + ", ".join(parts)


def evaluate(
    config: EvalConfig,
    on_result: Callable[[Any], None] | None = None,
    on_phase: Callable[[str, int], None] | None = None,
) -> EvalResult:
    """Run the evaluation: the trials, then (from trial 0's demonstration task plan) Table I's condition trials."""
    config.check()
    started = time.perf_counter()
    code = protocol.provenance(config.task)  # before the code can change
    specs = trial_specs(config)
    if on_phase:
        on_phase("trials", len(specs))
    trials = map_tasks(run_trial, specs, config.workers, config.ray_address, on_result, [_goals(s) for s in specs])
    result = EvalResult(config=config, trials=trials, **code)
    if config.condition_trials:
        plans = {g: DemoTaskPlan.model_validate(p) for g, p in trials[0].demo_plans.items()}
        if "ours" not in plans:
            why = trials[0].groups["ours"].error if "ours" in trials[0].groups else "the ours group is not evaluated"
            result.condition_note = f"Table I not run: trial 0 gave no demonstration task plan ({why})"
        else:
            rows = tuple(table1.condition_rows(config.task))
            for row in rows:
                result.condition_texts[row] = table1.texts(plans["ours"], plans.get("ours_plain"), row)
                result.condition_same[row] = table1.same_as(plans["ours"], plans.get("ours_plain"), row)
            cspecs = table1.specs(plans["ours"], plans.get("ours_plain"), rows, config.condition_trials, config.seed)
            if on_phase:
                on_phase("conditions", len(cspecs))
            result.condition_trials = map_tasks(
                table1.run_condition_trial, cspecs, config.workers, config.ray_address, on_result
            )
    result.wall_s = time.perf_counter() - started
    return result
