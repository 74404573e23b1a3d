"""The `--conditions stateful|plain` option of every command that learns success conditions, and its deprecated
spelling `--stateful/--plain`."""

from __future__ import annotations

import typer

from lemmo.reasoning.registry import ConditionStyle


def conditions_option(help: str):
    return typer.Option(None, "--conditions", case_sensitive=False, show_default="stateful", help=help)


def deprecated_stateful_option():
    return typer.Option(None, "--stateful/--plain", hidden=True, help="Deprecated: use --conditions stateful|plain.")


def resolve_conditions(conditions: ConditionStyle | None, stateful: bool | None) -> ConditionStyle:
    """The style `--conditions` names, else the one the deprecated `--stateful/--plain` names (with a warning on
    stderr), else `stateful`.

    Raises:
        typer.BadParameter: both are given and disagree.
    """
    if stateful is None:
        return conditions or ConditionStyle.STATEFUL
    flag, named = ("--stateful", ConditionStyle.STATEFUL) if stateful else ("--plain", ConditionStyle.PLAIN)
    if conditions is not None and conditions is not named:
        raise typer.BadParameter(f"{flag} contradicts --conditions {conditions.value}", param_hint="--conditions")
    typer.echo(f"{flag} is deprecated: use --conditions {named.value}", err=True)
    return named
