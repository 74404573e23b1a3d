"""Table I's condition trials (`lemmo.eval.table1`): a cap trial gets the strokes the farthest cap needs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lemmo.eval.table1 import ConditionSpec, condition_rows, run_condition_trial
from lemmo.tasks.cap.scene import CAP_YAW_DEG, random_cap_scene
from lemmo.tasks.cap.skills import TightenParams
from lemmo.tasks.cap.table1 import max_strokes

FARTHEST_RAD = math.radians(CAP_YAW_DEG[1]) + math.pi  # back to the thread start, then the thread's run


def test_a_cap_trial_has_strokes_for_the_farthest_cap_even_when_the_wrist_lags():
    angle = TightenParams.max_angle_rad
    # A stroke turns the held cap about 1.44 of its 1.5 rad (the wrist's compliance): 5 strokes for 360 deg.
    assert max_strokes(angle) >= math.ceil(FARTHEST_RAD / (0.9 * angle))
    assert max_strokes(angle) > 4  # the old bound: 4 x 1.5 rad < 2 pi, so a cap near 180 deg could never seat
    assert max_strokes(angle / 2) > max_strokes(angle)  # shorter demonstrated strokes get more of them


@pytest.mark.slow
def test_a_cap_176_deg_from_its_thread_start_seats_in_its_fifth_stroke_under_a_learned_threshold():
    seed = int(
        np.random.SeedSequence([0, 7, condition_rows("cap")["tighten"].seed_stream, 1]).generate_state(1)[0] % 2**31
    )
    assert random_cap_scene(seed, roles=("inner",)).object("inner_cap").yaw_deg > 170  # the run's trial 1
    source = "def tighten(p, s):\n    threshold_nm = 0.19\n    return p.resistance_torque_nm() > threshold_nm\n"
    trial = run_condition_trial(
        ConditionSpec(task="cap", row="tighten", version="after", index=1, seed=seed, conditions={"tighten": source})
    )
    assert trial.error is None and trial.seated and trial.success, trial.returns
    assert sum(r.startswith("tighten") for r in trial.returns) == 5
