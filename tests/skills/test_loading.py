"""Libraries are found by shipped name, by file path, or by module name, with ':ClassName' to pick one; a name read
from a file is looked up by name only."""

from __future__ import annotations

import textwrap

import pytest

from lemmo.skills import ObjectSkillLibrary, SkillError, library_by_name, load_library, named_libraries
from lemmo.tasks.cable.skills import CableSkillLibrary
from lemmo.tasks.cap.skills import CapSkillLibrary

USER_LIBRARY = '''
from dataclasses import dataclass
from lemmo.skills import ObjectSkillLibrary, skill

@dataclass(frozen=True)
class WipeParams:
    passes: int = 3

class WipeLibrary(ObjectSkillLibrary):
    NAME = "wipe"
    PREDICATES = ("(clean ?o - thing)",)

    @skill(target="thing", pre=("(grasped ?target)",), effect=("(clean ?target)",), params=WipeParams)
    def wipe(self, target, p):
        """Wipe the object."""
'''


def test_shipped_libraries_by_name():
    assert load_library("cable") is CableSkillLibrary
    assert load_library("cap") is CapSkillLibrary
    assert load_library("objects") is ObjectSkillLibrary
    assert {"objects", "cable", "cap"} <= set(named_libraries())  # the generic one and every registered task's


def test_a_users_library_file(tmp_path):
    path = tmp_path / "wipe_skills.py"
    path.write_text(USER_LIBRARY)
    lib = load_library(str(path))
    assert lib.NAME == "wipe"
    assert list(lib.skill_specs()) == ["grasp", "move_object", "release", "wipe"]


def test_a_file_with_two_libraries_needs_a_class_name(tmp_path):
    path = tmp_path / "two.py"
    path.write_text(USER_LIBRARY + "\nclass OtherLibrary(WipeLibrary):\n    NAME = 'other'\n")
    with pytest.raises(SkillError, match=r"defines 2 SkillLibrary subclasses \['OtherLibrary', 'WipeLibrary'\]"):
        load_library(str(path))
    assert load_library(f"{path}:OtherLibrary").NAME == "other"
    with pytest.raises(SkillError, match="no SkillLibrary subclass 'Nope'"):
        load_library(f"{path}:Nope")


def test_a_module_by_import_name():
    assert load_library("lemmo.tasks.cap.skills") is CapSkillLibrary


def test_unknown_names_and_broken_files_are_reported(tmp_path):
    with pytest.raises(SkillError, match="no such file"):
        load_library(str(tmp_path / "missing.py"))
    with pytest.raises(SkillError, match="not a library by name"):
        load_library("no_such_library_module")
    broken = tmp_path / "broken.py"
    broken.write_text(
        textwrap.dedent("""
        from lemmo.skills import SkillLibrary, skill
        class Bad(SkillLibrary):
            @skill(target="thing")
            def bad(self, target):
                pass
    """)
    )
    with pytest.raises(SkillError, match=r"broken.py: skill 'bad': its method takes \(self, target\)"):
        load_library(str(broken))


def test_a_name_from_a_file_finds_every_named_library_as_the_command_line_does():
    for name in named_libraries():
        assert library_by_name(name) is load_library(name)


@pytest.mark.parametrize("name", ["skills.py", "skills", "skills:WipeLibrary", "os:path"])
def test_a_file_or_module_named_in_a_file_is_refused_without_importing_it(tmp_path, monkeypatch, name):
    (tmp_path / "skills.py").write_text(f"import pathlib\npathlib.Path({str(tmp_path / 'marker')!r}).touch()\n")
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(SkillError) as refused:
        library_by_name(name, "plan.json")
    assert str(refused.value).startswith(f"plan.json: library: {name!r} is not a registered library")
    assert "--library PATH on the command line" in str(refused.value)
    assert not (tmp_path / "marker").exists()
