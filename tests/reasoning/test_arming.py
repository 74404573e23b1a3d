"""A learned condition's arming from the demonstration: none where the demonstrated action had acted (moved or pushed
enough) when its condition held, or where it never held; half the demonstrated travel and force where it held
before."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from lemmo.reasoning.arming import learned_arming
from lemmo.reasoning.demo_plan import ConditionVersion
from lemmo.reasoning.signals import ResistanceSignal

HZ = 500.0
ABOVE_1N = ConditionVersion(source="def pressed(p, s):\n    return p.resistance_force_n() > 1.0\n")


def _demo_and_signal(travel_m: float, force_n: float, seconds: float = 1.0):
    """The hand goes `travel_m` down at a steady speed while its resistance rises linearly to `force_n`."""
    t = np.arange(0.0, seconds, 1 / HZ)
    fraction = t / t[-1]
    pose = np.zeros((len(t), 7))
    pose[:, 2] = 0.1 - travel_m * fraction
    pose[:, 3] = 1.0
    demo = SimpleNamespace(
        ee_pose={"arm": SimpleNamespace(t_s=t, pose=pose)},
        gripper={"arm": SimpleNamespace(t_s=t, width_m=np.full(len(t), 0.02))},
    )
    signal = ResistanceSignal("arm", "force", t, force_n * fraction, np.array([0.0, 0.0, -1.0]))
    return demo, signal


def test_a_push_that_travelled_before_its_condition_held_keeps_the_default_arming():
    demo, signal = _demo_and_signal(travel_m=0.02, force_n=1.5)  # 1 N reached 13 mm down
    assert learned_arming(demo, signal, ABOVE_1N, "insert") is None
    above_3n = ConditionVersion(source="def pressed(p, s):\n    return p.resistance_force_n() > 3.0\n")
    demo, signal = _demo_and_signal(travel_m=0.0004, force_n=8.0)  # 3 N reached 0.15 mm down
    assert learned_arming(demo, signal, above_3n, "press") is None  # a press that acted by its force


def test_a_light_press_that_hardly_moves_the_hand_is_armed_at_half_its_demonstrated_travel_and_force():
    demo, signal = _demo_and_signal(travel_m=0.0003, force_n=1.5)  # 1 N reached 0.2 mm down
    arming = learned_arming(demo, signal, ABOVE_1N, "press")
    assert arming is not None and 0.00009 <= arming.distance_m <= 0.00011 and 0.49 <= arming.force_n <= 0.51
    assert (arming.angle_rad, arming.torque_nm) == (0.05, 0.05)  # a twist's stay the default
    assert "when the hand had moved 0.20 mm of the 1.00 mm and the resistance force peaked at 1.00" in arming.evidence


def test_a_condition_that_never_held_on_the_demonstration_keeps_the_default_arming():
    demo, signal = _demo_and_signal(travel_m=0.0003, force_n=0.9)
    assert learned_arming(demo, signal, ABOVE_1N, "press") is None
