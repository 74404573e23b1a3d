"""The LLM client: one validated, structured answer per `ask`, through the official `openai` SDK.

Per request: the schema goes in the prompt and, where the endpoint supports it, in `response_format` as a JSON
schema (else JSON mode); the answer is validated with pydantic and an optional caller check, and a rejected answer
gets one repair round that quotes the reason. Each HTTP request has an overall deadline (`timeout_s`, however
slowly the server sends) and a size cap on the answer; a request that runs past it is not retried (a second would
wait as long again). 429 and 5xx are retried with exponential backoff (or the server's Retry-After). Accepted answers are cached on disk by the exact request; usage is booked per stage.
"""

from __future__ import annotations

import json
import logging
import re
import threading
import time
from collections.abc import Callable, Sequence
from typing import TypeVar

import openai
from pydantic import BaseModel, ValidationError

from lemmo.llm import prompts
from lemmo.llm.cache import CacheEntry, ResponseCache, request_key
from lemmo.llm.config import LLMConfig
from lemmo.llm.errors import LLMAnswerError, LLMError
from lemmo.llm.messages import Message, assistant, system, user
from lemmo.llm.usage import StageUsage, UsageLedger
from lemmo.utils.jsonio import validation_problems

log = logging.getLogger(__name__)
T = TypeVar("T", bound=BaseModel)
Validate = Callable[[T], str | None]
"""A caller's semantic check of a parsed answer: None accepts it, a reason rejects it (and goes to the repair)."""
_FENCE = re.compile(r"^\s*```(?:json)?\s*\n(.*?)\n\s*```\s*$", re.DOTALL)
MAX_ANSWER_BYTES = 4 * 2**20
"""Largest response body read (a plan or a condition is a few KB); a larger one is an error, never repaired, so it
is neither held whole nor posted back."""


class DeadlineExceeded(Exception):  # noqa: N818 - an LLMError naming the deadline, never shown as is
    """A request did not complete within its overall deadline."""


class AnswerTooLarge(Exception):  # noqa: N818 - turned into an LLMError naming the endpoint
    """A response body exceeded MAX_ANSWER_BYTES."""


