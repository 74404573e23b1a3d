"""The executor's step seam on the kinematic cable bench: every step goes to the `StepRunner` with what running it
depends on, and what the runner gives is what the log records and the planner decides on."""

from __future__ import annotations

import dataclasses

from lemmo.planning import StepResult, StepRun
from lemmo.skills.controller import Outcome
from lemmo.tasks.cable.scene import random_cable_scene
from planning.doubles import comparable, execute_on_bench
from planning.fixtures import cable_demo_plan


class RecordingRunner:
    """A step runner that runs every step and keeps the `StepRun`s it was handed."""

    def __init__(self):
        self.runs: list[StepRun] = []

    def __call__(self, run: StepRun) -> StepResult:
        self.runs.append(run)
        return run.run()


def test_every_step_goes_through_the_runner_in_order_with_what_it_depends_on():
    scene = random_cable_scene(21, 3)
    runner = RecordingRunner()
    log, _ = execute_on_bench(cable_demo_plan(), scene, lambda bench: runner)
    alone, _ = execute_on_bench(cable_demo_plan(), scene)
    assert comparable(log) == comparable(alone)
    assert [str(r.step) for r in runner.runs] == [r.step for r in log.skills]
    assert [(r.index, r.attempt) for r in runner.runs] == [(r.index, r.attempt) for r in log.skills]
    for before, run in zip(runner.runs, runner.runs[1:], strict=False):
        assert run.depends_on[:-1] == before.depends_on  # every step run before it, then the step itself
    assert len({id(r.library) for r in runner.runs}) == 1


def test_what_running_a_step_depends_on_names_its_conditions():
    scene = random_cable_scene(21, 3)
    learned, naive = RecordingRunner(), RecordingRunner()
    execute_on_bench(cable_demo_plan(), scene, lambda bench: learned)
    execute_on_bench(
        cable_demo_plan(updated=False), scene, lambda bench: naive
    )  # other insert (and stretch) conditions
    parted = next(
        i for i, (a, b) in enumerate(zip(learned.runs, naive.runs, strict=False)) if a.depends_on != b.depends_on
    )
    assert parted == 2  # (move_object cable clip1), (grasp cable), then the first stretch under other conditions
    assert str(learned.runs[parted].step) == str(naive.runs[parted].step)
    assert all(a.depends_on == b.depends_on for a, b in zip(learned.runs[:parted], naive.runs[:parted], strict=True))


def test_the_log_and_the_planner_get_what_the_runner_gives():
    scene = random_cable_scene(21, 3)
    decided = []

    def failing_first_insert(run: StepRun) -> StepResult:
        record, ret = run.run()
        if run.step.skill == "insert" and run.attempt == 1 and not decided:
            decided.append(run.step)
            ret = dataclasses.replace(ret, outcome=Outcome.FORCE_LIMIT, message="given by the runner")
            record = record.model_copy(update={"outcome": ret.outcome.value, "message": ret.message})
        return StepResult(record, ret)

    log, _ = execute_on_bench(cable_demo_plan(), scene, lambda bench: failing_first_insert)
    given = next(r for r in log.skills if r.message == "given by the runner")
    assert given.outcome == "force_limit" and given.decision == "retry"
    assert log.skills[given.index + 1].step == given.step and log.skills[given.index + 1].attempt == 2
