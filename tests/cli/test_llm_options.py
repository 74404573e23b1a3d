"""`--llm-timeout`: every command that may ask an LLM takes it, and it becomes the run's request deadline."""

from __future__ import annotations

import os

import pytest
from typer.testing import CliRunner

from lemmo.cli.llm_options import apply_llm_timeout
from lemmo.cli.main import app
from lemmo.llm.config import ENV_TIMEOUT, LLMConfig


@pytest.mark.parametrize("command", ["analyze", "plan", "execute", "demo", "eval"])
def test_every_command_that_may_ask_an_llm_takes_the_option(command):
    result = CliRunner().invoke(app, [command, "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0 and "--llm-timeout" in result.output


def test_the_option_is_the_deadline_of_every_config_the_run_builds(monkeypatch):
    monkeypatch.setenv(ENV_TIMEOUT, "60")  # recorded, so the variable is restored after the test
    monkeypatch.delenv(ENV_TIMEOUT)
    apply_llm_timeout(None)
    assert ENV_TIMEOUT not in os.environ
    apply_llm_timeout(12.5)
    assert LLMConfig.from_environment(model="m").timeout_s == 12.5


def test_a_non_positive_timeout_is_a_usage_error(tmp_path):
    result = CliRunner().invoke(app, ["plan", "x.json", "--scene", "s.yaml", "--out", "p.json", "--llm-timeout", "0"])
    assert result.exit_code == 2 and "--llm-timeout" in result.output
