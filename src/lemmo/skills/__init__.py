"""Object-centric skills and the robot interfaces they act through.

`controller` holds the interfaces (RobotController, Perception); `library` the skill formulation and base class;
`object_skills`, `cable` and `cap` the shipped libraries; `load_library` finds one by name or path.
"""

from lemmo.skills.cable import CableSkillLibrary
from lemmo.skills.cap import CapSkillLibrary
from lemmo.skills.conditions import ForceAbove, ForceBelow, TorqueAbove
from lemmo.skills.library import SkillError, SkillLibrary, SkillReturn, SkillSpec, skill
from lemmo.skills.loading import SHIPPED, load_library
from lemmo.skills.object_skills import ObjectSkillLibrary

__all__ = [
    "SHIPPED",
    "CableSkillLibrary",
    "CapSkillLibrary",
    "ForceAbove",
    "ForceBelow",
    "ObjectSkillLibrary",
    "SkillError",
    "SkillLibrary",
    "SkillReturn",
    "SkillSpec",
    "TorqueAbove",
    "load_library",
    "skill",
]
