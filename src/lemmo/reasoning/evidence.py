"""What a reasoner's stages are given and give back between them (lemmo.reasoning.reasoner is the seam): the
evidence of the skill-sequence stage and a first success condition."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

from lemmo.pddl.domain import Domain
from lemmo.reasoning import recognition
from lemmo.reasoning.demo_plan import ConditionVersion
from lemmo.reasoning.frames import KeyFrame
from lemmo.reasoning.observed_state import ObservedState
from lemmo.reasoning.recognition import Observation
from lemmo.reasoning.signals import Track
from lemmo.scene.model import Scene
from lemmo.skills.library import SkillLibrary


@dataclass(frozen=True)
class SkillEvidence:
    """What the skill-sequence stage sees. Under ablation D `frames` and `states` are empty and `tracks` is None."""

    library: type[SkillLibrary]
    domain: Domain
    scene: Scene
    task_description: str
    object_descriptions: dict[str, str]
    frames: list[KeyFrame] = field(default_factory=list)
    states: list[ObservedState] = field(default_factory=list)  # the start state, then one per frame
    end_s: float | None = None
    tracks: Callable[[str, float, float], Track] | None = None

    @property
    def has_demonstration(self) -> bool:
        return bool(self.states)

    @cached_property
    def observed(self) -> list[Observation]:
        """The demonstrated observations (`recognition.observations`), found once for every stage that reads them."""
        return recognition.observations(
            self.states, self.end_s, self.tracks, self.scene, recognition.shows_torque(self.library)
        )


@dataclass(frozen=True)
class InitialCondition:
    version: ConditionVersion
    signal: str  # 'resistance_force_n' or 'resistance_torque_nm'
    rationale: str = ""
