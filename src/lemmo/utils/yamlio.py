"""Reading YAML files people write (scenes, bag mappings) with bounds on what the text can make the reader do.

PyYAML's safe loader trusts the document's size: 100000 nested `[` exhaust Python's recursion limit, an alias
bomb expands to billions of nodes in any error message that prints the value, and a 5000-digit integer trips
Python's digit limit. `load_yaml` refuses each with a `YamlProblem` (a ValueError naming the line) that the
caller turns into its own error type naming the file. Limits: docs/bad_input.md.
"""

from __future__ import annotations

from pathlib import Path

import yaml

MAX_FILE_BYTES = 4 * 2**20
"""A scene or mapping is a few KB; larger files are refused before they are read."""
MAX_DEPTH = 64
"""Deepest nesting of lists and mappings a document may have."""
MAX_NODES = 100_000
"""Most nodes a document may have once every alias is expanded (an alias bomb has billions)."""
MAX_INT_DIGITS = 40
"""Longest integer literal (2**64 has 20 digits); longer ones are refused, not converted."""


class YamlProblem(ValueError):
    """The text is not UTF-8, not YAML, or beyond the limits above; the message says which and where."""


class _BoundedLoader(yaml.SafeLoader):
    """The safe loader with a nesting limit while composing and a digit limit on integers."""

    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent, index):
        self._depth += 1
        if self._depth > MAX_DEPTH:
            mark = self.peek_event().start_mark
            raise YamlProblem(f"line {mark.line + 1}: nested deeper than {MAX_DEPTH} levels")
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_yaml_int(self, node):
        digits = sum(c.isdigit() for c in node.value)
        if digits > MAX_INT_DIGITS:
            raise YamlProblem(
                f"line {node.start_mark.line + 1}: an integer of {digits} digits; at most {MAX_INT_DIGITS} are read"
            )
        return super().construct_yaml_int(node)


_BoundedLoader.add_constructor("tag:yaml.org,2002:int", _BoundedLoader.construct_yaml_int)


def _expanded_size(root: yaml.Node) -> int:
    """Nodes of the document with every alias expanded, counted without expanding (shared nodes memoised)."""
    size: dict[int, int] = {}
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        if id(node) in size:
            continue
        if isinstance(node, yaml.ScalarNode):
            size[id(node)] = 1
            continue
        children = [n for pair in node.value for n in pair] if isinstance(node, yaml.MappingNode) else list(node.value)
        if children_done:
            size[id(node)] = min(MAX_NODES + 1, 1 + sum(size[id(c)] for c in children))
        else:
            stack.append((node, True))
            stack.extend((c, False) for c in children if id(c) not in size)
    return size[id(root)]


def parse_yaml(text: str) -> object:
    """Parse one YAML document within the limits; YamlProblem otherwise."""
    try:
        loader = _BoundedLoader(text)
    except yaml.YAMLError as err:  # characters YAML does not allow (NUL, most control characters)
        raise YamlProblem(f"not valid YAML: {' '.join(str(err).split())}") from None
    try:
        root = loader.get_single_node()
        if root is None:
            return None
        nodes = _expanded_size(root)
        if nodes > MAX_NODES:
            raise YamlProblem(f"more than {MAX_NODES} values once its aliases (*name) are expanded")
        return loader.construct_document(root)
    except yaml.YAMLError as err:
        raise YamlProblem(f"not valid YAML: {' '.join(str(err).split())}") from None
    except YamlProblem:
        raise
    except ValueError as err:  # a constructor's own check (a date such as 2024-13-45)
        raise YamlProblem(f"not valid YAML: {err}") from None
    except RecursionError:  # the scanner's own recursion, on input the depth limit has not reached yet
        raise YamlProblem(f"nested deeper than {MAX_DEPTH} levels") from None
    finally:
        loader.dispose()


def load_yaml(path: str | Path) -> object:
    """Read a UTF-8 YAML file within the limits; YamlProblem (without the file name) otherwise."""
    path = Path(path)
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise YamlProblem(f"{size} bytes; a YAML file lemmo reads has at most {MAX_FILE_BYTES}")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        hint = " (it looks like UTF-16)" if raw[:2] in (b"\xff\xfe", b"\xfe\xff") else ""
        raise YamlProblem(
            f"not UTF-8 text{hint}: byte 0x{raw[err.start]:02x} at offset {err.start}; save it as UTF-8"
        ) from None
    return parse_yaml(text.removeprefix("\ufeff"))
