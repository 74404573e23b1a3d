"""Pad-load tracks from scripted loads, for tests of the tactile truth."""

from __future__ import annotations

import numpy as np

from lemmo.demonstration.ground_truth import PadLoadTrack
from lemmo.sim.tactile import LoadScript, task_script

FPS = 25.0


def track(script: LoadScript, fps: float = FPS) -> PadLoadTrack:
    """The load track of a script sampled as the simulator's recorder keeps it."""
    t_s = np.arange(0.0, script.duration_s, 1.0 / fps)
    loads = [script.load_at(float(t)) for t in t_s]
    return PadLoadTrack(
        t_s=t_s.tolist(),
        normal_force_n=[p.normal_force_n for p in loads],
        shear_u_n=[p.shear_force_n[0] for p in loads],
        shear_v_n=[p.shear_force_n[1] for p in loads],
        torsion_nm=[p.torsion_nm for p in loads],
        center_u_m=[p.center_m[0] for p in loads],
        center_v_m=[p.center_m[1] for p in loads],
    )


def fingers(kind: str, **script) -> dict[str, PadLoadTrack]:
    return {"left": track(task_script(kind, **script)), "right": track(task_script(kind, mirror=True, **script))}
