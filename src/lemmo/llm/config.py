"""Which endpoint and model the LLM reasoner talks to, from options or the environment.

Any OpenAI-compatible chat endpoint works (OpenAI, vLLM, Ollama, llama.cpp server, LM Studio, ...): only
`base_url`, `model` and, where the server checks one, the key differ. The key is a `SecretStr`, so it never shows
in a repr, a log line or a dumped config.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, SecretStr, ValidationError, field_validator

from lemmo.llm.errors import LLMConfigError
from lemmo.utils.jsonio import validation_problems

DEFAULT_BASE_URL = "https://api.openai.com/v1"
ENV_BASE_URL = "LEMMO_LLM_BASE_URL"
ENV_MODEL = "LEMMO_LLM_MODEL"
ENV_API_KEYS = ("LEMMO_LLM_API_KEY", "OPENAI_API_KEY")
ENV_CACHE_DIR = "LEMMO_LLM_CACHE_DIR"
ENV_TIMEOUT = "LEMMO_LLM_TIMEOUT_S"

StructuredMode = Literal["auto", "json_schema", "json_object"]
"""`json_schema`: the endpoint enforces the schema; `json_object`: JSON mode, the schema goes in the prompt;
`auto`: json_schema, falling back to json_object (remembered) when the endpoint rejects it."""


class LLMConfig(BaseModel):
    """Everything that decides how a request is made. Build it with `LLMConfig.from_environment(...)`."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    model: str = Field(min_length=1)
    base_url: str = DEFAULT_BASE_URL
    api_key: SecretStr | None = None
    timeout_s: float = Field(60.0, gt=0, le=3600, description="overall deadline of one HTTP request, seconds")
    max_retries: int = Field(4, ge=0, le=20)
    backoff_s: float = Field(1.0, ge=0)
    backoff_max_s: float = Field(30.0, ge=0)
    structured: StructuredMode = "auto"
    cache_dir: Path | None = None
    temperature: float = Field(0.0, ge=0, le=2)
    seed: int | None = 0
    max_tokens: int | None = Field(None, gt=0)

    @field_validator("base_url")
    @classmethod
    def _http_url(cls, value: str) -> str:
        if not value.startswith(("http://", "https://")):
            raise ValueError(f"expected an http:// or https:// URL, got {value!r}")
        return value.rstrip("/")

    @classmethod
    def from_environment(cls, environ: Mapping[str, str] | None = None, **options: object) -> LLMConfig:
        """Options win; missing ones come from LEMMO_LLM_BASE_URL, LEMMO_LLM_MODEL, LEMMO_LLM_API_KEY (else
        OPENAI_API_KEY), LEMMO_LLM_CACHE_DIR and LEMMO_LLM_TIMEOUT_S. Options set to None count as missing."""
        env = os.environ if environ is None else environ
        values = {k: v for k, v in options.items() if v is not None}
        fallbacks = {
            "base_url": env.get(ENV_BASE_URL),
            "model": env.get(ENV_MODEL),
            "api_key": next((env[k] for k in ENV_API_KEYS if env.get(k)), None),
            "cache_dir": env.get(ENV_CACHE_DIR),
            "timeout_s": env.get(ENV_TIMEOUT),
        }
        for key, value in fallbacks.items():
            if key not in values and value:
                values[key] = value
        if "model" not in values:
            raise LLMConfigError(
                f"no LLM model given: pass model=... (or llm:MODEL as the reasoner) or set {ENV_MODEL}"
            )
        try:
            return cls(**values)
        except ValidationError as exc:
            raise LLMConfigError(f"bad LLM configuration: {validation_problems(exc)}") from None

    def key_value(self) -> str:
        """The key to send; servers that check none (Ollama, llama.cpp, vLLM by default) get a placeholder."""
        return self.api_key.get_secret_value() if self.api_key else "no-key"
