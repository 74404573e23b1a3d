"""LLMConfig from options and the environment, the key kept secret, and the reasoner spec string."""

from __future__ import annotations

from pathlib import Path

import pytest

from lemmo.llm import LLMConfig, LLMConfigError
from lemmo.llm.config import DEFAULT_BASE_URL


def test_options_win_over_the_environment():
    env = {"LEMMO_LLM_BASE_URL": "http://env:8000/v1", "LEMMO_LLM_MODEL": "env-model", "LEMMO_LLM_API_KEY": "k-env"}
    config = LLMConfig.from_environment(env, model="gpt-4o", base_url="http://localhost:11434/v1/", api_key="k-opt")
    assert (config.model, config.base_url, config.key_value()) == ("gpt-4o", "http://localhost:11434/v1", "k-opt")


def test_missing_options_come_from_the_environment():
    env = {
        "LEMMO_LLM_BASE_URL": "http://vllm:8000/v1",
        "LEMMO_LLM_MODEL": "qwen2-vl",
        "OPENAI_API_KEY": "k-openai",
        "LEMMO_LLM_CACHE_DIR": "/tmp/lemmo-cache",
    }
    config = LLMConfig.from_environment(env, model=None)
    assert (config.model, config.base_url, config.key_value()) == ("qwen2-vl", "http://vllm:8000/v1", "k-openai")
    assert config.cache_dir == Path("/tmp/lemmo-cache")


def test_the_lemmo_key_wins_over_the_openai_key_and_no_key_gets_a_placeholder():
    both = {"LEMMO_LLM_API_KEY": "k-lemmo", "OPENAI_API_KEY": "k-openai"}
    assert LLMConfig.from_environment(both, model="m").key_value() == "k-lemmo"
    local = LLMConfig.from_environment({}, model="llava")
    assert local.api_key is None and local.key_value() == "no-key" and local.base_url == DEFAULT_BASE_URL


def test_defaults_are_deterministic_sampling_and_auto_structured_output():
    config = LLMConfig(model="m")
    assert (config.temperature, config.seed, config.structured) == (0.0, 0, "auto")


def test_the_key_never_shows_in_a_repr_or_a_dump():
    config = LLMConfig(model="m", api_key="sk-very-secret")
    assert "sk-very-secret" not in repr(config) and "sk-very-secret" not in str(config)
    assert "sk-very-secret" not in config.model_dump_json()


def test_a_missing_model_is_an_error_that_says_how_to_give_one():
    with pytest.raises(LLMConfigError, match="LEMMO_LLM_MODEL"):
        LLMConfig.from_environment({})


@pytest.mark.parametrize(
    "options,message",
    [
        ({"base_url": "localhost:8000"}, "base_url: Value error, expected an http:// or https:// URL"),
        ({"timeout_s": 0}, "timeout_s: Input should be greater than 0"),
        ({"structured": "xml"}, "structured: Input should be 'auto', 'json_schema' or 'json_object'"),
        ({"temprature": 0.5}, "temprature: Extra inputs are not permitted"),
    ],
)
def test_bad_options_are_errors_naming_the_field(options, message):
    with pytest.raises(LLMConfigError, match=message):
        LLMConfig.from_environment({}, model="m", **options)
