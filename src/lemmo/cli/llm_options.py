"""The `--llm-timeout` option of every command that may ask an LLM: it sets LEMMO_LLM_TIMEOUT_S for the run, so
each LLM configuration the command builds (analyzer, planner, evaluation workers) has that deadline."""

from __future__ import annotations

import os

import typer

# `lemmo.llm.config.ENV_TIMEOUT`, written out so that a command's help needs no LLM client import.
ENV_TIMEOUT = "LEMMO_LLM_TIMEOUT_S"


def llm_timeout_option():
    return typer.Option(
        None,
        "--llm-timeout",
        min=0.001,
        max=3600,
        help=f"LLM: overall deadline of each request, in seconds (default: ${ENV_TIMEOUT}, else 60).",
    )


def apply_llm_timeout(seconds: float | None) -> None:
    """Make `seconds` the LLM request deadline of this run (None: keep the environment's)."""
    if seconds is not None:
        os.environ[ENV_TIMEOUT] = repr(float(seconds))
