"""Success conditions as sandbox source: the library's defaults written out, the stateful indicator, thresholds.

A condition is stored as source text (what the DemoTaskPlan keeps and the executor compiles with the sandbox);
its thresholds are its named numeric locals (`threshold_n = 10.0`), which an update replaces in place.
"""

from __future__ import annotations

from dataclasses import dataclass

from lemmo.conditions.builtin import FORCE_SIGNAL, TORQUE_SIGNAL, ThresholdCondition
from lemmo.conditions.sandbox.compiled import CompiledCondition, compile_condition
from lemmo.reasoning.demo_plan import ConditionVersion
from lemmo.reasoning.errors import ReasoningError
from lemmo.skills.library import SkillLibrary


@dataclass(frozen=True)
class ConditionSlot:
    """A (skill, variant) that has a default F/T success condition to learn, and that default."""

    skill: str
    variant: str
    default: ThresholdCondition

    @property
    def signal(self) -> str:
        return self.default.signal

    @property
    def rises(self) -> bool:
        """True for "signal > threshold" conditions; False for "signal < threshold" (the drop after a snap)."""
        return self.default.rises

    @property
    def name(self) -> str:
        return f"{self.skill}_{self.variant}" if self.variant else self.skill


def slots(library: type[SkillLibrary]) -> list[ConditionSlot]:
    """Every skill variant whose default success condition is a threshold on the resistance force or torque."""
    found = []
    for name, spec in library.skill_specs().items():
        for variant, condition in spec.success.items():
            if isinstance(condition, ThresholdCondition) and condition.signal in (FORCE_SIGNAL, TORQUE_SIGNAL):
                found.append(ConditionSlot(name, variant, condition))
    return found


def threshold_source(slot: ConditionSlot, value: float | None = None) -> str:
    """The default condition (or the same with another threshold) as a sandbox function."""
    default = slot.default
    unit = "nm" if slot.signal == TORQUE_SIGNAL else "n"
    threshold = default.threshold
    op = ">" if slot.rises else "<"
    return (
        f"def {slot.name}(p, s):\n"
        f'    """{slot.skill}{f" ({slot.variant})" if slot.variant else ""}: {default}."""\n'
        f"    threshold_{unit} = {float(threshold if value is None else value)!r}\n"
        f"    return p.{slot.signal}() {op} threshold_{unit}\n"
    )


def peak_drop_source(slot: ConditionSlot, peak_n: float, drop_fraction: float) -> str:
    """The stateful indicator: the resistance passed a peak level, then fell by a fraction of its running peak."""
    return (
        f"def {slot.name}(p, s):\n"
        f'    """{slot.skill}{f" ({slot.variant})" if slot.variant else ""}: the resistance rose past the lips\' '
        f'peak, then dropped as the object snapped in."""\n'
        f"    peak_n = {float(peak_n)!r}\n"
        f"    drop_fraction = {float(drop_fraction)!r}\n"
        f"    f = p.resistance_force_n()\n"
        f'    return s.peak("f", f) > peak_n and s.dropped_from_peak("f", f, drop_fraction)\n'
    )


def version(source: str, name: str) -> ConditionVersion:
    """A checked condition version: the source compiled in the sandbox, its named constants as thresholds."""
    compiled = checked(source, name)
    return ConditionVersion(source=compiled.source, thresholds={c.name: c.value for c in compiled.constants if c.name})


def checked(source: str, name: str) -> CompiledCondition:
    """The source compiled in the sandbox; ConditionRejected (a LemmoError) names every violation."""
    return compile_condition(source, name)


def with_thresholds(initial: ConditionVersion, name: str, values: dict[str, float]) -> ConditionVersion:
    """The initial version with its named thresholds replaced."""
    unknown = sorted(set(values) - set(initial.thresholds))
    if unknown:
        raise ReasoningError(f"condition {name!r}: no threshold(s) {unknown}; it has {sorted(initial.thresholds)}")
    return version(checked(initial.source, name).with_constants(values).source, name)
