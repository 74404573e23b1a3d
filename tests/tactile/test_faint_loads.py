"""Faint loads under a firm grip (a cap running down its thread), one-frame jolts and touches, through images."""

from __future__ import annotations

import numpy as np
import pytest

from lemmo.sim.tactile import LoadPhase, LoadScript, PadLoad, TactileImageSynth
from lemmo.tactile.analytic import AnalyticParams, classify_analytic
from lemmo.tactile.field import field_stats
from lemmo.tactile.markers import marker_field
from lemmo.tactile.patterns import Pattern
from lemmo.tactile.segment import segment

FPS = 25.0


def patterns(script: LoadScript, seed: int = 5, params: AnalyticParams = AnalyticParams()):
    synth = TactileImageSynth(seed=seed)
    t_s, frames = script.render(synth, FPS)
    return classify_analytic(field_stats(marker_field(t_s, frames, synth.reference_image())), params)


def firm_grip_then(load: PadLoad, centre_m=(0.0005, -0.0005)) -> LoadScript:
    """Idle, a fast 40 N grasp, a hold, then `load` (on the same grip) held, then release."""
    grip = PadLoad(40.0, center_m=centre_m)
    loaded = PadLoad(40.0, load.shear_force_n, load.torsion_nm, centre_m)
    return LoadScript(
        (
            LoadPhase(0.5, PadLoad(center_m=centre_m)),
            LoadPhase(0.08, grip),
            LoadPhase(0.8, grip),
            LoadPhase(0.04, loaded),
            LoadPhase(1.5, loaded),
            LoadPhase(0.04, PadLoad(center_m=centre_m)),
            LoadPhase(0.5, PadLoad(center_m=centre_m)),
        ),
        start=PadLoad(center_m=centre_m),
    )


@pytest.mark.parametrize("torsion_nm", [0.006, -0.006])
def test_a_cap_running_down_its_thread_is_twisted_flow_under_a_firm_grip(torsion_nm):
    """6 mN*m (the simulator's cap runs down its thread at 6-12 mN*m) turns the markers by about 0.14 px: at the
    edge of what is seen (a frame or two may flicker), but the segmentation has its under_torque event."""
    stream = patterns(firm_grip_then(PadLoad(torsion_nm=torsion_nm)))
    held = (stream.t_s > 1.6) & (stream.t_s < 2.8)
    found = [p for p, h in zip(stream.patterns(), held) if h]
    assert np.mean([p is Pattern.TWISTED_FLOW for p in found]) > 0.8
    events = segment({"robot/left": stream}).events
    assert [e.status.value for e in events] == ["grasped", "under_torque", "released", "contact_ended"]
    assert abs(events[1].t_s - 1.42) <= 0.3  # the torque comes on at 1.38-1.42 s
    before = (stream.t_s > 0.9) & (stream.t_s < 1.2)
    assert all(p is Pattern.SOURCING for p, h in zip(stream.patterns(), before) if h)


def test_the_same_faint_torque_is_missed_against_the_reference_alone():
    """Without the since-the-grip evidence (its thresholds, held and chattering loads' too, out of reach) the faint
    torque is not seen: the test above rests on it."""
    blind = AnalyticParams(grip_torsion_px=1e3, grip_shear_px=1e3, held_torsion_px=1e3)
    stream = patterns(firm_grip_then(PadLoad(torsion_nm=0.006)), params=blind)
    held = (stream.t_s > 1.8) & (stream.t_s < 2.8)
    assert not any(p is Pattern.TWISTED_FLOW for p, h in zip(stream.patterns(), held) if h)


def test_a_small_pull_under_a_firm_off_centre_grip_is_uniform_flow_and_the_grip_alone_is_not():
    stream = patterns(firm_grip_then(PadLoad(shear_force_n=(0.0, -1.5)), centre_m=(0.002, -0.0015)))
    held = (stream.t_s > 1.6) & (stream.t_s < 2.8)
    assert np.mean([p is Pattern.UNIFORM_FLOW for p, h in zip(stream.patterns(), held) if h]) > 0.9
    grip_only = (stream.t_s > 0.9) & (stream.t_s < 1.2)
    assert all(p is Pattern.SOURCING for p, h in zip(stream.patterns(), grip_only) if h)


