"""The peg task's simulator: its world, scripted demonstrator, judge and reference model, and its Table I trial."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from lemmo.demonstration.video import ImageStorage
from lemmo.eval.benchmark import ConditionRow
from lemmo.eval.reference import Step
from lemmo.eval.table1 import ConditionSpec, ConditionTrial
from lemmo.scene.model import Scene
from lemmo.sim.demonstrator import RecordReport
from lemmo.sim.outcome import TaskOutcome
from lemmo.task import TaskSimulator
from lemmo.tasks.peg import judge
from lemmo.tasks.peg.demonstrator import record_peg
from lemmo.tasks.peg.table1 import peg_trial
from lemmo.tasks.peg.world import PegWorld, build_world


class PegSimulator(TaskSimulator):
    """The simulated peg rig (`lemmo.tasks.peg.world`) and its ground truth (`lemmo.tasks.peg.judge`)."""

    def world(self, scene: Scene, seed: int) -> PegWorld:
        return build_world(scene, seed)

    def record(
        self,
        scene: Scene,
        out: str | Path,
        seed: int = 0,
        preview_dir: str | Path | None = None,
        images: ImageStorage = "video",
        camera: bool = True,
    ) -> RecordReport:
        return record_peg(scene, out, seed, preview_dir, images, camera)

    def outcome(self, world: PegWorld, scene: Scene) -> TaskOutcome:
        return judge.outcome(world, scene)

    def reference(self, scene: Scene, steps: Sequence[Step]) -> None:
        judge.reference(scene, steps)

    def condition_trial(self, spec: ConditionSpec, row: ConditionRow) -> ConditionTrial:
        return peg_trial(spec, row)
