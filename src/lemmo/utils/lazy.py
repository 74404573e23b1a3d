"""Names of a package that load their module on first use (PEP 562), so importing the package stays cheap."""

from __future__ import annotations

import importlib
from collections.abc import Callable


def lazy_names(
    namespace: dict[str, object], homes: dict[str, str]
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """The `__getattr__` and `__dir__` of a package whose public names load their modules on first use.

    Args:
        namespace: The package's `globals()`: a name, once loaded, is kept there (later lookups skip `__getattr__`).
        homes: Each lazily loaded name and the module that defines it.

    Returns:
        `(__getattr__, __dir__)`, to be bound at the package's top level.
    """
    package = namespace["__name__"]

    def __getattr__(name: str) -> object:
        if name not in homes:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(homes[name]), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(homes))

    return __getattr__, __dir__
