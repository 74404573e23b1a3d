from lemmo.eval.reference import Step, judge
from lemmo.tasks.cable.scene import random_cable_scene
from lemmo.tasks.cap.scene import random_cap_scene


def cable_plan(clips, skip=()):
    steps = []
    for clip in clips:
        for skill, context in (
            ("move_object", clip),
            ("grasp", None),
            ("stretch", None),
            ("insert", clip),
            ("release", None),
        ):
            if (skill, clip) not in skip:
                steps.append(Step(skill, "cable", context))
    return steps


def cap_plan(caps, strokes=1):
    steps = []
    for cap in caps:
        steps += [Step("grasp", cap), Step("move_object", cap, "bottle"), Step("tighten", cap, "bottle")]
        for _ in range(strokes - 1):
            steps += [Step("release", cap), Step("grasp", cap), Step("tighten", cap, "bottle")]
        steps.append(Step("release", cap))
    return steps


def test_a_correct_cable_plan_is_reasonable():
    scene = random_cable_scene(3, 3)
    assert judge(scene, cable_plan(scene.goal_order)).reasonable


def test_a_cable_plan_missing_a_stretch_is_not():
    scene = random_cable_scene(3, 3)
    verdict = judge(scene, cable_plan(scene.goal_order, skip={("stretch", "clip2")}))
    assert not verdict.reasonable and "without a stretch" in verdict.reason and verdict.step == 7


def test_a_cable_plan_missing_a_clip_or_out_of_order_is_not():
    scene = random_cable_scene(3, 3)
    missing = judge(scene, cable_plan(scene.goal_order[:2]))
    assert not missing.reasonable and "clip3 not inserted" in missing.reason
    swapped = judge(scene, cable_plan(["clip2", "clip1", "clip3"]))
    assert not swapped.reasonable and "goal order" in swapped.reason


def test_carrying_on_while_the_follower_holds_is_not_reasonable_but_a_final_hold_is():
    scene = random_cable_scene(3, 2)
    no_release = judge(scene, cable_plan(scene.goal_order, skip={("release", "clip1")}))
    assert not no_release.reasonable and "follower still holds" in no_release.reason
    assert judge(scene, cable_plan(scene.goal_order)[:-1]).reasonable


def test_cap_plans_inner_before_outer_over_several_strokes():
    scene = random_cap_scene(1)
    inner, outer = scene.goal_order
    assert judge(scene, cap_plan([inner, outer])).reasonable
    assert judge(scene, cap_plan([inner, outer], strokes=3)).reasonable
    wrong = judge(scene, cap_plan([outer, inner]))
    assert not wrong.reasonable and "must be seated next" in wrong.reason
    untightened = [s for s in cap_plan([inner, outer]) if not (s.skill == "tighten" and s.target == inner)]
    assert not judge(scene, untightened).reasonable


def test_unknown_skills_and_empty_plans_are_not_reasonable():
    scene = random_cable_scene(0, 1)
    assert not judge(scene, []).reasonable
    assert "no skill" in judge(scene, [Step("wiggle", "cable")]).reason
