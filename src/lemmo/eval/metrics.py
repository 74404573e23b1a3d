"""The paper's metrics per trial, their rates over trials with 95 % Wilson intervals, and group aggregation.

reasonableness: the planned sequence would accomplish the task if every skill succeeded (`reference.judge`);
executability: every executed skill returned without error; success: the simulator's ground truth says the task
state was reached; overall: the mean of the three.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from pydantic import BaseModel, ConfigDict, Field

from lemmo.errors import LemmoError

Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile
METRICS = ("reasonableness", "executability", "success")


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (95 % by default)."""
    if n <= 0:
        raise LemmoError(f"n: a Wilson interval needs at least one trial, got {n}")
    if not 0 <= successes <= n:
        raise LemmoError(f"successes: {successes} is outside 0..{n}")
    p = successes / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z / denominator * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


class GroupTrial(BaseModel):
    """One group's result in one trial: the three criteria and, where a stage failed, which and why."""

    model_config = ConfigDict(extra="forbid")

    group: str
    reasonable: bool
    executable: bool
    success: bool
    reason: str = Field(default="", description="why the plan is not reasonable (the reference model)")
    error: str | None = Field(default=None, description="'stage: message' where analyze, plan or execute failed")
    plan: list[str] = Field(default_factory=list, description="the planned steps")
    executed: list[str] = Field(default_factory=list, description="'step: outcome' per executed skill")
    skill_errors: list[str] = Field(default_factory=list)
    execution_status: str | None = None
    done: dict[str, bool] = Field(default_factory=dict, description="per goal object, the simulator's ground truth")
    shared_execution_with: str | None = Field(
        default=None, description="the group whose identical plan's execution this is"
    )
    recalled_skills: int = Field(
        default=0, description="skills recalled from an earlier group's execution of this trial, not simulated again"
    )
    recalled_s: float = Field(default=0.0, description="the simulated seconds those recalled skills stand for")
    stage_s: dict[str, float] = Field(default_factory=dict)
    stage_cpu_s: dict[str, float] = Field(default_factory=dict)

    @property
    def overall(self) -> float:
        return (self.reasonable + self.executable + self.success) / 3.0


class Rate(BaseModel):
    """k of n, the rate and its 95 % Wilson interval."""

    k: int
    n: int
    rate: float
    ci95: tuple[float, float]


def rate(k: int, n: int) -> Rate:
    return Rate(k=k, n=n, rate=k / n, ci95=wilson(k, n))


class GroupSummary(BaseModel):
    """A group's rates over its trials."""

    group: str
    n: int
    reasonableness: Rate
    executability: Rate
    success: Rate
    overall: float
    errors: int = Field(description="trials in which a stage failed for this group")


def summarize(group: str, trials: Sequence[GroupTrial]) -> GroupSummary:
    """The rates of one group over its trials."""
    if not trials:
        raise LemmoError(f"groups.{group}: no trials to summarize")
    if any(t.group != group for t in trials):
        raise LemmoError(f"groups.{group}: trials of another group given")
    n = len(trials)
    rates = {
        "reasonableness": rate(sum(t.reasonable for t in trials), n),
        "executability": rate(sum(t.executable for t in trials), n),
        "success": rate(sum(t.success for t in trials), n),
    }
    overall = sum(r.rate for r in rates.values()) / 3.0
    return GroupSummary(group=group, n=n, overall=overall, errors=sum(t.error is not None for t in trials), **rates)
