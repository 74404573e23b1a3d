"""A registered choice (a reasoner, a planner, a tactile classifier): a name, what it needs, and a factory that is
imported only when the choice is built, so that finding and listing choices imports no optional library.

A choice is written `NAME` or `NAME:ARGUMENT` (`llm:gpt-4o`): the part before the first ':' is the registered name,
the rest its argument (which may itself hold colons, as Ollama tags do: `llm:llava:13b`).
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, TypeVar

from lemmo.errors import LemmoError
from lemmo.registry import PluginRegistry

_REFERENCE = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_][\w.]*$")


class FactoryError(LemmoError, ImportError):
    """A registered choice's factory does not import (its module or a dependency is missing, or raises)."""


@dataclass(frozen=True, kw_only=True)
class ChoiceSpec:
    """What every registered choice declares.

    `factory` is a 'module:attribute' reference rather than the callable itself: the module (which may import
    openai, torch or transformers) is imported when the choice is first built, never when it is looked up.
    """

    kind: ClassVar[str] = "choice"
    """What the choice is called in messages ("reasoner", "planner", "tactile classifier")."""

    name: str
    description: str
    factory: str
    """'module:attribute' of the callable that builds the choice (its arguments are the registry's to say)."""
    argument: str = ""
    """What follows `NAME:`, in words ('MODEL'); '' when the choice takes no argument."""
    example: str = ""
    """A filled-in example of `NAME:ARGUMENT` for error messages ('llm:gpt-4o'); '' for none."""

    def problem(self) -> str:
        """What is wrong with this registration ('' for nothing): a factory that is no 'module:attribute'."""
        if not _REFERENCE.match(self.factory):
            return f"factory {self.factory!r}: expected 'module:attribute', e.g. 'mypackage.reasoner:build'"
        return ""

    def load(self) -> Callable[..., Any]:
        """The factory, its module imported now.

        Raises:
            FactoryError: the factory's module does not import (naming the choice, its factory and why: a missing
                dependency's "No module named ..."), or has no such attribute (a broken registration).
        """
        module, _, attribute = self.factory.partition(":")
        try:
            target: Any = importlib.import_module(module)
        except Exception as err:  # whatever the module raises as it is imported
            raise FactoryError(
                f"{self.kind} '{self.name}': its factory {self.factory!r} does not import: {type(err).__name__}: {err}"
            ) from None
        for part in attribute.split("."):
            try:
                target = getattr(target, part)
            except AttributeError:
                raise FactoryError(
                    f"{self.kind} '{self.name}': factory {self.factory!r}: {module} has no {attribute!r}"
                ) from None
        return target


Spec = TypeVar("Spec", bound=ChoiceSpec)


class ChoiceRegistry(PluginRegistry[Spec]):
    """A `PluginRegistry` of choices, which also parses `NAME[:ARGUMENT]`; a choice is `usable` once its factory's
    module imports too."""

    def usable(self, name: str) -> Spec:
        """The choice `name`, its factory imported.

        Raises:
            LemmoError: (this registry's `error` type) its registration or its factory is broken (naming it).
        """
        spec = self.get(name)
        try:
            spec.load()
        except FactoryError as err:
            raise self.error(str(err)) from None
        return spec

    def parse(self, text: str) -> tuple[Spec, str]:
        """The registered choice `text` names (`NAME` or `NAME:ARGUMENT`, surrounding blanks ignored) and its
        argument ('' for none).

        Raises:
            LemmoError: (this registry's `error` type) the name is not registered (the message lists the registered
                ones), a choice that takes an argument has none, or one that takes none has one.
        """
        written = text.strip() if isinstance(text, str) else ""
        name, sep, argument = written.partition(":")
        spec = self.get(name)
        argument = argument.strip()
        if spec.argument and not argument:
            example = f" (e.g. {spec.example})" if spec.example else ""
            raise self.error(f"bad {self.kind} {text!r}: expected '{name}:{spec.argument}'{example}")
        if sep and not spec.argument:
            raise self.error(f"bad {self.kind} {text!r}: '{name}' takes no argument; expected '{name}'")
        return spec, argument
