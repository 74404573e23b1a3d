"""The domain and problem of a task's shipped scene, and hand tracks through key points, for plan recognition
tests."""

from __future__ import annotations

import numpy as np

from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.reasoning.signals import Track
from lemmo.scene import default_scene_path, load_scene


def domain_and_problem(library, task):
    """The PDDL domain of `library` and the problem of `task`'s shipped demonstration scene."""
    scene = load_scene(default_scene_path(task))
    domain = domain_from_library(library)
    return domain, problem_from_scene(scene, domain, library)


def piecewise_track(keys, hz: float = 100.0) -> Track:
    """A hand track through (t_s, xyz) keys, piecewise linear, sampled at `hz`, orientation fixed."""
    t = np.arange(keys[0][0], keys[-1][0] + 1e-9, 1 / hz)
    times, points = np.array([k[0] for k in keys]), np.array([k[1] for k in keys], float)
    position = np.stack([np.interp(t, times, points[:, i]) for i in range(3)], axis=1)
    return Track(t, position, np.tile([1.0, 0, 0, 0], (len(t), 1)))
