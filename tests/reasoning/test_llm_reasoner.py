"""The LLM reasoner against a real chat-completions server on loopback: what reaches the request, and how each bad
answer or failure ends (a retry, a repair, or a named error; never silently accepted)."""

from __future__ import annotations

import pytest

from lemmo.llm import LLMAnswerError, LLMClient, LLMConfig, LLMError
from lemmo.pddl.skill_domain import domain_from_library
from lemmo.reasoning.analyzer import analyze
from lemmo.reasoning.llm_reasoner import LLMReasoner
from lemmo.tasks.cable.skills import CableSkillLibrary
from support.chat_server import Reply

SEQUENCE = ["move_object", "grasp", "stretch", "insert", "release"]


def _reasoner(server, **config):
    cfg = LLMConfig(base_url=server.base_url, model="test-vlm", max_retries=2, backoff_s=0.0, **config)
    return LLMReasoner(cfg, LLMClient(cfg, sleep=lambda s: None))


def _domain_reply():
    return Reply.answer({"pddl": domain_from_library(CableSkillLibrary).to_pddl()})


def _steps_reply(frames: int):
    steps = []
    for k, clip in enumerate(("clip1", "clip2")):
        for skill in SEQUENCE:
            ctx = clip if skill in ("move_object", "insert") else None
            event = 6 * k + {"move_object": 1, "grasp": 3, "stretch": 4, "insert": 4, "release": 5}[skill]
            steps.append({"event": min(event, frames), "skill": skill, "target": "cable", "env_object": ctx})
    return Reply.answer({"steps": steps})


def _conditions_replies():
    out = []
    for name, value in (("stretch", 9.5), ("insert_U", 2.5), ("insert_C", 4.5)):
        op = ">" if name == "stretch" else "<"
        source = f"def {name}(p, s):\n    threshold_n = 10.0\n    return p.resistance_force_n() {op} threshold_n\n"
        out.append(Reply.answer({"signal": "resistance_force_n", "source": source}))
        out.append(Reply.answer({"thresholds": {"threshold_n": value}}))
    return out


def _user_parts(request):
    content = request.body["messages"][-1]["content"]
    return content if isinstance(content, list) else [{"type": "text", "text": content}]


def test_the_full_pipeline_sends_key_frames_with_statuses_and_plots(chat_server, cable_demo):
    demo, segmentation = cable_demo
    frames = len(segmentation.key_timestamps_s)
    chat_server.script(_domain_reply(), _steps_reply(frames), *_conditions_replies())
    plan = analyze(demo, "cable", _reasoner(chat_server), segmentation=segmentation)
    assert [s.skill for s in plan.steps] == SEQUENCE * 2
    skills_request = chat_server.requests[1]
    parts = _user_parts(skills_request)
    images = [p for p in parts if p["type"] == "image_url"]
    assert len(images) == frames and all(p["image_url"]["url"].startswith("data:image/png;base64,") for p in images)
    assert "follower: grasped" in parts[0]["text"] and "the blue curve in the view is the cable" in parts[0]["text"]
    update = chat_server.requests[3]
    assert sum(p["type"] == "image_url" for p in _user_parts(update)) == 1  # the F/T plot
    assert plan.condition("insert", "U").updated.thresholds == {"threshold_n": 2.5}
    stages = plan.provenance.stages
    assert stages["skills"].images == frames and stages["conditions"].requests == 6
    assert len(stages["translate"].prompt_hashes) == 1 and plan.provenance.model == "test-vlm"


def test_ablation_a_sends_no_status_and_d_sends_no_frames(chat_server, cable_demo):
    demo, segmentation = cable_demo
    frames = len(segmentation.key_timestamps_s)
    chat_server.script(_domain_reply(), _steps_reply(frames), *_conditions_replies())
    analyze(demo, "cable", _reasoner(chat_server), "A", segmentation=segmentation)
    text = _user_parts(chat_server.requests[1])[0]["text"]
    assert "status not available" in text and "grasped" not in text.split("The demonstration")[1]
    d_steps = [
        {"skill": s, "target": "cable", "env_object": "clip1" if s in ("move_object", "insert") else None}
        for s in SEQUENCE
    ]
    chat_server.script(_domain_reply(), Reply.answer({"steps": d_steps}), *_conditions_replies()[::2])
    plan = analyze(demo, "cable", _reasoner(chat_server), "D", segmentation=segmentation)
    request = chat_server.requests[-4]
    assert not any(p["type"] == "image_url" for p in _user_parts(request))
    assert "No demonstration is available" in _user_parts(request)[0]["text"]
    assert all(c.updated is None for c in plan.conditions)


