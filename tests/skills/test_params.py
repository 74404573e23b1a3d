"""A skill's parameters are typed and bounded by its declaration: the unit a name ends in gives its range (a
field may declare its own), and every value a plan, a planner or a caller gives is checked against it."""

from __future__ import annotations

import dataclasses
import math

import pytest

from lemmo.registry import get_task, task_names
from lemmo.skills.library import SkillError
from lemmo.skills.object_skills import GraspParams, ObjectSkillLibrary, ReleaseParams
from lemmo.skills.params import HAND_OPENING, UNIT_RANGES, param_problem, param_range, shown
from lemmo.tasks.cap.scene import random_cap_scene


def _shipped_parameters():
    for task in task_names():
        library = get_task(task).library
        for skill, spec in library.skill_specs().items():
            defaults = library.param_defaults(skill)
            for f in dataclasses.fields(spec.params_type):
                yield task, skill, spec.params_type, f.name, defaults.get(f.name, f.default)


def test_every_shipped_parameter_has_a_range_and_its_default_lies_in_it():
    checked = 0
    for task, skill, params_type, name, default in _shipped_parameters():
        assert param_range(params_type, name) is not None, (task, skill, name)
        assert param_problem(params_type, name, default) is None, (task, skill, name, default)
        checked += 1
    assert checked > 50


def test_the_unit_in_a_name_gives_its_range_the_longest_suffix_first():
    assert param_range(GraspParams, "speed_m_s") is UNIT_RANGES["_m_s"]
    assert param_range(GraspParams, "timeout_s") is UNIT_RANGES["_s"]
    assert param_range(GraspParams, "approach_height_m") is UNIT_RANGES["_m"]
    assert param_range(GraspParams, "force_n") is UNIT_RANGES["_n"]
    assert param_range(ReleaseParams, "width_m") is HAND_OPENING  # the field's own range wins


@pytest.mark.parametrize(
    ("name", "value", "expected"),
    [
        ("speed_m_s", "fast", "expected a number in [0.0001, 1.7] m/s, got str 'fast'"),
        ("speed_m_s", [0.1, 0.2], "got list [0.1, 0.2]"),
        ("speed_m_s", None, "got NoneType None"),
        ("speed_m_s", True, "got bool True"),
        ("speed_m_s", math.nan, "got nan"),
        ("speed_m_s", math.inf, "got inf"),
        ("speed_m_s", 10**4000, "got an integer of about 4001 digits"),
        ("speed_m_s", 1e-300, "expected a number in [0.0001, 1.7] m/s, got 1e-300"),
        ("speed_m_s", 5.0, "got 5.0"),
        ("timeout_s", 0.0, "expected a number in (0, 600] s, got 0.0"),
        ("force_n", -1.0, "expected a number in [0, 70] N, got -1.0"),
        ("approach_height_m", 1e9, "expected a number in [0, 1.5] m, got 1000000000.0"),
    ],
)
def test_a_value_of_the_wrong_type_or_out_of_range_is_named_with_the_range(name, value, expected):
    assert expected in param_problem(GraspParams, name, value)


def test_values_in_range_pass_whatever_their_number_type():
    assert param_problem(GraspParams, "speed_m_s", 1) is None
    assert param_problem(GraspParams, "speed_m_s", 0.0001) is None
    assert param_problem(GraspParams, "timeout_s", 600) is None


def test_a_quoted_value_is_cut_short():
    assert len(shown("x" * 10**6)) < 60 and len(shown(list(range(10**5)))) < 60


def test_a_library_refuses_a_bad_parameter_before_its_skill_runs(one_robot):
    assert ObjectSkillLibrary.param_problems("grasp", {"speed_m_s": 0.05, "force_n": "hard"}) == [
        ("force_n", "expected a number in [0, 70] N, got str 'hard'")
    ]
    with pytest.raises(SkillError, match="no parameter"):
        ObjectSkillLibrary.param_problems("grasp", {"sped_m_s": 0.05})
    library = ObjectSkillLibrary(one_robot, random_cap_scene(3))
    with pytest.raises(SkillError, match=r"skill 'grasp': parameter 'speed_m_s': expected a number in .* got 1e-300"):
        library.grasp("inner_cap", speed_m_s=1e-300)
    assert one_robot.calls == []