class LLMClient:
    """Asks an OpenAI-compatible chat endpoint for answers that validate against a pydantic schema.

    `sleep` and `clock` are injectable so backoff can be tested without waiting.
    """

    def __init__(
        self,
        config: LLMConfig,
        *,
        ledger: UsageLedger | None = None,
        sleep: Callable[[float], None] = time.sleep,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.config = config
        self.ledger = ledger if ledger is not None else UsageLedger()
        self._sleep = sleep
        self._clock = clock
        self._cache = ResponseCache(config.cache_dir) if config.cache_dir is not None else None
        self._json_schema_refused = config.structured == "json_object"
        self._sdk = openai.OpenAI(
            base_url=config.base_url, api_key=config.key_value(), timeout=config.timeout_s, max_retries=0
        )  # retries are ours: backoff with an injectable sleep

    def close(self) -> None:
        self._sdk.close()

    def __enter__(self) -> LLMClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def uses_json_schema(self) -> bool:
        """Whether requests carry the schema in `response_format` (False once the endpoint refused it)."""
        return not self._json_schema_refused

    def ask(self, stage: str, messages: Sequence[Message], schema: type[T], validate: Validate | None = None) -> T:
        """The answer to `messages` as a `schema` instance, checked by `validate` if given; booked under `stage`.

        Raises `LLMAnswerError` when the answer and its single repair both fail, `LLMError` when the endpoint
        cannot serve the request.
        """
        _check_request(stage, messages, schema)
        usage = self.ledger.stage(stage)
        conversation = self._with_answer_format(messages, schema)
        key = request_key(self._cache_request(conversation, schema))
        cached = self._from_cache(key, schema, validate)
        if cached is not None:
            usage.cache_hits += 1
            return cached
        problems: list[str] = []
        prompt_tokens = completion_tokens = 0
        for round_ in range(2):
            content, finish_reason, tokens = self._complete(stage, conversation, schema, usage)
            prompt_tokens, completion_tokens = prompt_tokens + tokens[0], completion_tokens + tokens[1]
            answer, problem = _check(content, finish_reason, schema, validate)
            if problem is None:
                if self._cache is not None:
                    self._cache.put(
                        CacheEntry(
                            key=key,
                            stage=stage,
                            model=self.config.model,
                            content=content,
                            prompt_tokens=prompt_tokens,
                            completion_tokens=completion_tokens,
                        )
                    )
                return answer
            problems.append(problem)
            log.info("stage %s: answer rejected (%s)", stage, problem)
            if round_ == 0:
                usage.repairs += 1
                conversation = [*conversation, assistant(content), user(prompts.render("repair", problem=problem))]
        raise LLMAnswerError(stage, schema.__name__, problems)

    # request building -----------------------------------------------------------------------------------------
    @staticmethod
    def _with_answer_format(messages: Sequence[Message], schema: type[BaseModel]) -> list[Message]:
        """The messages with the schema stated in the system prompt (every endpoint sees it, JSON mode needs it)."""
        instruction = prompts.render("json_answer", schema=json.dumps(schema.model_json_schema(), indent=1))
        if messages and messages[0].role == "system":
            first = messages[0]
            return [Message("system", f"{first.text}\n\n{instruction}", first.image_urls), *messages[1:]]
        return [system(instruction), *messages]

    def _body(self, conversation: Sequence[Message], schema: type[BaseModel], json_schema: bool) -> dict:
        body: dict = {
            "model": self.config.model,
            "messages": [m.to_wire() for m in conversation],
            "temperature": self.config.temperature,
        }
        if self.config.seed is not None:
            body["seed"] = self.config.seed
        if self.config.max_tokens is not None:
            body["max_tokens"] = self.config.max_tokens
        if json_schema:
            body["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": _schema_name(schema), "schema": schema.model_json_schema(), "strict": False},
            }
        else:
            body["response_format"] = {"type": "json_object"}
        return body

    def _cache_request(self, conversation: Sequence[Message], schema: type[BaseModel]) -> dict:
        """The request as asked for (configured structured mode, not the one a fallback settled on), so a re-run
        of the same question hits the cache whatever this process learnt about the endpoint."""
        body = self._body(conversation, schema, json_schema=self.config.structured != "json_object")
        return {**body, "structured": self.config.structured}

    # one completion, with retries -----------------------------------------------------------------------------
    def _complete(
        self, stage: str, conversation: Sequence[Message], schema: type[BaseModel], usage: StageUsage
    ) -> tuple[str, str | None, tuple[int, int]]:
        images = sum(len(m.image_urls) for m in conversation)
        started = self._clock()
        attempt = 0
        try:
            while True:
                body = self._body(conversation, schema, json_schema=not self._json_schema_refused)
                usage.requests += 1
                usage.images += images
                try:
                    completion = self._post(body)
                except openai.BadRequestError as exc:
                    if self._may_fall_back(exc):
                        self._json_schema_refused = True
                        log.info(
                            "%s refused response_format json_schema; using JSON mode from now on", self.config.base_url
                        )
                        continue
                    raise LLMError(
                        f"stage {stage!r}: {self.config.base_url} rejected the request (HTTP 400): {exc.message}"
                    ) from None
                except (openai.APITimeoutError, DeadlineExceeded):
                    raise LLMError(
                        f"stage {stage!r}: {self.config.base_url} sent no complete answer within "
                        f"timeout_s={self.config.timeout_s:g} s; raise --llm-timeout (LEMMO_LLM_TIMEOUT_S) for a "
                        f"slow model"
                    ) from None
                except (openai.RateLimitError, openai.InternalServerError) as exc:
                    if attempt >= self.config.max_retries:
                        raise LLMError(
                            f"stage {stage!r}: {self.config.base_url} failed {attempt + 1} attempts "
                            f"(max_retries={self.config.max_retries}); last: {_describe(exc)}"
                        ) from None
                    delay = self._backoff(attempt, exc)
                    log.info("stage %s: %s, retrying in %.2f s", stage, _describe(exc), delay)
                    usage.retries += 1
                    attempt += 1
                    self._sleep(delay)
                    continue
                except openai.APIStatusError as exc:
                    raise LLMError(
                        f"stage {stage!r}: {self.config.base_url} refused the request: {_describe(exc)}"
                    ) from None
                except openai.APIConnectionError as exc:
                    raise LLMError(
                        f"stage {stage!r}: cannot reach {self.config.base_url} ({exc.message}); is the "
                        f"server running and the base URL right?"
                    ) from None
                except AnswerTooLarge as exc:
                    raise LLMError(f"stage {stage!r}: {self.config.base_url} {exc}") from None
                except (openai.OpenAIError, ValueError) as exc:  # a body that is not JSON
                    raise LLMError(
                        f"stage {stage!r}: {self.config.base_url} sent a malformed response "
                        f"({type(exc).__name__}: {exc})"
                    ) from None
                break
        finally:
            usage.latency_s += self._clock() - started
        try:  # nothing checks a 200 body's shape; a broken server must not surface as an AttributeError
            choice = completion["choices"][0]
            message = choice["message"]
            content = message.get("content") or message.get("refusal") or ""
            finish_reason = choice.get("finish_reason")
            if not isinstance(content, str):
                raise TypeError(f"message.content is {type(content).__name__}, not text")
        except (AttributeError, IndexError, TypeError, KeyError) as exc:
            raise LLMError(
                f"stage {stage!r}: {self.config.base_url} sent a malformed chat completion "
                f"({type(exc).__name__}: {exc}); expected choices[0].message.content"
            ) from None
        tokens = _token_counts(completion.get("usage"))
        usage.prompt_tokens += tokens[0]
        usage.completion_tokens += tokens[1]
        return content, finish_reason if isinstance(finish_reason, str) else None, tokens

    def _post(self, body: dict) -> dict:
        """One HTTP request within `timeout_s` overall (connecting, waiting and every byte of the answer), its body
        at most MAX_ANSWER_BYTES; the parsed JSON body. The request runs on a worker thread so the deadline holds
        however slowly the server trickles its answer; an abandoned worker stops at its next chunk."""
        outcome: dict[str, object] = {}
        abandoned = threading.Event()
        sdk = self._sdk.with_options(timeout=self.config.timeout_s)

        def run() -> None:
            try:
                with sdk.chat.completions.with_streaming_response.create(**body) as response:
                    chunks, size = [], 0
                    for chunk in response.iter_bytes():
                        if abandoned.is_set():
                            return
                        size += len(chunk)
                        if size > MAX_ANSWER_BYTES:
                            raise AnswerTooLarge(f"sent an answer of more than {MAX_ANSWER_BYTES} bytes")
                        chunks.append(chunk)
                outcome["body"] = b"".join(chunks)
            except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread and raised there
                outcome["error"] = exc

        worker = threading.Thread(target=run, name="lemmo-llm-request", daemon=True)
        worker.start()
        worker.join(self.config.timeout_s)
        if worker.is_alive():
            abandoned.set()
            raise DeadlineExceeded(f"no complete answer within timeout_s={self.config.timeout_s:g} s")
        if "error" in outcome:
            raise outcome["error"]
        parsed = json.loads(outcome["body"])
        if not isinstance(parsed, dict):
            raise ValueError(f"the body is a JSON {type(parsed).__name__}, not an object")
        return parsed

    def _may_fall_back(self, exc: openai.BadRequestError) -> bool:
        text = f"{exc.message} {json.dumps(exc.body, default=str)}"
        return (
            self.config.structured == "auto"
            and not self._json_schema_refused
            and ("response_format" in text or "json_schema" in text)
        )

    def _backoff(self, attempt: int, exc: openai.APIError) -> float:
        """The server's Retry-After if it sent one, else backoff_s * 2**attempt; capped at backoff_max_s."""
        delay = self.config.backoff_s * 2**attempt
        response = getattr(exc, "response", None)
        if response is not None:
            try:
                delay = float(response.headers.get("retry-after", delay))
            except ValueError:
                pass
        return min(max(delay, 0.0), self.config.backoff_max_s)

    def _from_cache(self, key: str, schema: type[T], validate: Validate | None) -> T | None:
        entry = self._cache.get(key) if self._cache is not None else None
        if entry is None:
            return None
        answer, problem = _check(entry.content, "stop", schema, validate)
        if problem is not None:
            log.info("cached answer %s no longer accepted (%s); asking again", key[:12], problem)
        return answer