def test_a_one_frame_jolt_is_filtered_out_and_a_step_is_kept():
    """The simulator's contacts jolt for a single frame as the fingers settle; the field statistics are
    median-filtered over three frames before any evidence is taken, so the jolt moves nothing, a grasp's step stays."""
    from lemmo.tactile.analytic import _despiked
    from lemmo.tactile.field import FieldStats

    n = 12
    expansion = np.r_[np.zeros(4), np.full(n - 4, 7.0)]  # a grasp: a step
    translation = np.zeros((n, 2))
    translation[8] = (0.0, -1.5)  # a one-frame jolt
    valid = np.ones(n, bool)
    valid[10] = False  # an unusable frame is skipped, not filtered in
    stats = FieldStats(np.arange(n) / FPS, translation, expansion, np.zeros(n), expansion.copy(), valid)
    out = _despiked(stats, 3)
    assert np.all(out.translation_px[valid] == 0.0)
    np.testing.assert_array_equal(out.expansion_px, expansion)
    assert _despiked(stats, 1) is stats


def test_a_contact_sliding_along_the_pads_edge_is_no_twist():
    """A cable held near the pad's edge (6 mm off centre) that slides 0.7 mm along it turns the grid fit by about
    0.2 px with no torque at all, but not the rotation about the contact's centre. The allowance for the grip's
    offset keeps it a grip; without it, it is twisted flow unless the rotation near the edge is bounded by the one
    about the contact's centre (`edge_offset_px`)."""
    c0, c1 = (-0.0009, 0.006), (-0.0002, 0.006)
    script = LoadScript(
        (
            LoadPhase(0.5, PadLoad(center_m=c0)),
            LoadPhase(0.08, PadLoad(40.0, center_m=c0)),
            LoadPhase(0.8, PadLoad(40.0, center_m=c0)),
            LoadPhase(1.0, PadLoad(40.0, center_m=c1)),
            LoadPhase(0.5, PadLoad(40.0, center_m=c1)),
            LoadPhase(0.04, PadLoad(center_m=c1)),
            LoadPhase(0.5, PadLoad(center_m=c1)),
        ),
        start=PadLoad(center_m=c0),
    )
    synth = TactileImageSynth(seed=5)
    t_s, frames = script.render(synth, FPS)
    stats = field_stats(marker_field(t_s, frames, synth.reference_image()))
    before, after = np.searchsorted(t_s, [1.3, 2.5])
    assert abs(stats.rotation_px[after] - stats.rotation_px[before]) > 0.15
    assert abs(stats.contact_rotation_px[after] - stats.contact_rotation_px[before]) < 0.05
    assert Pattern.TWISTED_FLOW not in patterns(script).patterns()
    assert Pattern.TWISTED_FLOW in patterns(script, params=AnalyticParams(grip_torsion_per_offset=0.0)).patterns()
    bounded = AnalyticParams(grip_torsion_per_offset=0.0, edge_offset_px=1.0)
    assert Pattern.TWISTED_FLOW not in patterns(script, params=bounded).patterns()


def test_fingers_chattering_on_a_missed_grasp_are_touches_not_grasps():
    """Contacts of a few frames (the simulator's fingers chatter on a cable they miss; here 0.12 s, longer than the
    median filter takes away) are shorter than a grasp can be: no events, where without the touch rule each would
    be a grasp and a release."""
    touch = PadLoad(35.0)
    phases = [LoadPhase(0.5, PadLoad())]
    for _ in range(3):
        phases += [
            LoadPhase(0.02, touch),
            LoadPhase(0.1, touch),
            LoadPhase(0.02, PadLoad()),
            LoadPhase(0.4, PadLoad()),
        ]
    script = LoadScript(tuple(phases))
    assert segment({"robot/left": patterns(script)}).events == []
    assert segment({"robot/left": patterns(script, params=AnalyticParams(min_contact_s=0.0))}).events
