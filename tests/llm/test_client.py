"""LLMClient against a real chat-completions server on loopback: the request as sent, validation and repair,
retries, the JSON-schema fallback, the cache, the usage ledger, and the key staying out of everything but the
Authorization header."""

from __future__ import annotations

import base64
import json
import logging
import socket
import time

import cv2
import numpy as np
import pytest
from pydantic import BaseModel

from lemmo.llm import LLMAnswerError, LLMClient, LLMConfig, LLMError, system, user
from support.chat_server import Reply

KEY = "sk-test-9f8e7d6c5b4a-never-log-me"


class SkillChoice(BaseModel):
    skill: str
    target: str


GOOD = {"skill": "insert", "target": "clip_1"}


@pytest.fixture
def sleeps():
    return []


@pytest.fixture
def make_client(chat_server, tmp_path, sleeps):
    """A client on the loopback server with a cache under tmp_path; sleeps are recorded, not waited. The default
    timeout is far above a loopback answer on a loaded host; tests of the timeout set their own."""
    clients = []

    def make(clock=time.monotonic, **options) -> LLMClient:
        config = LLMConfig(
            **{
                "model": "test-model",
                "base_url": chat_server.base_url,
                "api_key": KEY,
                "timeout_s": 10.0,
                "max_retries": 2,
                "cache_dir": tmp_path / "cache",
                **options,
            }
        )
        clients.append(LLMClient(config, sleep=sleeps.append, clock=clock))
        return clients[-1]

    yield make
    for client in clients:
        client.close()


def ask(client: LLMClient, *images, validate=None, stage: str = "skills") -> SkillChoice:
    messages = [system("You name the skill the demonstrator performed."), user("Which skill is this?", *images)]
    return client.ask(stage, messages, SkillChoice, validate=validate)


