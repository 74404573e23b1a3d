"""The demonstration task plan (JSON): what the analyzer learned from one demonstration, and the planner's example.

It holds the PDDL domain (with the preconditions learned from the demonstration), the skill sequence the
demonstrator performed, the success conditions (source and thresholds before and after the F/T update), and
provenance. Both reasoners write it; everything downstream reads only it. Layout: docs/formats.md.
"""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from lemmo import __version__
from lemmo.errors import LemmoError
from lemmo.pddl.grounded import GroundedSkill
from lemmo.utils.atomic import write_text_atomic
from lemmo.utils.jsonio import read_json_model

DEMO_PLAN_VERSION = 1
Ablation = Literal["none", "A", "B", "C", "D"]
"""The paper's control groups: A key frames without status, B uniform frames without status, C no F/T update,
D no demonstration; 'none' is the full pipeline."""


class DemoPlanError(LemmoError):
    """A demonstration task plan file is missing or malformed."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid")


class DemoStep(_Model):
    """One skill the demonstrator performed: ξ's target and contextual object, its parameters, and when it happened."""

    skill: str
    target: str
    context: str | None = None
    robot: str | None = Field(default=None, description="the robot that performed it, where the reasoner tells")
    params: dict[str, Any] = Field(default_factory=dict, description="parameters P observed or chosen for this step")
    start_s: float | None = Field(default=None, description="time span in the demonstration (None under ablation D)")
    end_s: float | None = None
    status: str | None = Field(default=None, description="target object status at this step's event, if seen")
    resistance_along: tuple[float, float, float] | None = Field(
        default=None,
        description="unit vector (table frame) the step's resistance is read along: the motion its load began with "
        "(a peg swept, then fallen into its hole); None: the hand's motion over the span",
    )
    observed: bool = Field(default=True, description="False: not seen in the demonstration, inferred to fill a gap")

    def grounded(self) -> GroundedSkill:
        return GroundedSkill(self.skill, (self.target, *([self.context] if self.context else [])))

    def to_pddl(self) -> str:
        return "(" + " ".join([self.skill, self.target, *([self.context] if self.context else [])]) + ")"


class ConditionVersion(_Model):
    """A success condition as sandbox source, with the numeric thresholds it uses (name -> value)."""

    source: str
    thresholds: dict[str, float] = Field(default_factory=dict)


class ConditionArming(_Model):
    """How far the skill's action must move its hand, or how hard it must push (turn), before the learned
    condition's hold counts; either arms it (the default where a condition has none: `lemmo.skills.acting`),
    learned where the demonstration shows the action's condition holding after less than that."""

    distance_m: float = Field(ge=0.0, description="a push's travel from where it started")
    force_n: float = Field(ge=0.0, description="a push's peak resistance force")
    angle_rad: float = Field(ge=0.0, description="a twist's turn")
    torque_nm: float = Field(ge=0.0, description="a twist's peak resistance torque")
    evidence: str = ""


class LearnedCondition(_Model):
    """The success condition C_s of one skill (and variant, e.g. the clip kind), before and after the F/T update."""

    skill: str
    variant: str = Field(default="", description="'' for every use of the skill, else e.g. 'U' or 'C'")
    signal: str = Field(description="the perception signal it is built on, e.g. 'resistance_force_n'")
    initial: ConditionVersion
    updated: ConditionVersion | None = Field(default=None, description="after the F/T update; None under ablation C")
    arming: ConditionArming | None = Field(
        default=None, description="learned from the demonstration where needed; None: the default arming"
    )
    rationale: str = ""

    @property
    def active(self) -> ConditionVersion:
        """The version execution uses: the updated one where there is one."""
        return self.updated or self.initial


class LearnedPrecondition(_Model):
    """A precondition the analyzer added to an action of the library's domain, and why."""

    action: str
    literal: str = Field(description="PDDL literal over the action's parameters, e.g. '(stretched ?target)'")
    variant: str = Field(default="", description="only where the contextual object is of this kind ('' for all)")
    evidence: str = ""


class UnexplainedSpan(_Model):
    """A stretch of the demonstration that shows a skill (a held object moved, a status change, a force episode)
    which no step of the task plan explains, and why no skill of the library fitted it."""

    robot: str
    t_start_s: float
    t_end_s: float
    kind: str = Field(description="what it showed: grasp, release, force, torque, move, or carry (a held object moved)")
    observed: str = Field(description="what the demonstration showed, in words")
    reason: str = Field(description="why no skill of the library fitted it")

    def line(self) -> str:
        """The span in one line: robot, time span, what was observed and why no skill fitted."""
        return f"{self.robot} {self.t_start_s:.2f}-{self.t_end_s:.2f} s: {self.observed}; {self.reason}"


class StageUsage(_Model):
    """What one reasoning stage cost."""

    requests: int = 0
    prompt_tokens: int = 0
    completion_tokens: int = 0
    images: int = 0
    cache_hits: int = 0
    duration_s: float = 0.0
    prompt_hashes: list[str] = Field(default_factory=list)


class Provenance(_Model):
    reasoner: str = Field(description="'symbolic' or 'llm'")
    model: str | None = None
    ablation: Ablation = "none"
    demonstration: str | None = Field(default=None, description="the demonstration file analyzed (None under D)")
    stages: dict[str, StageUsage] = Field(default_factory=dict, description="per stage: translate, skills, conditions")
    created_utc: str = Field(default_factory=lambda: datetime.now(UTC).isoformat(timespec="seconds"))
    lemmo_version: str = __version__


class DemoTaskPlan(_Model):
    """Everything learned from one demonstration."""

    version: Literal[1] = DEMO_PLAN_VERSION
    task: str
    task_description: str = ""
    library: str = Field(
        description="the skill library, by a registered task's name ('cable', 'cap'); a library file or module is "
        "given on the command line (--library PATH), never by the file"
    )
    domain_pddl: str = Field(description="the PDDL domain, learned preconditions included")
    learned_preconditions: list[LearnedPrecondition] = Field(default_factory=list)
    steps: list[DemoStep] = Field(default_factory=list)
    conditions: list[LearnedCondition] = Field(default_factory=list)
    unexplained: list[UnexplainedSpan] = Field(
        default_factory=list,
        description="demonstrated spans no step explains (`lemmo analyze --strict` refuses a plan with any)",
    )
    provenance: Provenance

    @model_validator(mode="after")
    def _one_condition_per_skill_variant(self) -> DemoTaskPlan:
        keys = [(c.skill, c.variant) for c in self.conditions]
        repeated = sorted({k for k in keys if keys.count(k) > 1})
        if repeated:
            raise ValueError(f"conditions: more than one condition for (skill, variant) {repeated}")
        return self

    def condition(self, skill: str, variant: str = "") -> LearnedCondition | None:
        """The learned condition for a skill's variant, falling back to the skill's all-variant one."""
        for key in ((skill, variant), (skill, "")):
            for c in self.conditions:
                if (c.skill, c.variant) == key:
                    return c
        return None

    def save(self, path: str | Path) -> Path:
        """Write the plan as indented JSON, atomically."""
        return write_text_atomic(path, self.model_dump_json(indent=2) + "\n")


def load_demo_plan(path: str | Path) -> DemoTaskPlan:
    """Read a demonstration task plan; DemoPlanError names the file and each bad field."""
    return read_json_model(path, DemoTaskPlan, DemoPlanError, "a demonstration task plan")