def _check_request(stage: object, messages: Sequence[object], schema: object) -> None:
    if not isinstance(stage, str) or not stage:
        raise LLMError(f"the stage must be a non-empty name (it books the usage), got {stage!r}")
    if not (isinstance(schema, type) and issubclass(schema, BaseModel)):
        raise LLMError(f"stage {stage!r}: the schema must be a pydantic BaseModel class, got {schema!r}")
    odd = [type(m).__name__ for m in messages if not isinstance(m, Message)]
    if odd or not messages:
        raise LLMError(
            f"stage {stage!r}: expected a non-empty sequence of lemmo.llm.Message (build them with "
            f"system(...) and user(text, *images)), got {odd or 'none'}"
        )


def _check(
    content: str, finish_reason: str | None, schema: type[T], validate: Validate | None
) -> tuple[T | None, str | None]:
    """The parsed answer, or the reason it is not acceptable."""
    match = _FENCE.match(content)
    text = match.group(1) if match else content
    try:
        answer = schema.model_validate_json(text)
    except ValidationError as exc:
        problems = validation_problems(exc, top="answer")
        cut = " (the answer was cut off at max_tokens)" if finish_reason == "length" else ""
        return None, f"not a valid {schema.__name__}{cut}: {problems}"
    if validate is not None:
        reason = validate(answer)
        if reason:
            return None, reason
    return answer, None


def _token_counts(usage: object) -> tuple[int, int]:
    """(prompt, completion) tokens of a body's `usage`; a count that is missing or not a whole number is 0."""

    def count(key: str) -> int:
        value = usage.get(key) if isinstance(usage, dict) else None
        return value if isinstance(value, int) and not isinstance(value, bool) and 0 <= value < 2**53 else 0

    return count("prompt_tokens"), count("completion_tokens")


def _describe(exc: openai.APIError) -> str:
    if isinstance(exc, openai.APIStatusError):
        return f"HTTP {exc.status_code}: {exc.message}"
    return exc.message


def _schema_name(schema: type[BaseModel]) -> str:
    """The name response_format requires: [a-zA-Z0-9_-], at most 64 characters."""
    return re.sub(r"[^a-zA-Z0-9_-]", "_", schema.__name__)[:64] or "answer"
