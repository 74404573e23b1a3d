"""Planning scenes with unified-planning: cable scenes of 1-8 clips, caps inner then outer, on each engine here."""

from __future__ import annotations

import os
from dataclasses import replace

import pytest

from lemmo.pddl.domain import Action, Parameter
from lemmo.pddl.planner import ENGINES, PlanningError, available_engines, resolve_engine, solve
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.pddl.validate import validate_plan
from lemmo.scene import default_scene_path, load_scene
from lemmo.tasks.cable.scene import MAX_RANDOM_CLIPS, random_cable_scene
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.scene import random_cap_scene
from lemmo.tasks.cap.skills import CapSkillLibrary

ENGINES_HERE = available_engines()
CABLE = domain_from_library(CableSkillLibrary)
LEARNED = CABLE.with_precondition("insert", "(stretched ?target)")


def test_pyperplan_is_always_there_and_auto_prefers_fast_downward():
    assert "pyperplan" in ENGINES_HERE
    assert resolve_engine("auto") == ("fast-downward" if "fast-downward" in ENGINES_HERE else "pyperplan")
    assert set(ENGINES_HERE) <= set(ENGINES)


@pytest.mark.parametrize("engine", ENGINES_HERE)
@pytest.mark.parametrize("n_clips", range(1, MAX_RANDOM_CLIPS + 1))
def test_cable_scenes_of_any_clip_count_plan_clip_by_clip_in_goal_order(engine, n_clips):
    scene = random_cable_scene(10 + n_clips, n_clips=n_clips)
    kinds = {c.kind for c in scene.of_type("clip")}
    assert n_clips == 1 or kinds == {"U", "C"}  # U/C mixes
    problem = problem_from_scene(scene, LEARNED)
    plan = solve(LEARNED, problem, engine)
    assert validate_plan(LEARNED, problem, plan).ok
    per_clip = ["move_object", "grasp", "stretch", "insert", "release"]
    assert [s.name for s in plan] == (per_clip * n_clips)[:-1]  # the paper's sequence; the last release is no goal
    assert [s.args[1] for s in plan if s.name == "insert"] == scene.goal_order


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_the_authors_domain_plans_without_stretching(engine):
    scene = load_scene(default_scene_path("cable"))
    plan = solve(CABLE, problem_from_scene(scene, CABLE), engine)
    assert "stretch" not in {s.name for s in plan}
    assert [str(s) for s in plan if s.name == "insert"] == ["(insert cable clip1)", "(insert cable clip2)"]


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_a_reversed_goal_order_is_followed(engine):
    scene = random_cable_scene(3, n_clips=4).model_copy(update={"goal": ["clip4", "clip3", "clip2", "clip1"]})
    plan = solve(LEARNED, problem_from_scene(scene, LEARNED), engine)
    assert [s.args[1] for s in plan if s.name == "insert"] == ["clip4", "clip3", "clip2", "clip1"]


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_the_cap_domain_tightens_the_inner_cap_then_the_outer_cap(engine):
    domain = domain_from_library(CapSkillLibrary)
    plan = solve(domain, problem_from_scene(random_cap_scene(0), domain), engine)
    assert [str(s) for s in plan] == [
        "(grasp inner_cap)",
        "(move_object inner_cap bottle)",
        "(tighten inner_cap bottle)",
        "(release inner_cap)",
        "(grasp outer_cap)",
        "(move_object outer_cap bottle)",
        "(tighten outer_cap bottle)",
    ]


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_replanning_from_the_current_state_skips_what_is_done(engine):
    scene = load_scene(default_scene_path("cable"))
    facts = ["(inserted cable clip1)", "(grasped cable)", "(holding)"]
    plan = solve(LEARNED, problem_from_scene(scene, LEARNED, facts=facts), engine)
    assert [str(s) for s in plan] == [
        "(release cable)",
        "(move_object cable clip2)",
        "(grasp cable)",
        "(stretch cable)",
        "(insert cable clip2)",
    ]


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_an_unreachable_goal_is_a_planning_error(engine):
    inert = Action("insert", (Parameter("target", "cable"), Parameter("context", "clip")))  # inserts nothing
    no_insert = replace(CABLE, actions=tuple(inert if a.name == "insert" else a for a in CABLE.actions))
    problem = problem_from_scene(load_scene(default_scene_path("cable")), no_insert)
    with pytest.raises(PlanningError, match=f"{engine} found no plan"):
        solve(no_insert, problem, engine)


def test_unknown_engines_are_rejected():
    with pytest.raises(PlanningError, match="unknown engine 'lama'"):
        resolve_engine("lama")


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_engines_run_in_a_private_working_directory_so_parallel_solves_do_not_share_files(
    engine, monkeypatch, tmp_path
):
    import lemmo.pddl.planner as planner

    seen = []
    enter = planner._private_cwd

    def spy():
        context = enter()

        class Spy:
            def __enter__(self):
                context.__enter__()
                seen.append(os.getcwd())

            def __exit__(self, *exc):
                return context.__exit__(*exc)

        return Spy()

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(planner, "_private_cwd", spy)
    scene = load_scene(default_scene_path("cable"))
    assert solve(LEARNED, problem_from_scene(scene, LEARNED), engine)
    assert seen and all(d != str(tmp_path) and not os.path.exists(d) for d in seen)  # a fresh directory, removed after
    assert os.getcwd() == str(tmp_path) and not list(tmp_path.iterdir())


@pytest.mark.parametrize("engine", ENGINES_HERE)
def test_a_precondition_for_one_variant_is_planned_for_that_kind_only(engine):
    domain = CABLE.with_precondition("insert", "(stretched ?target)", "C")
    scene = random_cable_scene(14, n_clips=4)
    problem = problem_from_scene(scene, domain)
    plan = solve(domain, problem, engine)
    assert validate_plan(domain, problem, plan).ok
    stretched_before = {plan[i + 1].args[1] for i, s in enumerate(plan[:-1]) if s.name == "stretch"}
    assert stretched_before == {c for c in scene.goal_order if scene.object(c).kind == "C"}
