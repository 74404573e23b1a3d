"""Test fixtures: demonstration task plans built from the cable library's declared domain, the learned
"(stretched ?target)" precondition on insert, and success conditions written as sandbox source."""

from __future__ import annotations

from lemmo.pddl.skill_domain import domain_from_library
from lemmo.reasoning.demo_plan import (
    ConditionVersion,
    DemoStep,
    DemoTaskPlan,
    LearnedCondition,
    LearnedPrecondition,
    Provenance,
)
from lemmo.scene import default_scene_path, load_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary

INSERTED = """def is_inserted(p, s):
    f = p.resistance_force_n()
    return s.dropped_from_peak("f", f, 0.5)
"""


def cable_demo_plan(updated: bool = True, insert_source: str = INSERTED, ablation: str = "none") -> DemoTaskPlan:
    """The task plan of the two-clip cable demonstration; `updated=False` is group C (no F/T update)."""
    domain = domain_from_library(CableSkillLibrary).with_precondition("insert", "(stretched ?target)")
    steps = []
    for clip in ("clip1", "clip2"):
        steps += [
            DemoStep(skill="move_object", target="cable", context=clip),
            DemoStep(skill="grasp", target="cable"),
            DemoStep(skill="stretch", target="cable"),
            DemoStep(skill="insert", target="cable", context=clip),
            DemoStep(skill="release", target="cable"),
        ]

    def condition(skill, variant, initial, after):
        return LearnedCondition(
            skill=skill,
            variant=variant,
            signal="resistance_force_n",
            initial=ConditionVersion(source=initial),
            updated=ConditionVersion(source=after) if updated else None,
        )

    return DemoTaskPlan(
        task="cable",
        task_description=load_scene(default_scene_path("cable")).description,
        library="cable",
        domain_pddl=domain.to_pddl(),
        learned_preconditions=[LearnedPrecondition(action="insert", literal="(stretched ?target)")],
        steps=steps,
        conditions=[
            condition("stretch", "", "p.resistance_force_n() > 10.0", "p.resistance_force_n() > 9.5"),
            condition("insert", "U", "p.resistance_force_n() < 5.0", insert_source),
            condition("insert", "C", "p.resistance_force_n() < 10.0", insert_source),
        ],
        provenance=Provenance(reasoner="symbolic", ablation="none" if updated else "C"),
    )


def cap_demo_plan() -> DemoTaskPlan:
    domain = domain_from_library(CapSkillLibrary)
    steps = [
        DemoStep(skill="grasp", target="cap"),
        DemoStep(skill="move_object", target="cap", context="bottle"),
        DemoStep(skill="tighten", target="cap", context="bottle"),
        DemoStep(skill="release", target="cap"),
    ]
    return DemoTaskPlan(
        task="cap",
        library="cap",
        domain_pddl=domain.to_pddl(),
        steps=steps,
        conditions=[
            LearnedCondition(
                skill="tighten",
                signal="resistance_torque_nm",
                initial=ConditionVersion(source="p.resistance_torque_nm() > 0.02"),
                updated=ConditionVersion(source="p.resistance_torque_nm() > 2.0"),
            )
        ],
        provenance=Provenance(reasoner="symbolic"),
    )


def llm_client(server, **options):
    """An LLM client on the loopback chat server, without retries."""
    from lemmo.llm import LLMClient, LLMConfig

    return LLMClient(LLMConfig(model="planner-model", base_url=server.base_url, max_retries=0, **options))
