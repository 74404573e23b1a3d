"""The skill formulation: declarations read from a library class, parameters, success conditions, returns."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from lemmo.scene import default_scene_path, load_scene
from lemmo.skills import ForceAbove, ForceBelow, SkillError, SkillLibrary, skill
from lemmo.skills.controller import Outcome
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary


@dataclass(frozen=True)
class PokeParams:
    depth_m: float = 0.01
    force_limit_n: float = 5.0


class PokeLibrary(SkillLibrary):
    """A user's library: one skill that pokes a clip with the cable, then pokes it again."""

    NAME = "poke"
    TYPES = {"cable": "thing", "clip": "thing"}
    PREDICATES = ("(poked ?k - clip)",)
    PARAM_DEFAULTS = {"poke": {"force_limit_n": 7.0}}

    @skill(target="cable", context="clip", effect=("(poked ?context)",), params=PokeParams, success=ForceAbove(1.0))
    def poke(self, target, context, p):
        """Push down twice."""
        for _ in range(2):
            self.act(
                self.controller.push(
                    "leader", [0, 0, -1], self.condition("poke"), p.force_limit_n, max_distance_m=p.depth_m
                )
            )


@pytest.fixture
def cable_scene():
    return load_scene(default_scene_path("cable"))


def test_a_library_lists_its_skills_with_their_declarations():
    specs = PokeLibrary.skill_specs()
    assert list(specs) == ["poke"]
    spec = specs["poke"]
    assert (spec.target_type, spec.context_type) == ("cable", "clip")
    assert spec.effect == ("(poked ?context)",)
    assert spec.pddl_parameters == (("target", "cable"), ("context", "clip"))
    assert spec.doc == "Push down twice."


def test_a_subclass_redefining_a_skill_replaces_its_declaration_and_keeps_the_rest():
    cable = CableSkillLibrary.skill_specs()
    cap = CapSkillLibrary.skill_specs()
    assert list(cable) == ["grasp", "move_object", "release", "stretch", "insert"]
    assert list(cap) == ["grasp", "move_object", "release", "tighten"]
    assert "(not (grasped ?target))" in cable["move_object"].precondition  # the leader carries; the follower is free
    assert "(grasped ?target)" in cap["move_object"].precondition  # one hand carries what it holds


def test_types_and_predicates_merge_along_the_class_hierarchy():
    assert CableSkillLibrary.types() == {"thing": "object", "cable": "thing", "clip": "thing"}
    names = [d.strip("()").split()[0] for d in CableSkillLibrary.predicates()]
    assert names == ["grasped", "holding", "placed", "at", "stretched", "inserted"]


def test_a_skill_method_must_take_target_context_and_params():
    with pytest.raises(SkillError, match=r"takes \(self, target, p\), expected \(self, target, context, p\)"):

        class _Bad(SkillLibrary):
            @skill(target="cable", context="clip")
            def bad(self, target, p):
                pass


def test_params_must_be_a_dataclass():
    with pytest.raises(SkillError, match="params= must be a dataclass"):
        skill(target="cable", params=dict)


def test_parameters_resolve_from_defaults_library_defaults_instance_settings_and_call(two_robots, cable_scene):
    lib = PokeLibrary(two_robots, cable_scene)
    assert lib.params("poke") == PokeParams(depth_m=0.01, force_limit_n=7.0)  # PARAM_DEFAULTS over the dataclass
    lib.set_params("poke", depth_m=0.02)
    assert lib.params("poke") == PokeParams(depth_m=0.02, force_limit_n=7.0)
    assert lib.params("poke", force_limit_n=9.0) == PokeParams(depth_m=0.02, force_limit_n=9.0)
    with pytest.raises(
        SkillError, match=r"no parameter\(s\) \['depth_mm'\]; parameters: \['depth_m', 'force_limit_n'\]"
    ):
        lib.set_params("poke", depth_mm=2)


def test_success_conditions_are_replaced_at_run_time_per_variant_or_for_all(two_robots, cable_scene):
    lib = CableSkillLibrary(two_robots, cable_scene)
    assert lib.condition("insert", "U") == ForceBelow(5.0)  # the author's naive defaults (paper, before update)
    assert lib.condition("insert", "C") == ForceBelow(10.0)
    lib.set_condition("insert", ForceBelow(4.5), variant="C")
    assert lib.condition("insert", "C") == ForceBelow(4.5)
    assert lib.condition("insert", "U") == ForceBelow(5.0)
    learned = ForceBelow(2.5)
    lib.set_condition("insert", learned)
    assert lib.condition("insert", "U") is learned
    assert lib.condition("insert", "C") == ForceBelow(4.5)  # the variant's own still wins
    with pytest.raises(SkillError, match="must be callable"):
        lib.set_condition("stretch", 9.5)
    with pytest.raises(SkillError, match="has no skill 'tighten'"):
        lib.set_condition("tighten", learned)


def test_a_run_returns_success_with_every_action_it_ran(two_robots, cable_scene):
    two_robots.profiles["leader"] = [0.5, 2.0, 3.0]
    result = PokeLibrary(two_robots, cable_scene).run("poke", "cable", "clip1")
    assert result.ok and result.outcome is Outcome.SUCCESS
    assert (result.skill, result.target, result.context) == ("poke", "cable", "clip1")
    assert [c.action for c in two_robots.calls] == ["push", "push"]
    assert two_robots.calls[0].args["force_limit_n"] == 7.0
    assert len(result.actions) == 2 and result.duration_s == 2.0


def test_the_first_failed_action_ends_the_skill_with_its_reason(two_robots, cable_scene):
    two_robots.profiles["leader"] = [0.5, 8.0]  # reaches the 7 N force limit
    result = PokeLibrary(two_robots, cable_scene).poke("cable", "clip1")
    assert result.outcome is Outcome.FORCE_LIMIT and not result.ok
    assert result.message == "limit reached"
    assert len(two_robots.calls) == 1


def test_objects_are_checked_against_the_skill_types(two_robots, cable_scene):
    lib = PokeLibrary(two_robots, cable_scene)
    with pytest.raises(SkillError, match="target 'clip1' is a clip, expected a cable"):
        lib.run("poke", "clip1", "clip2")
    with pytest.raises(SkillError, match="no object 'clip9'"):
        lib.run("poke", "cable", "clip9")
    with pytest.raises(SkillError, match="needs a contextual object of type 'clip'"):
        lib.run("poke", "cable")
    with pytest.raises(SkillError, match="has no skill 'stretch'"):
        lib.run("stretch", "cable")


def test_a_library_without_a_task_has_no_goal(cable_scene):
    with pytest.raises(SkillError, match="defines no goal"):
        PokeLibrary.goal_atoms(cable_scene)


def test_a_stateful_condition_starts_fresh_each_time_a_skill_takes_it(two_robots, cable_scene):
    class Remembers:
        resets = 0

        def reset(self):
            self.resets += 1

        def __call__(self, perception):
            return False

    lib = CableSkillLibrary(two_robots, cable_scene)
    stateful = Remembers()
    lib.set_condition("insert", stateful, variant="U")
    assert lib.condition("insert", "U") is stateful and stateful.resets == 1
    lib.condition("insert", "U")
    assert stateful.resets == 2