def decode_png_url(url: str) -> np.ndarray:
    prefix = "data:image/png;base64,"
    assert url.startswith(prefix)
    return cv2.cvtColor(
        cv2.imdecode(np.frombuffer(base64.b64decode(url[len(prefix) :]), np.uint8), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB
    )


def test_text_images_schema_and_parameters_reach_the_request_body_as_sent(chat_server, make_client):
    frame = np.zeros((12, 16, 3), np.uint8)
    frame[:, :8] = (255, 0, 0)  # left half red (RGB)
    ok, png = cv2.imencode(".png", np.full((5, 5, 3), 77, np.uint8))
    chat_server.script(Reply.answer(GOOD))
    answer = ask(make_client(), frame, png.tobytes())
    assert answer == SkillChoice(**GOOD)

    (request,) = chat_server.requests
    assert request.path == "/v1/chat/completions"
    assert request.headers["authorization"] == f"Bearer {KEY}"
    body = request.body
    assert (body["model"], body["temperature"], body["seed"]) == ("test-model", 0.0, 0)
    assert body["response_format"]["type"] == "json_schema"
    assert body["response_format"]["json_schema"]["schema"] == SkillChoice.model_json_schema()
    sys_msg, user_msg = body["messages"]
    assert sys_msg["role"] == "system" and sys_msg["content"].startswith("You name the skill")
    assert '"skill"' in sys_msg["content"]  # the schema is stated in the prompt as well
    text, first, second = user_msg["content"]
    assert text == {"type": "text", "text": "Which skill is this?"}
    np.testing.assert_array_equal(decode_png_url(first["image_url"]["url"]), frame)
    assert base64.b64decode(second["image_url"]["url"].split(",", 1)[1]) == png.tobytes()


def test_malformed_json_gets_one_repair_round_that_quotes_the_error(chat_server, make_client):
    chat_server.script(Reply.answer('{"skill": "insert", '), Reply.answer(GOOD))
    client = make_client()
    assert ask(client) == SkillChoice(**GOOD)
    assert len(chat_server.requests) == 2
    follow_up = chat_server.requests[1].body["messages"]
    assert follow_up[-2] == {"role": "assistant", "content": '{"skill": "insert", '}
    assert follow_up[-1]["role"] == "user" and "Invalid JSON" in follow_up[-1]["content"]
    usage = client.ledger.stage("skills")
    assert (usage.requests, usage.repairs, usage.prompt_tokens, usage.completion_tokens) == (2, 1, 22, 14)


def test_an_answer_missing_a_field_is_repaired_with_the_field_named(chat_server, make_client):
    chat_server.script(Reply.answer({"skill": "insert"}), Reply.answer(GOOD))
    assert ask(make_client()) == SkillChoice(**GOOD)
    assert "target: Field required" in chat_server.requests[1].body["messages"][-1]["content"]


def test_two_invalid_answers_give_a_clear_error(chat_server, make_client):
    chat_server.script(Reply.answer("I think it is insert."), Reply.answer({"skill": 3}))
    with pytest.raises(LLMAnswerError) as info:
        ask(make_client())
    err = info.value
    assert err.stage == "skills" and err.schema == "SkillChoice" and len(err.problems) == 2
    assert "Invalid JSON" in err.problems[0] and "skill" in err.problems[1]
    assert "after one repair round" in str(err)


def test_a_validate_rejection_goes_into_the_repair_round(chat_server, make_client):
    skills = {"insert", "grasp", "stretch"}

    def known_skill(answer: SkillChoice) -> str | None:
        return None if answer.skill in skills else f"unknown skill {answer.skill!r}; choose one of {sorted(skills)}"

    chat_server.script(Reply.answer({"skill": "teleport", "target": "clip_1"}), Reply.answer(GOOD))
    assert ask(make_client(), validate=known_skill) == SkillChoice(**GOOD)
    assert "unknown skill 'teleport'" in chat_server.requests[1].body["messages"][-1]["content"]


def test_a_fenced_json_answer_is_accepted(chat_server, make_client):
    chat_server.script(Reply.answer("```json\n" + json.dumps(GOOD) + "\n```"))
    assert ask(make_client()) == SkillChoice(**GOOD)


def test_429_is_retried_after_the_servers_retry_after(chat_server, make_client, sleeps):
    chat_server.script(Reply.failure(429, "slow down", headers={"Retry-After": "0.25"}), Reply.answer(GOOD))
    client = make_client()
    assert ask(client) == SkillChoice(**GOOD)
    assert sleeps == [0.25]
    usage = client.ledger.stage("skills")
    assert (usage.requests, usage.retries) == (2, 1)


def test_500_is_retried_with_backoff(chat_server, make_client, sleeps):
    chat_server.script(Reply.failure(500, "overloaded"), Reply.answer(GOOD))
    assert ask(make_client(backoff_s=0.5)) == SkillChoice(**GOOD)
    assert sleeps == [0.5]


def test_a_request_past_its_deadline_is_not_retried(chat_server, make_client, sleeps):
    chat_server.script(Reply.answer(GOOD, delay_s=1.0), Reply.answer({"skill": "grasp", "target": "cable"}))
    with pytest.raises(LLMError, match=r"no complete answer within timeout_s=0.2 s"):
        ask(make_client(timeout_s=0.2))
    assert sleeps == [] and len(chat_server.requests) == 1  # a second request would wait as long again


def test_exhausted_retries_give_a_clear_error_with_exponential_backoff(chat_server, make_client, sleeps):
    chat_server.script(*[Reply.failure(503, "maintenance")] * 3)
    with pytest.raises(LLMError, match=r"failed 3 attempts \(max_retries=2\); last: HTTP 503: .*maintenance"):
        ask(make_client(backoff_s=1.0))
    assert sleeps == [1.0, 2.0]


def test_a_client_error_is_not_retried(chat_server, make_client, sleeps):
    chat_server.script(Reply.failure(401, "invalid api key"), Reply.answer(GOOD))
    with pytest.raises(LLMError, match="HTTP 401"):
        ask(make_client())
    assert len(chat_server.requests) == 1 and sleeps == []


@pytest.mark.parametrize(
    "body", ['{"choices": "oops"}', '{"choices": []}', '{"object": "chat.completion"}', "not json at all"]
)
def test_a_malformed_completion_is_an_error_naming_the_endpoint(chat_server, make_client, body):
    chat_server.script(Reply.raw(body))
    with pytest.raises(LLMError, match=f"{chat_server.base_url} sent a malformed"):
        ask(make_client())


@pytest.mark.parametrize(
    "stage,messages,schema,message",
    [
        ("", [user("q")], SkillChoice, "stage must be a non-empty name"),
        ("skills", [{"role": "user", "content": "q"}], SkillChoice, r"lemmo.llm.Message .*got \['dict'\]"),
        ("skills", [], SkillChoice, "non-empty sequence"),
        ("skills", [user("q")], dict, "pydantic BaseModel class"),
    ],
)
def test_a_malformed_ask_is_an_error_before_any_request(chat_server, make_client, stage, messages, schema, message):
    with pytest.raises(LLMError, match=message):
        make_client().ask(stage, messages, schema)
    assert chat_server.requests == []


def test_an_unreachable_endpoint_is_named():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # closed again when the block ends: nothing listens there
    client = LLMClient(LLMConfig(model="m", base_url=f"http://127.0.0.1:{port}/v1", timeout_s=0.5))
    with pytest.raises(LLMError, match=f"cannot reach http://127.0.0.1:{port}/v1"):
        ask(client)


def test_json_schema_refused_falls_back_to_json_mode_and_remembers(chat_server, make_client):
    chat_server.script(
        Reply.failure(400, "response_format of type json_schema is not supported"),
        Reply.answer(GOOD),
        Reply.answer({"skill": "grasp", "target": "cable"}),
    )
    client = make_client()
    assert ask(client) == SkillChoice(**GOOD)
    assert not client.uses_json_schema
    assert [r.body["response_format"]["type"] for r in chat_server.requests] == ["json_schema", "json_object"]
    ask(client, np.zeros((4, 4, 3), np.uint8))  # another question: straight to JSON mode
    assert chat_server.requests[2].body["response_format"] == {"type": "json_object"}


def test_an_explicit_json_schema_mode_does_not_fall_back(chat_server, make_client):
    chat_server.script(Reply.failure(400, "response_format of type json_schema is not supported"))
    with pytest.raises(LLMError, match="HTTP 400"):
        ask(make_client(structured="json_schema"))


def test_json_object_mode_states_the_schema_in_the_prompt(chat_server, make_client):
    chat_server.script(Reply.answer(GOOD))
    ask(make_client(structured="json_object"))
    body = chat_server.requests[0].body
    assert body["response_format"] == {"type": "json_object"}
    assert json.dumps(SkillChoice.model_json_schema(), indent=1) in body["messages"][0]["content"]


def test_a_cache_hit_makes_no_request_and_returns_the_identical_answer(chat_server, make_client):
    frame = np.full((8, 8, 3), 40, np.uint8)
    chat_server.script(Reply.answer(GOOD))
    first = ask(make_client(), frame)
    rerun = make_client()  # a new process would build a new client on the same cache directory
    assert ask(rerun, frame) == first
    assert len(chat_server.requests) == 1
    usage = rerun.ledger.stage("skills")
    assert (usage.cache_hits, usage.requests, usage.prompt_tokens) == (1, 0, 0)


def test_another_image_or_schema_is_another_request(chat_server, make_client):
    chat_server.script(Reply.answer(GOOD), Reply.answer({"skill": "grasp", "target": "cable"}))
    client = make_client()
    ask(client, np.full((8, 8, 3), 40, np.uint8))
    assert ask(client, np.full((8, 8, 3), 41, np.uint8)).skill == "grasp"
    assert len(chat_server.requests) == 2


def test_a_cached_answer_the_callers_check_now_rejects_is_asked_again(chat_server, make_client):
    chat_server.script(Reply.answer(GOOD), Reply.answer({"skill": "grasp", "target": "cable"}))
    ask(make_client())
    answer = ask(make_client(), validate=lambda a: None if a.skill == "grasp" else "insert is not possible here")
    assert answer.skill == "grasp" and len(chat_server.requests) == 2


def test_the_key_is_sent_but_never_cached_logged_or_booked(chat_server, make_client, tmp_path, caplog):
    caplog.set_level(logging.DEBUG)  # every logger, the SDK's and httpx's included
    chat_server.script(
        Reply.failure(400, "unknown field response_format"),
        Reply.failure(429, "later"),
        Reply.answer("no json"),
        Reply.answer(GOOD),
    )
    client = make_client()
    ask(client, np.zeros((4, 4, 3), np.uint8))
    assert all(r.headers["authorization"] == f"Bearer {KEY}" for r in chat_server.requests)
    files = [p for p in (tmp_path / "cache").rglob("*") if p.is_file()]
    assert files, "the answer should have been cached"
    assert not [p for p in files if KEY.encode() in p.read_bytes()]
    assert caplog.records and KEY not in caplog.text
    assert KEY not in json.dumps(client.ledger.as_dict())
    assert KEY not in repr(client.config) and KEY not in client.config.model_dump_json()


def test_usage_is_booked_per_stage_with_a_total(chat_server, make_client):
    clock = iter([0.0, 1.5, 10.0, 10.25])
    chat_server.script(
        Reply.answer(GOOD, prompt_tokens=100, completion_tokens=20),
        Reply.answer(GOOD, prompt_tokens=30, completion_tokens=5),
    )
    client = make_client(clock=lambda: next(clock))  # two asks, 1.5 s and 0.25 s on the endpoint
    ask(client, np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 3), np.uint8), stage="skills")
    ask(client, stage="conditions")
    stages = client.ledger.stages
    assert (stages["skills"].prompt_tokens, stages["skills"].images, stages["skills"].latency_s) == (100, 2, 1.5)
    assert (stages["conditions"].completion_tokens, stages["conditions"].latency_s) == (5, 0.25)
    total = client.ledger.total()
    assert (total.prompt_tokens, total.completion_tokens, total.requests, total.images) == (130, 25, 2, 2)
    assert total.latency_s == pytest.approx(1.75)


