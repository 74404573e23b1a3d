"""Finding a skill library by name: a registered task's (`lemmo task list`), the generic 'objects', or a user's module.

A user's library is a Python file (`my_skills.py`) or an importable module (`mypkg.skills`), optionally followed
by `:ClassName` when the module defines more than one `SkillLibrary` subclass. Loading one runs its code, so it is
the user's own choice on the command line (`load_library`); a library named in a file's content (a plan, a
demonstration task plan) is looked up by name only (`library_by_name`) and nothing is imported for it.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import sys
from pathlib import Path
from types import ModuleType

from lemmo.skills.library import SkillError, SkillLibrary
from lemmo.skills.object_skills import ObjectSkillLibrary

GENERIC: dict[str, type[SkillLibrary]] = {"objects": ObjectSkillLibrary}


def named_libraries() -> list[str]:
    """The libraries found by name: the generic ones and every registered task's."""
    from lemmo.registry import task_names

    return sorted({*GENERIC, *task_names()})


def _by_name(name: str) -> type[SkillLibrary] | None:
    if name in GENERIC:
        return GENERIC[name]
    from lemmo.registry import get_task, task_names

    return get_task(name).library if name in task_names() else None


def library_by_name(name: str, source: object = None, field: str = "library") -> type[SkillLibrary]:
    """The library a file's content names: a registered task's or a generic one, found by name only.

    Nothing is imported or executed for a name that is not registered: a file path or a module in a file is refused.

    Args:
        name: the library's name as the file gives it.
        source: the file (or what else holds the name), for the error.
        field: the field that holds the name, for the error.

    Returns:
        The library class.

    Raises:
        SkillError: `name` is not a registered library's name.
    """
    named = _by_name(name) if isinstance(name, str) else None
    if named is not None:
        return named
    where = f"{source}: " if source is not None else ""
    raise SkillError(
        f"{where}{field}: {name!r} is not a registered library; expected a registered task name "
        f"({', '.join(named_libraries())}), or a library file or module given as --library PATH on the command line"
    )


def _module_from_file(path: Path) -> ModuleType:
    name = f"lemmo_user_library_{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise SkillError(f"{path}: not a Python module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except SkillError as err:
        raise SkillError(f"{path}: {err}") from None
    except Exception as err:
        raise SkillError(f"{path}: importing it failed: {type(err).__name__}: {err}") from None
    return module


def load_library(name_or_path: str) -> type[SkillLibrary]:
    """The SkillLibrary class for a shipped name, a file path or a module name: the user's choice on the command
    line (a file or module is imported, so its code runs), never a name read from a file (`library_by_name`).

    Args:
        name_or_path: a library's name (`named_libraries()`), a `.py` file or an importable module, each with an
            optional `:ClassName` (needed where the module defines more than one library).

    Returns:
        The library class.

    Raises:
        SkillError: no such file, a module that cannot be imported, no library class of that name, or several
            where none was named.
    """
    named = _by_name(name_or_path)
    if named is not None:
        return named
    where, _, class_name = name_or_path.partition(":")
    path = Path(where)
    if where.endswith(".py") or path.exists():
        if not path.is_file():
            raise SkillError(f"{path}: no such file (libraries by name: {', '.join(named_libraries())})")
        module = _module_from_file(path)
    else:
        try:
            module = importlib.import_module(where)
        except ImportError as err:
            raise SkillError(
                f"'{name_or_path}' is not a library by name ({', '.join(named_libraries())}), a file, or an importable module: {err}"
            ) from None
    found = {
        obj.__name__: obj
        for obj in vars(module).values()
        if inspect.isclass(obj) and issubclass(obj, SkillLibrary) and obj.__module__ == module.__name__
    }
    if class_name:
        if class_name not in found:
            raise SkillError(f"{where}: no SkillLibrary subclass '{class_name}'; found: {sorted(found)}")
        return found[class_name]
    if len(found) != 1:
        raise SkillError(
            f"{where}: defines {len(found)} SkillLibrary subclasses {sorted(found)}; name one as '{where}:ClassName'"
        )
    return next(iter(found.values()))
