"""A task's benchmark: the paper's reported numbers for it and the rows of its Table I, defined beside the
evaluation and apart from the task.

Each benchmark is a file `benchmarks/<task>.yaml` here: `table_ii` (the paper's Table II for the task, where it
reports one: group -> metric -> value) and `rows` (Table I's rows: the skills, and variants, judged together, which
stream of trial seeds each draws from and the paper's result for it, where it reports one). A row's trial is its
task simulator's (`TaskSimulator.condition_trial`). A task without a file has an empty benchmark.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from lemmo.errors import LemmoError
from lemmo.utils.yamlio import YamlProblem, load_yaml

BENCHMARKS = Path(__file__).parent / "benchmarks"


class ConditionRow(BaseModel):
    """A row of the paper's Table I: the skills (and variants) judged together, in the order they run."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    title: str
    skills: tuple[tuple[str, str], ...] = Field(min_length=1, description="(skill, variant; '' for none)")
    seed_stream: int = Field(
        description="which stream of trial seeds the row draws from (unique across rows: no two share positions)"
    )
    paper: dict[str, tuple[str, float]] = Field(
        default_factory=dict,
        description="the paper's Table I for the row, where it reports one: version -> (condition as printed, success)",
    )


class Benchmark(BaseModel):
    """One task's benchmark: the paper's Table II numbers and the Table I rows by name."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    table_ii: dict[str, dict[str, float]] = Field(default_factory=dict)
    rows: dict[str, ConditionRow] = Field(default_factory=dict)


@cache
def benchmark(task: str) -> Benchmark:
    """The benchmark of `task` (`benchmarks/<task>.yaml`; empty where there is none).

    Raises:
        LemmoError: the file is not valid (naming the file and the field).
    """
    path = BENCHMARKS / f"{task}.yaml"
    if not path.is_file():
        return Benchmark()
    try:
        return Benchmark.model_validate(load_yaml(path))
    except (YamlProblem, ValidationError) as err:
        raise LemmoError(f"{path}: not a valid benchmark: {err}") from None
