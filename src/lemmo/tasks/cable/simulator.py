"""The cable task's simulator: its world, scripted demonstrator, judge and reference model, and its Table I trial."""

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
from lemmo.tasks.cable import judge
from lemmo.tasks.cable.demonstrator import record_cable
from lemmo.tasks.cable.table1 import cable_trial
from lemmo.tasks.cable.world import CableWorld, build_world


class CableSimulator(TaskSimulator):
    """The simulated cable rig (`lemmo.tasks.cable.world`) and its ground truth (`lemmo.tasks.cable.judge`)."""

    def world(self, scene: Scene, seed: int) -> CableWorld:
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
        return record_cable(scene, out, seed, preview_dir, images, camera)

    def outcome(self, world: CableWorld, scene: Scene) -> TaskOutcome:
        return judge.outcome(world, scene)

    def reference(self, scene: Scene, steps: Sequence[Step]) -> None:
        judge.reference(scene, steps)

    def condition_trial(self, spec: ConditionSpec, row: ConditionRow) -> ConditionTrial:
        return cable_trial(spec, row)
