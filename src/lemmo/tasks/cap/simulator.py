"""The cap task's simulator: its world, scripted demonstrator, judge and reference model, and its Table I trial."""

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
from lemmo.tasks.cap import judge
from lemmo.tasks.cap.demonstrator import record_cap
from lemmo.tasks.cap.table1 import cap_trial
from lemmo.tasks.cap.world import CapWorld, build_world


class CapSimulator(TaskSimulator):
    """The simulated cap rig (`lemmo.tasks.cap.world`) and its ground truth (`lemmo.tasks.cap.judge`)."""

    expected_returns = frozenset({("tighten", "condition_never_met")})

    def world(self, scene: Scene, seed: int) -> CapWorld:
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
        return record_cap(scene, out, seed, preview_dir, images, camera)

    def outcome(self, world: CapWorld, scene: Scene) -> TaskOutcome:
        return judge.outcome(world, scene)

    def reference(self, scene: Scene, steps: Sequence[Step]) -> None:
        judge.reference(scene, steps)

    def condition_trial(self, spec: ConditionSpec, row: ConditionRow) -> ConditionTrial:
        return cap_trial(spec, row)
