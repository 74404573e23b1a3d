"""`--library PATH` of the commands that load plans: the user's own choice of a skill library, which may run code."""

from __future__ import annotations

import typer


def library_option(whose: str):
    """The `--library` option: a registered name, a `.py` file or a module; default the library `whose` file names,
    found by name only (a file never makes lemmo import anything)."""
    return typer.Option(
        None,
        "--library",
        help=f"Skill library: a registered name, a .py file or a module (its code runs; default: {whose}, "
        "by name only).",
    )