def test_a_server_trickling_its_answer_ends_in_a_named_error_at_the_overall_deadline(chat_server, make_client, sleeps):
    chat_server.script(
        Reply.answer(GOOD, trickle_s=0.05),  # each byte well within a per-read timeout; the whole far beyond 0.5 s
        Reply.answer({"skill": "grasp", "target": "cable"}),
    )
    started = time.monotonic()
    with pytest.raises(LLMError, match=r"sent no complete answer within timeout_s=0.5 s; raise --llm-timeout"):
        ask(make_client(timeout_s=0.5))
    assert time.monotonic() - started < 0.5 + 0.5
    assert len(chat_server.requests) == 1 and sleeps == []


def test_an_oversized_answer_is_an_error_not_repaired(chat_server, make_client):
    from lemmo.llm.client import MAX_ANSWER_BYTES

    chat_server.script(Reply.answer("x" * (MAX_ANSWER_BYTES + 1)))
    with pytest.raises(LLMError, match=f"an answer of more than {MAX_ANSWER_BYTES} bytes"):
        ask(make_client(timeout_s=10.0))
    assert len(chat_server.requests) == 1  # never posted back in a repair round


@pytest.mark.parametrize("tokens", ['"many"', "null", "-5", "1e400", "[1]", "true"])
def test_a_non_numeric_token_count_is_booked_as_zero(chat_server, make_client, tokens):
    body = json.dumps(
        {"choices": [{"message": {"content": json.dumps(GOOD)}, "finish_reason": "stop"}], "usage": {}}
    ).replace('"usage": {}', f'"usage": {{"prompt_tokens": {tokens}, "completion_tokens": 3}}')
    chat_server.script(Reply.raw(body))
    client = make_client()
    assert ask(client) == SkillChoice(**GOOD)
    assert client.ledger.stage("skills").prompt_tokens == 0 and client.ledger.stage("skills").completion_tokens == 3


def test_the_deadline_comes_from_the_environment():
    from lemmo.llm.config import ENV_TIMEOUT

    assert LLMConfig.from_environment({ENV_TIMEOUT: "7.5"}, model="m").timeout_s == 7.5
    assert LLMConfig.from_environment({ENV_TIMEOUT: "7.5"}, model="m", timeout_s=2.0).timeout_s == 2.0
    with pytest.raises(LLMError, match="timeout_s"):
        LLMConfig.from_environment({ENV_TIMEOUT: "soon"}, model="m")
