"""The domain and problem of a task's shipped scene, for plan recognition tests."""

from __future__ import annotations

from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.scene import default_scene_path, load_scene


def domain_and_problem(library, task):
    """The PDDL domain of `library` and the problem of `task`'s shipped demonstration scene."""
    scene = load_scene(default_scene_path(task))
    domain = domain_from_library(library)
    return domain, problem_from_scene(scene, domain, library)
