"""Prompt templates: `src/lemmo/llm/prompts/<name>.md`, filled with `string.Template` ($name placeholders).

`render(name, **variables)` fails loudly on a missing template, a missing variable or a variable the template
does not use, so a typo in a stage never sends a half-filled prompt.
"""

from __future__ import annotations

import re
import string
from pathlib import Path

from lemmo.llm.errors import LLMError

PROMPTS_DIR = Path(__file__).parent
_NAME = re.compile(r"[a-z0-9_]+(/[a-z0-9_]+)*")


class PromptLibrary:
    """The templates under one directory."""

    def __init__(self, directory: str | Path):
        self.directory = Path(directory)

    def names(self) -> list[str]:
        return sorted(p.relative_to(self.directory).with_suffix("").as_posix() for p in self.directory.rglob("*.md"))

    def template(self, name: str) -> string.Template:
        if not isinstance(name, str) or not _NAME.fullmatch(name):
            raise LLMError(f"bad prompt name {name!r}: expected lower-case words joined by _ (and / for folders)")
        path = self.directory / f"{name}.md"
        if not path.is_file():
            have = ", ".join(self.names()) or "none"
            raise LLMError(f"no prompt template {name!r} in {self.directory} (have: {have})")
        return string.Template(path.read_text(encoding="utf-8"))

    def render(self, name: str, /, **variables: object) -> str:
        template = self.template(name)
        if not template.is_valid():
            raise LLMError(f"prompt template {name!r} has a malformed $placeholder (write $$ for a literal $)")
        wanted = set(template.get_identifiers())
        missing, unused = sorted(wanted - variables.keys()), sorted(variables.keys() - wanted)
        if missing or unused:
            raise LLMError(f"prompt template {name!r} takes {sorted(wanted)}: missing {missing}, not used {unused}")
        return template.substitute({k: str(v) for k, v in variables.items()})


LIBRARY = PromptLibrary(PROMPTS_DIR)


def render(name: str, /, **variables: object) -> str:
    """Fill the packaged template `name` with `variables`."""
    return LIBRARY.render(name, **variables)
