"""Errors of the LLM client: bad configuration, a request the endpoint did not serve, an answer that stayed invalid."""

from __future__ import annotations

from lemmo.errors import LemmoError


class LLMError(LemmoError):
    """An LLM request failed: the endpoint refused or kept failing, or its answer stayed invalid after repair."""


class LLMConfigError(LLMError):
    """The LLM options or environment are incomplete or malformed (a missing model, a malformed URL, ...)."""


class LLMAnswerError(LLMError):
    """The model's answer did not validate, nor did its answer to the single repair round."""

    def __init__(self, stage: str, schema: str, problems: list[str]):
        self.stage = stage
        self.schema = schema
        self.problems = tuple(problems)
        listed = "\n".join(f"  attempt {i + 1}: {p}" for i, p in enumerate(self.problems))
        super().__init__(f"stage {stage!r}: the answer did not validate as {schema} after one repair round:\n{listed}")
