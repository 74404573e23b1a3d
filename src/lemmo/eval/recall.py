"""Skills a trial's executions share: a skill an earlier execution ran from the same state is recalled, not
simulated again.

Each execution of a trial starts from a fresh world of the same scene and seed, and the simulated world is
deterministic: a skill run after the same skills, as the library runs it with the same conditions (the executor's
`StepRun.depends_on`), leaves the robot and the library exactly where it left them before. `TrialSkills` keeps
every skill a trial's executions ran, with the robot's world (`SimRobot.snapshot()`) and the library's memory
(`SkillLibrary.memory()`) after it; `TrialSkills.runner_for` gives an execution the executor's `StepRunner` that
puts both back and gives the kept record instead of running such a skill again. So groups whose plans part after
some skills (ours and C move and grasp alike, then insert under other conditions) simulate the common skills once,
and each group's log is what it would be alone, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from lemmo.planning import SkillRecord, StepResult, StepRun, StepRunner, run_step
from lemmo.skills.library import SkillReturn


@runtime_checkable
class Restorable(Protocol):
    """A robot whose whole state can be copied and put back (the simulator's `SimRobot`; no real robot)."""

    def snapshot(self) -> dict[str, Any]: ...

    def restore(self, snapshot: dict[str, Any]) -> None: ...


@dataclass(frozen=True)
class _Ran:
    """One skill as an execution ran it, and where it left the robot and the library."""

    record: SkillRecord
    ret: SkillReturn
    robot: dict[str, Any]  # `Restorable.snapshot()`
    library: dict[str, Any]  # `SkillLibrary.memory()`


class TrialSkills:
    """The skills one trial's executions ran (one scene, one execution seed, each from a fresh world), by what
    running them depended on. `recalled` and `recalled_s` count the skills recalled and the simulated seconds they
    stand for, over the trial."""

    def __init__(self) -> None:
        self._ran: dict[tuple[str, ...], _Ran] = {}
        self.recalled = 0
        self.recalled_s = 0.0

    def runner_for(self, robot: object) -> StepRunner:
        """The step runner of an execution on `robot`.

        Args:
            robot: The execution's robot, a fresh one of the trial's scene and seed.

        Returns:
            A runner recalling the skills kept here and keeping those it runs; for a robot that cannot be put back
            where a skill left it, the executor's default (`run_step`).
        """
        return RecallingStepRunner(self, robot) if isinstance(robot, Restorable) else run_step


class RecallingStepRunner:
    """A `StepRunner` that gives a step run before from the same state (`TrialSkills`) without running it.

    A known step puts `robot` and the library where that step left them and gives a copy of its record, numbered as
    the executor asks; any other step is run and kept, with the robot's snapshot and the library's memory after it.
    """

    def __init__(self, skills: TrialSkills, robot: Restorable):
        self.skills = skills
        self.robot = robot

    def __call__(self, run: StepRun) -> StepResult:
        """The result of `run`: recalled where `run.depends_on` is kept, else run (and kept)."""
        ran = self.skills._ran.get(run.depends_on)
        if ran is not None:
            self.robot.restore(ran.robot)
            run.library.recall(ran.library)
            self.skills.recalled += 1
            self.skills.recalled_s += ran.record.end_s - ran.record.start_s
            return StepResult(
                ran.record.model_copy(update={"index": run.index, "attempt": run.attempt}, deep=True), ran.ret
            )
        result = run.run()
        kept = _Ran(result.record.model_copy(deep=True), result.ret, self.robot.snapshot(), run.library.memory())
        self.skills._ran[run.depends_on] = kept
        return result
