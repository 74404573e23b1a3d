"""The tactile truth from pad loads: true events per robot (fingers merged, short loads and chatter none) and true
patterns per sensor and frame."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.demonstration.ground_truth import PadLoadTrack
from lemmo.eval.tactile_truth import TruthParams, true_events, true_patterns
from lemmo.sim.tactile import LoadPhase, LoadScript, PadLoad, pattern_labels, status_changes, task_script
from lemmo.tactile.patterns import Pattern
from support.pad_loads import FPS, fingers, track


@pytest.mark.parametrize("kind", ["pull", "twist"])
def test_scripted_loads_give_the_scripts_events_in_order_and_near_their_times(kind):
    events = true_events("leader", fingers(kind))
    expected = status_changes(task_script(kind))
    assert [e.status.value for e in events] == [status for _, status in expected]
    for event, (t, _) in zip(events, expected):
        assert abs(event.t_s - t) <= 0.15, (event, t)
    assert {e.robot for e in events} == {"leader"}


def test_a_contact_at_the_start_is_no_grasp_and_a_one_frame_jolt_is_no_event():
    grip = PadLoad(20.0)
    jolt = PadLoad(20.0, shear_force_n=(6.0, 0.0), torsion_nm=0.05)
    script = LoadScript(
        (
            LoadPhase(1.0, grip),
            LoadPhase(0.04, jolt),
            LoadPhase(0.04, grip),
            LoadPhase(1.0, grip),
            LoadPhase(0.1, PadLoad()),
            LoadPhase(0.5, PadLoad()),
        ),
        start=grip,
    )
    events = true_events("robot", {"left": track(script)})
    assert [e.status.value for e in events] == ["released", "contact_ended"]
    assert events[0].t_s == pytest.approx(2.08, abs=0.05)


def test_fingers_are_merged_contact_on_one_finger_is_contact():
    one = track(task_script("twist"))
    none = track(LoadScript((LoadPhase(task_script("twist").duration_s, PadLoad()),)))
    merged = [e.status.value for e in true_events("robot", {"left": one, "right": none})]
    assert merged == [status for _, status in status_changes(task_script("twist"))]


def test_a_torque_below_the_threshold_is_no_event_and_above_it_is():
    def events(torsion_nm: float) -> list[str]:
        grip = PadLoad(30.0)
        script = LoadScript(
            (
                LoadPhase(0.5, PadLoad()),
                LoadPhase(0.1, grip),
                LoadPhase(1.0, grip),
                LoadPhase(0.04, PadLoad(30.0, torsion_nm=torsion_nm)),
                LoadPhase(1.0, PadLoad(30.0, torsion_nm=torsion_nm)),
                LoadPhase(0.04, grip),
                LoadPhase(1.0, grip),
            )
        )
        return [e.status.value for e in true_events("robot", {"left": track(script)})]

    threshold = TruthParams().torsion_nm
    assert events(0.8 * threshold) == ["grasped"]
    assert events(1.2 * threshold) == ["grasped", "under_torque", "grasped"]


def test_true_patterns_follow_the_scripts_phases():
    script = task_script("pull")
    truth = true_patterns(track(script))
    t_s = np.arange(0.0, script.duration_s, 1.0 / FPS)
    labels = pattern_labels(script, t_s)
    starts = script.phase_starts_s()
    # mid-phase frames: idle, grasp hold, pull hold, release, idle again
    for phase, expected in (
        (0, Pattern.NO_CONTACT),
        (2, Pattern.SOURCING),
        (4, Pattern.UNIFORM_FLOW),
        (7, Pattern.SINKING),
        (8, Pattern.NO_CONTACT),
    ):
        mid = starts[phase] + script.phases[phase].duration_s / 2
        k = int(np.argmin(np.abs(t_s - mid)))
        assert truth[k] is expected and labels[k] == expected.value, (phase, truth[k], labels[k])
    assert np.mean([a.value == b for a, b in zip(truth, labels)]) > 0.8


def _array_track(normal, shear_u=0.0, torsion=0.0, fps: float = FPS) -> PadLoadTrack:
    """A pad-load track from per-frame arrays (scalars are held)."""
    normal = np.asarray(normal, float)
    n = len(normal)
    shear_u, torsion = (np.broadcast_to(np.asarray(v, float), (n,)) for v in (shear_u, torsion))
    zeros = [0.0] * n
    return PadLoadTrack(
        t_s=(np.arange(n) / fps).tolist(),
        normal_force_n=normal.tolist(),
        shear_u_n=shear_u.tolist(),
        shear_v_n=zeros,
        torsion_nm=torsion.tolist(),
        center_u_m=zeros,
        center_v_m=zeros,
    )


def _held(seconds: float) -> int:
    return int(round(seconds * FPS))


def test_a_pull_let_go_to_a_residual_ends_where_it_drops_and_a_new_pull_needs_the_threshold_above_the_residual():
    """The follower lets go: the leader's 6 N falls to a seated cable's 1.1 N residual, which is no pull (it would
    be above the 1 N threshold on its own); a later rise of 2 N on top of it is."""
    shear = np.r_[
        np.zeros(_held(1.0)),
        np.full(_held(1.0), 6.0),
        np.full(_held(1.0), 1.1),
        np.full(_held(1.0), 3.1),
        np.full(_held(1.0), 1.1),
    ]
    normal = np.r_[np.zeros(_held(0.5)), np.full(len(shear) - _held(0.5), 40.0)]
    events = [(round(e.t_s, 2), e.status.value) for e in true_events("leader", {"left": _array_track(normal, shear)})]
    assert [s for _, s in events] == ["grasped", "under_linear_force", "grasped", "under_linear_force", "grasped"]
    assert events[2][0] == pytest.approx(2.0, abs=0.1)  # at the drop, not once the residual creeps below 0.7 N


def test_a_torque_held_for_less_than_a_clip_is_no_status():
    """A cable bent for 0.2 s as it is lowered onto a clip carries 5-8 mN*m: no under_torque; held 0.6 s it is one."""

    def statuses(torque_s: float) -> list[str]:
        n = _held(1.0) + _held(torque_s) + _held(1.0)
        torsion = np.zeros(n)
        torsion[_held(1.0) : _held(1.0) + _held(torque_s)] = 0.008
        normal = np.r_[np.zeros(_held(0.5)), np.full(n - _held(0.5), 40.0)]
        return [e.status.value for e in true_events("leader", {"left": _array_track(normal, torsion=torsion)})]

    assert statuses(0.2) == ["grasped"]
    assert statuses(0.6) == ["grasped", "under_torque", "grasped"]


def test_a_torque_chattering_from_frame_to_frame_is_one_status_by_what_it_carries_on_average():
    """A cable rolling in the pads: 15 mN*m in every other frame for 0.6 s (7.5 on average) is one under_torque,
    not a string of them; 8 mN*m in every fourth frame (2 on average) is none."""

    def statuses(every: int) -> list[str]:
        n = _held(3.0)
        torsion = np.zeros(n)
        chatter = np.arange(_held(1.0), _held(1.6))
        torsion[chatter[::every]] = 0.015 if every == 2 else 0.008
        normal = np.r_[np.zeros(_held(0.5)), np.full(n - _held(0.5), 40.0)]
        return [e.status.value for e in true_events("leader", {"left": _array_track(normal, torsion=torsion)})]

    assert statuses(2) == ["grasped", "under_torque", "grasped"]
    assert statuses(4) == ["grasped"]


def test_a_grasp_between_a_torque_and_the_release_counts_only_if_it_is_held():
    """A cap's last stroke: the torque falls off and the hand opens. The grip held 0.1 s between them is no grasped
    status (statuses held for less than 0.15 s are none, the release is a status of its own); held 0.5 s it is."""

    def statuses(grip_s: float) -> list[str]:
        n_twist, n_grip, n_open = _held(1.0), _held(grip_s), 5
        normal = np.r_[
            np.zeros(_held(0.5)),
            np.full(_held(0.5) + n_twist + n_grip, 40.0),
            np.geomspace(30.0, 2.0, n_open),
            np.zeros(_held(0.5)),
        ]
        torsion = np.zeros(len(normal))
        torsion[_held(1.0) : _held(1.0) + n_twist] = 0.1
        return [e.status.value for e in true_events("robot", {"left": _array_track(normal, torsion=torsion)})]

    assert statuses(0.1) == ["grasped", "under_torque", "released", "contact_ended"]
    assert statuses(0.5) == ["grasped", "under_torque", "grasped", "released", "contact_ended"]


def test_event_patterns_label_each_frame_with_the_status_the_true_events_give():
    from lemmo.eval.tactile_truth import event_patterns

    loads = {f"leader/{finger}": track for finger, track in fingers("pull").items()}
    labels = event_patterns(loads)
    events = true_events("leader", fingers("pull"))
    t = np.asarray(loads["leader/left"].t_s)
    for finger in ("left", "right"):
        got = labels[f"leader/{finger}"]
        assert len(got) == len(t)
        assert got[0] is Pattern.NO_CONTACT and got[-1] is Pattern.NO_CONTACT
        for event in events:  # a little after each event, the frame's label is the pattern of its status
            k = int(np.searchsorted(t, event.t_s + 0.2))
            expected = {
                "grasped": Pattern.SOURCING,
                "under_linear_force": Pattern.UNIFORM_FLOW,
                "released": Pattern.SINKING,
                "contact_ended": Pattern.NO_CONTACT,
            }[event.status.value]
            if event.status.value == "released":
                k = int(np.searchsorted(t, event.t_s))
            assert got[k] is expected, (event, k, got[k])


def test_event_patterns_call_a_touch_and_a_grip_let_go_of_its_pull_what_the_events_do():
    from lemmo.eval.tactile_truth import event_patterns

    # a two-frame touch, then a grip whose 5 N pull falls to a 1.2 N residual (let go: grasped again)
    normal = [0.0] * 10 + [5.0] * 2 + [0.0] * 10 + [20.0] * 80 + [0.0] * 10
    shear = [0.0] * 42 + [5.0] * 20 + [1.2] * 40 + [0.0] * 10
    labels = event_patterns({"r/left": _array_track(normal, shear)})["r/left"]
    assert set(labels[8:14]) == {Pattern.NO_CONTACT}
    assert labels[50] is Pattern.UNIFORM_FLOW and labels[80] is Pattern.SOURCING