@pytest.mark.parametrize(
    "bad, reason",
    [
        ("not json at all", "not a valid SkillSequenceAnswer"),
        ({"steps": [{"event": 1, "skill": "teleport", "target": "cable"}]}, "unknown skill 'teleport'"),
        (
            {"steps": [{"event": 1, "skill": "insert", "target": "cable", "env_object": "clip9"}]},
            "'clip9' is not an object",
        ),
    ],
)
def test_a_bad_skill_answer_is_repaired_with_its_reason(chat_server, cable_demo, bad, reason):
    demo, segmentation = cable_demo
    frames = len(segmentation.key_timestamps_s)
    chat_server.script(_domain_reply(), Reply.answer(bad), _steps_reply(frames), *_conditions_replies())
    plan = analyze(demo, "cable", _reasoner(chat_server), segmentation=segmentation)
    repair = chat_server.requests[2].body["messages"][-1]["content"]
    assert reason in repair and [s.skill for s in plan.steps] == SEQUENCE * 2


def test_a_condition_escaping_the_sandbox_is_repaired_then_refused(chat_server):
    escape = "def stretch(p, s):\n    import os\n    return os.system('rm -rf /') == 0\n"
    chat_server.script(
        Reply.answer({"signal": "resistance_force_n", "source": escape}),
        Reply.answer({"signal": "resistance_force_n", "source": "p.__class__ is None"}),
    )
    reasoner = _reasoner(chat_server)
    from lemmo.reasoning.condition_source import slots

    slot = next(s for s in slots(CableSkillLibrary) if s.skill == "stretch")
    with pytest.raises(LLMAnswerError, match="sandbox rejects"):
        reasoner.initial_condition(CableSkillLibrary, domain_from_library(CableSkillLibrary), slot)
    assert "conditions cannot import modules" in chat_server.requests[1].body["messages"][-1]["content"]


def test_a_deeply_nested_condition_triggers_the_repair_round(chat_server):
    nested = (
        "def stretch(p, s):\n    threshold_n = 10.0\n    return "
        + "not " * 1500
        + "p.resistance_force_n() > threshold_n\n"
    )
    good = "def stretch(p, s):\n    threshold_n = 10.0\n    return p.resistance_force_n() > threshold_n\n"
    chat_server.script(
        Reply.answer({"signal": "resistance_force_n", "source": nested}),
        Reply.answer({"signal": "resistance_force_n", "source": good}),
    )
    from lemmo.reasoning.condition_source import slots

    slot = next(s for s in slots(CableSkillLibrary) if s.skill == "stretch")
    initial = _reasoner(chat_server).initial_condition(CableSkillLibrary, domain_from_library(CableSkillLibrary), slot)
    assert initial.version.thresholds == {"threshold_n": 10.0}
    assert "syntax nodes, more than" in chat_server.requests[1].body["messages"][-1]["content"]


def test_a_domain_that_does_not_match_the_library_is_repaired(chat_server):
    broken = domain_from_library(CableSkillLibrary).to_pddl().replace("(:action stretch", "(:action stretchh")
    chat_server.script(Reply.answer({"pddl": broken}), _domain_reply())
    domain = _reasoner(chat_server).translate(CableSkillLibrary)
    assert domain.action("stretch") is not None
    assert "names no skill" in chat_server.requests[1].body["messages"][-1]["content"]


def test_a_429_is_retried_and_a_timeout_ends_in_a_named_error(chat_server):
    chat_server.script(Reply.failure(429, "slow down", headers={"Retry-After": "0"}), _domain_reply())
    reasoner = _reasoner(chat_server)
    assert reasoner.translate(CableSkillLibrary).name == "cable"
    assert reasoner.usage()["translate"].requests == 2
    chat_server.script(Reply.answer({"pddl": "x"}, delay_s=1.0))  # not retried: a second would wait as long
    with pytest.raises(LLMError, match=r"stage 'translate': .* no complete answer within timeout_s=0.2 s"):
        _reasoner(chat_server, timeout_s=0.2).translate(CableSkillLibrary)
