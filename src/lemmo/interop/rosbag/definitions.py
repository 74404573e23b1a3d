"""Message definitions: custom types from a folder of `.msg` files, and which types a bag leaves undefined.

A ROS 1 bag carries the definition of every type it records, and so do ROS 2 MCAP bags and sqlite3 bags from Iron
on; a ROS 2 bag without them is read with lemmo's built-in standard messages, plus the `.msg` files given with
`--msg-dir` (laid out `<package>/msg/<Name>.msg`, as in a ROS package or workspace) for everything else.
"""

from __future__ import annotations

from pathlib import Path

from rosbags.typesys import Stores, TypesysError, get_types_from_msg, get_typestore
from rosbags.typesys.base import Nodetype
from rosbags.typesys.store import Typestore

from lemmo.interop.rosbag.errors import DefinitionError

Typesdict = dict[str, tuple[list, list]]
BUILT_IN = Stores.LATEST  # standard message definitions for bags that carry none


def msg_dir_types(folder: str | Path) -> Typesdict:
    """Every `<package>/msg/<Name>.msg` under `folder`, as `rosbags` type definitions keyed '<package>/msg/<Name>'."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DefinitionError(folder, "no such folder of .msg files")
    files = sorted(p for p in folder.rglob("*.msg") if p.parent.name == "msg")
    if not files:
        raise DefinitionError(folder, "no .msg file in a <package>/msg/ folder under it (e.g. franka_msgs/msg/X.msg)")
    types: Typesdict = {}
    origin: dict[str, Path] = {}
    for file in files:
        name = f"{file.parent.parent.name}/msg/{file.stem}"
        try:
            parsed = get_types_from_msg(file.read_text(encoding="utf-8"), name)
        except (TypesysError, UnicodeDecodeError) as err:
            problem = str(err).splitlines()[0] if str(err) else type(err).__name__
            raise DefinitionError(file, f"not a valid .msg definition of {name}: {problem}") from None
        if name in types and types[name] != parsed[name]:
            raise DefinitionError(file, f"defines {name} differently from {origin[name]}")
        types[name], origin[name] = parsed[name], file
    return types


def typestore_with(types: Typesdict) -> Typestore:
    """The built-in standard messages with `types` added; a type defined in both takes the definition in `types`."""
    store = get_typestore(Stores.EMPTY)
    store.register(types)
    store.register({name: d for name, d in get_typestore(BUILT_IN).fielddefs.items() if name not in types})
    return store


def undefined_types(store: Typestore, msgtype: str) -> list[str]:
    """The types `msgtype` needs (itself, its fields' types, theirs ...) that `store` has no definition of."""
    missing: list[str] = []
    seen: set[str] = set()
    todo = [msgtype]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        if name not in store.fielddefs:
            missing.append(name)
            continue
        for _, node in store.fielddefs[name][1]:
            while node[0] in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                node = node[1][0]
            if node[0] == Nodetype.NAME:
                todo.append(node[1])
    return missing


def complete(store: Typestore, source: Typestore, msgtypes: list[str]) -> None:
    """Add to `store` the definitions it lacks for `msgtypes` (and what they use) that `source` has."""
    while True:
        add = {
            name: source.fielddefs[name]
            for msgtype in msgtypes
            for name in undefined_types(store, msgtype)
            if name in source.fielddefs
        }
        if not add:
            return
        store.register(add)
