"""`--conditions stateful|plain` on the commands that learn conditions; `--stateful/--plain` still works, with a
deprecation warning, and a contradiction between the two is a usage error."""

from __future__ import annotations

import pytest
import typer
from typer.testing import CliRunner

from lemmo.cli.condition_options import conditions_option, deprecated_stateful_option, resolve_conditions
from lemmo.cli.main import app
from lemmo.reasoning.registry import ConditionStyle

command = typer.Typer()


@command.command()
def learn(
    conditions: ConditionStyle | None = conditions_option("how"),
    stateful: bool | None = deprecated_stateful_option(),
) -> None:
    typer.echo(f"style={resolve_conditions(conditions, stateful).value}")


@pytest.mark.parametrize(
    "args,style,warned",
    [
        ([], "stateful", False),
        (["--conditions", "plain"], "plain", False),
        (["--conditions", "STATEFUL"], "stateful", False),
        (["--plain"], "plain", True),
        (["--stateful"], "stateful", True),
        (["--plain", "--conditions", "plain"], "plain", True),
    ],
)
def test_the_condition_style_comes_from_conditions_or_the_deprecated_flags(args, style, warned):
    result = CliRunner().invoke(command, args)
    assert result.exit_code == 0, result.output
    assert f"style={style}" in result.output
    assert ("is deprecated: use --conditions" in result.output) is warned


def test_contradicting_flags_and_an_unknown_style_are_usage_errors():
    result = CliRunner().invoke(command, ["--plain", "--conditions", "stateful"])
    assert result.exit_code == 2 and "--plain contradicts --conditions stateful" in result.output
    result = CliRunner().invoke(command, ["--conditions", "peak"])
    assert result.exit_code == 2 and "stateful" in result.output and "plain" in result.output


@pytest.mark.parametrize("name", ["analyze", "demo", "eval"])
def test_the_commands_that_learn_conditions_offer_conditions_and_hide_the_old_flags(name):
    result = CliRunner().invoke(app, [name, "--help"], terminal_width=200)
    assert result.exit_code == 0, result.output
    assert "--conditions" in result.output and "--stateful" not in result.output
