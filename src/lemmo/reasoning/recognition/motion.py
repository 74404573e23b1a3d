"""The stretches of a hand's track that show a skill: motion pieces (down, or across the table) and turns."""

from __future__ import annotations

import itertools

import numpy as np
from scipy.spatial.transform import Rotation

from lemmo.reasoning.signals import Track

MIN_PIECE_M = 0.001  # a motion piece of a force skill moves the hand at least this far
MIN_STEP_M = 0.0003  # a step of the hand shorter than this is jitter: it neither makes nor breaks a piece
MIN_SPEED_M_S = 0.001
MIN_TURN_RAD = 0.2  # a held hand turning less than this in one go shows no torque skill
MIN_TURN_SPEED_RAD_S = 0.1
TURN_GAP_S = 0.2  # turns closer than this are one turn


def motion_pieces(hand: Track) -> list[tuple[float, float, bool]]:
    """(start_s, end_s, downward) for each stretch of the track moving one way: down, or across the table.

    A hand pressing on something stiff moves in small steps with stops between (a compliant hand pushing a cable
    into a C clip descends about 2 mm in jerks): stops are skipped, steps of the same way are joined, a step of
    under MIN_STEP_M the other way does not interrupt them, and the joined piece counts if it moved MIN_PIECE_M."""
    if len(hand.t_s) < 3:
        return []
    v = np.gradient(hand.position_m, hand.t_s, axis=0)
    speed = np.linalg.norm(v, axis=1)
    labels = np.where(speed < MIN_SPEED_M_S, 0, np.where(-v[:, 2] > 0.7 * speed, 2, 1))  # 0 still, 1 across, 2 down
    groups = [list(g) for label, g in itertools.groupby(range(len(labels)), key=lambda i: labels[i]) if label]
    steps = [(g[0], g[-1], bool(labels[g[0]] == 2)) for g in groups]
    for least in (MIN_STEP_M, MIN_PIECE_M):  # join across jitter, then across short steps the other way
        joined: list[tuple[int, int, bool]] = []
        for i, j, down in steps:
            if float(np.linalg.norm(hand.position_m[j] - hand.position_m[i])) < least:
                continue
            if joined and joined[-1][2] == down:
                joined[-1] = (joined[-1][0], j, down)
            else:
                joined.append((i, j, down))
        steps = joined
    return [(float(hand.t_s[i]), float(hand.t_s[j]), down) for i, j, down in steps]


def turns(hand: Track) -> list[tuple[float, float]]:
    """(start_s, end_s) of each stretch of the track turning faster than MIN_TURN_SPEED_RAD_S, at least
    MIN_TURN_RAD in all (pauses under TURN_GAP_S joined); a turn ends where its speed falls below half its median,
    not where the hand has coasted to rest after the stop."""
    if len(hand.t_s) < 3:
        return []
    rotation = Rotation.from_quat(hand.quat_wxyz, scalar_first=True)
    step = np.linalg.norm((rotation[1:] * rotation[:-1].inv()).as_rotvec(), axis=1)
    speed = step / np.maximum(np.diff(hand.t_s), 1e-9)
    spans: list[list[float]] = []  # [start_s, end_s, angle_rad]
    for on, group in itertools.groupby(range(len(speed)), key=lambda i: bool(speed[i] > MIN_TURN_SPEED_RAD_S)):
        idx = np.array(list(group))
        if not on:
            continue
        last = idx[speed[idx] >= 0.5 * float(np.median(speed[idx]))][-1]
        start, end, angle = float(hand.t_s[idx[0]]), float(hand.t_s[last + 1]), float(step[idx].sum())
        if spans and start - spans[-1][1] < TURN_GAP_S:
            spans[-1][1:] = [end, spans[-1][2] + angle]
        else:
            spans.append([start, end, angle])
    return [(start, end) for start, end, angle in spans if angle >= MIN_TURN_RAD]
