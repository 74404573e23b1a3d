"""The LLM side of the reasoner: a client for any OpenAI-compatible chat endpoint with validated structured
answers, retries, an on-disk cache and a usage ledger; messages with images; prompt templates."""

from lemmo.llm.cache import CacheEntry, ResponseCache, request_key
from lemmo.llm.client import LLMClient, Validate
from lemmo.llm.config import LLMConfig, StructuredMode
from lemmo.llm.errors import LLMAnswerError, LLMConfigError, LLMError
from lemmo.llm.messages import Message, assistant, image_data_url, system, user
from lemmo.llm.usage import StageUsage, UsageLedger

__all__ = [
    "CacheEntry",
    "LLMAnswerError",
    "LLMClient",
    "LLMConfig",
    "LLMConfigError",
    "LLMError",
    "Message",
    "ResponseCache",
    "StageUsage",
    "StructuredMode",
    "UsageLedger",
    "Validate",
    "assistant",
    "image_data_url",
    "request_key",
    "system",
    "user",
]
