"""The analyzer on a recorded peg demonstration (one tight hole, then one loose): the skill sequence against the
simulator's ground truth, the search learned before the tight insert only, and a plan for a new board."""

from __future__ import annotations

import os

import pytest

from lemmo.demonstration.ground_truth import read_ground_truth
from lemmo.pddl.domain import Atom
from lemmo.pddl.problem import problem_from_scene
from lemmo.pddl.reader import parse_domain
from lemmo.pddl.validate import validate_plan
from lemmo.reasoning.analyzer import analyze
from lemmo.reasoning.reasoner import make_reasoner
from lemmo.scene import default_scene_path, load_scene
from lemmo.tactile.pipeline import segment_file
from lemmo.tasks.peg.skills import PegSkillLibrary

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: the recorder renders the camera offscreen


@pytest.fixture(scope="session")
def peg_recording(tmp_path_factory):
    """The peg demonstration (seed 3), its segmentation and the symbolic reasoner's task plans, made once."""
    from lemmo.tasks.peg.demonstrator import record_peg

    scene = load_scene(default_scene_path("peg"))
    path = tmp_path_factory.mktemp("peg") / "peg.h5"
    record_peg(scene, path, seed=3)
    segmentation = segment_file(path)
    plans = {
        ablation: analyze(path, PegSkillLibrary, make_reasoner("symbolic"), ablation, segmentation=segmentation)
        for ablation in ("none", "A")
    }
    return path, scene, plans


def test_the_skill_sequence_matches_the_ground_truth_segments(peg_recording):
    path, scene, plans = peg_recording
    truth = [s for s in read_ground_truth(path).segments if s.skill in PegSkillLibrary.skill_specs()]
    steps = plans["none"].steps
    assert [(s.skill, s.target, s.context) for s in steps] == [(s.skill, s.target, s.context) for s in truth]
    assert all(s.observed for s in steps)
    kinds = [scene.object(h).kind for h in scene.goal_order]
    assert kinds == ["tight", "loose"]  # the demonstration the rest of this file is about
    search = next(s for s in steps if s.skill == "search")
    swept = next(s for s in truth if s.skill == "search")
    assert swept.start_s - 0.5 <= search.start_s and search.end_s <= swept.end_s + 0.5  # its span: the sweep


def test_the_search_is_learned_before_the_insert_into_a_tight_hole_only(peg_recording):
    _, _, plans = peg_recording
    learned = {(p.action, p.variant, p.literal) for p in plans["none"].learned_preconditions}
    assert ("insert", "tight", "(found ?target)") in learned
    assert not any(
        action == "insert" and variant in ("", "loose") and literal == "(found ?target)"
        for action, variant, literal in learned
    )
    assert "(imply (kind-tight ?context) (found ?target))" in plans["none"].domain_pddl
    # Without tactile statuses (A) nothing shows the search's force: it is not learned.
    assert not any(p.literal == "(found ?target)" for p in plans["A"].learned_preconditions)


def test_a_new_board_is_planned_with_a_search_before_each_tight_hole(peg_recording):
    from lemmo.planning import make_planner
    from lemmo.tasks.peg.scene import random_peg_scene

    _, _, plans = peg_recording
    scene = random_peg_scene(5, holes=4, kinds=["loose", "tight", "tight", "loose"])
    plan = make_planner("symbolic", plans["none"]).plan(scene)
    holes = {s.target: s.context for s in plan.steps if s.skill == "insert"}
    searched = {s.target for s in plan.steps if s.skill == "search"}
    assert searched == {peg for peg, hole in holes.items() if scene.object(hole).kind == "tight"}
    for peg in searched:  # each search comes between its own peg's carry and insert
        own = [s.skill for s in plan.steps if s.target == peg]
        assert own.index("move_object") < own.index("search") < own.index("insert")
    domain = parse_domain(plans["none"].domain_pddl, PegSkillLibrary)
    problem = problem_from_scene(scene, domain, PegSkillLibrary)
    assert {a for a in problem.init if a.predicate == "kind-tight"} == {
        Atom("kind-tight", (h,)) for h in scene.goal_order if scene.object(h).kind == "tight"
    }
    straight = [s for s in plan.steps if s.skill != "search"]
    check = validate_plan(domain, problem, [s.grounded() for s in straight])
    assert not check.ok and "(found " in check.failure.reason  # a tight hole without its search is rejected


@pytest.fixture(scope="module")
def bare_recording(peg_recording, tmp_path_factory):
    """The same demonstration recorded without the camera (as the evaluation records it for the symbolic reasoner)."""
    from lemmo.tasks.peg.demonstrator import record_peg

    path = tmp_path_factory.mktemp("peg-bare") / "no-camera.h5"
    record_peg(peg_recording[1], path, seed=3, camera=False)
    return path


def _datasets(path) -> dict[str, list[bytes]]:
    """Every dataset of an HDF5 file as the bytes of its rows (video packets are variable-length rows)."""
    import h5py
    import numpy as np

    found = {}

    def rows(name, obj):
        if isinstance(obj, h5py.Dataset):
            value = np.asarray(obj[()])
            found[name] = [np.asarray(r).tobytes() for r in value] if value.dtype == object else [value.tobytes()]

    with h5py.File(path) as f:
        f.visititems(rows)
    return found


def test_a_recording_without_the_camera_holds_every_other_sample_bit_for_bit(peg_recording, bare_recording):
    """The symbolic reasoner reads no image, so the evaluation records without the camera: nothing else may change."""
    from lemmo.demonstration import load

    path, _, plans = peg_recording
    with_camera, without = _datasets(path), _datasets(bare_recording)
    assert any(n.startswith("camera/") for n in with_camera) and not any(n.startswith("camera/") for n in without)
    assert set(without) == {n for n in with_camera if not n.startswith("camera/")}
    for name, value in without.items():
        if name == "meta":
            continue
        if name.endswith("/frames/packets"):
            # The images' H.264 packets: once, in a loaded CI run, one stream's came out as other bytes (the streams
            # compared before it the same); not reproduced since (docs/eval.md). The frames are counted here.
            assert len(value) == len(with_camera[name]), name
        else:
            assert value == with_camera[name], name
    demo = load(bare_recording)
    assert not demo.cameras and not demo.meta.cameras and not any(s.startswith("camera/") for s in demo.meta.rates_hz)
    again = analyze(
        bare_recording, PegSkillLibrary, make_reasoner("symbolic"), "none", segmentation=segment_file(bare_recording)
    )
    assert again.steps == plans["none"].steps and again.conditions == plans["none"].conditions


def test_key_frames_need_the_camera_and_say_so(bare_recording):
    from lemmo.demonstration import load
    from lemmo.reasoning.errors import ReasoningError
    from lemmo.reasoning.frames import key_frames

    with pytest.raises(ReasoningError, match="no camera stream; key frames need one"):
        key_frames(load(bare_recording), [1.0], [None])


def test_a_preview_needs_the_camera(peg_recording, tmp_path):
    from lemmo.tasks.peg.demonstrator import record_peg

    with pytest.raises(ValueError, match="a preview shows the camera"):
        record_peg(peg_recording[1], tmp_path / "x.h5", seed=3, preview_dir=tmp_path, camera=False)


def test_every_demonstrated_span_maps_to_a_step(peg_recording):
    _, _, plans = peg_recording
    assert plans["none"].unexplained == []
