"""Log an execution run folder (`lemmo demo`'s runs/<id>/) to Rerun on one timeline ('time', seconds).

The execution is on the controller's clock; the run's demonstration keeps its own clock (both start near 0).
  execution/status                          how the execution ended (TextLog)
  execution/plan                            the plan's steps (TextDocument, static), from plan.json
  execution/skills                          each skill's start and end: return, diagnosis, decision (TextLog)
  execution/skill                           the running skill, replaced at its end by its result (TextDocument)
  execution/<robot>/force, .../torque       resistance force (N) and torque (N*m) at each F/T sample a condition
                                            saw (Scalars; an action of several robots shows under each of them)
  execution/<robot>/condition               the condition's value at each stop, 1 held / 0 not (Scalars, points)
  execution/<robot>/force/skill_NNN/<name>  a learned threshold over the actions it watched (N; torque: .../torque/)
  execution/camera                          the execution video (AssetVideo and VideoFrameReference), spread over
                                            the execution
  demonstration/...                         the demonstration and its segmentation events (lemmo.viz.recording)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import rerun as rr

from lemmo.demonstration.hdf5 import load
from lemmo.demonstration.limits import MAX_ABS_TIME_S
from lemmo.errors import LemmoError
from lemmo.planning.log import ActionRecord, ExecutionLog, SkillRecord, load_execution_log
from lemmo.planning.plan import Plan, load_plan
from lemmo.tactile.segment import Segmentation
from lemmo.utils.jsonio import read_json_model
from lemmo.viz.recording import TIMELINE, Logged, log_demonstration, recording

EXECUTION_LOG = "execution_log.json"
PLAN = "plan.json"
DEMONSTRATION = "demonstration.h5"
SEGMENTATION = "segmentation.json"
VIDEO = "execution.mp4"
EXECUTION = "execution"
DEMONSTRATION_PREFIX = "demonstration"
_UNITS = {"_nm": ("torque", "N*m"), "_n": ("force", "N")}  # threshold name suffix -> the signal it bounds


class RunFolderError(LemmoError):
    """A folder given as a run is not one, or one of its files is malformed."""


def _robot(name: str) -> str:
    return f"{EXECUTION}/{rr.escape_entity_path_part(name)}"


def _times(t_s) -> list[rr.TimeColumn]:
    return [rr.TimeColumn(TIMELINE, duration=np.asarray(t_s, dtype=np.float64))]


def _objects(record: SkillRecord) -> str:
    return ", ".join(o for o in (record.target, record.context) if o)


def _skill_started(record: SkillRecord) -> str:
    condition = (
        f"\n\ncondition ({record.variant or 'any variant'}):\n\n    {record.condition}" if record.condition else ""
    )
    return (
        f"## #{record.index + 1} {record.step} — running\n\nskill `{record.skill}` on {_objects(record)}, "
        f"attempt {record.attempt}, from {record.start_s:.2f} s{condition}"
    )


def _skill_ended(record: SkillRecord) -> str:
    lines = [
        f"## #{record.index + 1} {record.step} — {record.outcome}",
        f"skill `{record.skill}` on {_objects(record)}, attempt {record.attempt}, "
        f"{record.start_s:.2f}–{record.end_s:.2f} s",
        f"return: **{record.outcome}**" + (f": {record.message}" if record.message else ""),
    ]
    if record.condition_at_stop is not None:
        force = f", f_r = {record.resistance_force_n:.2f} N" if record.resistance_force_n is not None else ""
        lines.append(f"condition at the stop: {'held' if record.condition_at_stop else 'not held'}{force}")
    if record.condition_thresholds:
        lines.append("thresholds: " + ", ".join(f"{k} = {v:g}" for k, v in record.condition_thresholds.items()))
    lines.append(f"diagnosis: {record.diagnosis or '-'}")
    lines.append(f"decision: {record.decision}" + (f" ({record.decision_reason})" if record.decision_reason else ""))
    return "\n\n".join(lines)


def _log_skill(rec: rr.RecordingStream, record: SkillRecord, logged: Logged) -> None:
    skills, skill = f"{EXECUTION}/skills", f"{EXECUTION}/skill"
    rec.set_time(TIMELINE, duration=record.start_s)
    rec.log(skills, rr.TextLog(f"#{record.index + 1} {record.step} attempt {record.attempt}: started", level="INFO"))
    rec.log(skill, rr.TextDocument(_skill_started(record), media_type=rr.MediaType.MARKDOWN))
    rec.set_time(TIMELINE, duration=record.end_s)
    ended = f"#{record.index + 1} {record.step}: {record.outcome}" + (f" ({record.message})" if record.message else "")
    if record.diagnosis:
        ended += f"; diagnosis: {record.diagnosis}"
    ended += f"; decision: {record.decision}"
    rec.log(skills, rr.TextLog(ended, level="INFO" if record.ok else "WARN"))
    rec.log(skill, rr.TextDocument(_skill_ended(record), media_type=rr.MediaType.MARKDOWN))
    logged.add(skills, 2)
    logged.add(skill, 2)


def _series(rec: rr.RecordingStream, entity: str, t_s, values, name: str, logged: Logged, points: bool = False) -> None:
    if entity not in logged.rows:
        rec.log(entity, rr.SeriesPoints(names=name) if points else rr.SeriesLines(names=name), static=True)
    rec.send_columns(entity, indexes=_times(t_s), columns=rr.Scalars.columns(scalars=np.asarray(values, np.float64)))
    logged.add(entity, len(t_s))


def _log_action(rec: rr.RecordingStream, action: ActionRecord, logged: Logged) -> None:
    for robot in action.robots:
        if action.samples_t_s:
            _series(rec, f"{_robot(robot)}/force", action.samples_t_s, action.samples_force_n, "f_r (N)", logged)
            if len(action.samples_torque_nm) == len(action.samples_t_s):
                _series(
                    rec, f"{_robot(robot)}/torque", action.samples_t_s, action.samples_torque_nm, "tau_r (N*m)", logged
                )
        if action.condition_at_stop is not None:
            _series(
                rec,
                f"{_robot(robot)}/condition",
                [action.end_s],
                [float(action.condition_at_stop)],
                "condition at the stop",
                logged,
                points=True,
            )


def _log_thresholds(rec: rr.RecordingStream, record: SkillRecord, logged: Logged) -> None:
    """Each learned threshold as a line over the span of every action its condition watched."""
    watched = [a for a in record.actions if a.learned_condition]
    for name, value in record.condition_thresholds.items():
        signal = next((s for suffix, s in _UNITS.items() if name.endswith(suffix)), None)
        if signal is None:
            continue  # neither a force nor a torque: no axis to draw it against
        for action in watched:
            for robot in action.robots:
                entity = f"{_robot(robot)}/{signal[0]}/skill_{record.index + 1:03d}/{rr.escape_entity_path_part(name)}"
                _series(
                    rec,
                    entity,
                    [action.start_s, action.end_s],
                    [value, value],
                    f"{name} = {value:g} {signal[1]}",
                    logged,
                )


def log_execution(rec: rr.RecordingStream, log: ExecutionLog, logged: Logged) -> None:
    """Every skill of `log` (span, return, diagnosis), the F/T samples, the condition at each stop, the thresholds."""
    for record in log.skills:
        _log_skill(rec, record, logged)
        for action in record.actions:
            _log_action(rec, action, logged)
        _log_thresholds(rec, record, logged)
    rec.set_time(TIMELINE, duration=log.duration_s)
    status = (
        f"execution {log.status}"
        + (f": {log.reason}" if log.reason else "")
        + (f" ({len(log.skills)} skills, {log.retries} retries, {log.replans} re-plans)")
    )
    rec.log(f"{EXECUTION}/status", rr.TextLog(status, level="INFO" if log.status == "completed" else "WARN"))
    logged.add(f"{EXECUTION}/status", 1)


def log_plan(rec: rr.RecordingStream, plan: Plan, logged: Logged) -> None:
    """The plan's steps, in order, as a static document."""
    steps = "\n".join(
        f"{i + 1}. `{step}`" + (f" (variant {step.variant})" if step.variant else "")
        for i, step in enumerate(plan.steps)
    )
    text = f"## plan: {plan.task}, {plan.provenance.reasoner} planner\n\ngoal: {' '.join(plan.goal)}\n\n{steps}"
    rec.log(f"{EXECUTION}/plan", rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN), static=True)
    logged.add(f"{EXECUTION}/plan", 1)


def log_video(rec: rr.RecordingStream, path: Path, duration_s: float, logged: Logged) -> None:
    """The video at `path` spread over the execution's [0, `duration_s`]: the run folder does not record the rate
    its frames were taken at, so the video's length (its last frame shown for one frame interval) is taken to span
    the execution, which places each frame within one frame interval of when it was taken."""
    entity = f"{EXECUTION}/camera"
    video = rr.AssetVideo(path=path)
    rec.log(entity, video, static=True)
    frames_ns = video.read_frame_timestamps_nanos()
    n = len(frames_ns)
    length_ns = float(frames_ns[-1]) * n / (n - 1) if n > 1 else 0.0
    scale = duration_s / length_ns if length_ns > 0 else 0.0
    rec.send_columns(entity, indexes=_times(frames_ns * scale), columns=rr.VideoFrameReference.columns_nanos(frames_ns))
    logged.add(entity, n)


def _segmentation(path: Path) -> Segmentation:
    return read_json_model(path, Segmentation, RunFolderError, "a segmentation")


def _execution_log(run_dir: Path) -> ExecutionLog:
    path = run_dir / EXECUTION_LOG
    if not run_dir.is_dir():
        raise RunFolderError(f"{run_dir}: not a folder")
    if not path.is_file():
        raise RunFolderError(f"{run_dir}: not a run folder: it has no {EXECUTION_LOG}")
    log = load_execution_log(path)
    for where, t_s in _times_in(log.model_dump()):
        if not (math.isfinite(t_s) and abs(t_s) <= MAX_ABS_TIME_S):  # Rerun's nanosecond time columns overflow
            raise RunFolderError(f"{path}: {where}: {t_s:g} s; times lie within ±{MAX_ABS_TIME_S:g} s")
    return log


def _times_in(data: object, where: str = ""):
    """(field path, value) of every time in a dumped log: fields named *_s, and the items of lists named *t_s."""
    if isinstance(data, dict):
        for key, value in data.items():
            path = f"{where}.{key}" if where else key
            if key.endswith("_s") and isinstance(value, float | int) and not isinstance(value, bool):
                yield path, float(value)
            elif key.endswith("t_s") and isinstance(value, list):
                yield from ((f"{path}[{i}]", float(v)) for i, v in enumerate(value))
            else:
                yield from _times_in(value, path)
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from _times_in(value, f"{where}[{i}]")


def log_run(
    rec: rr.RecordingStream, run_dir: str | Path, *, demonstration: bool = True, markers: bool = True
) -> Logged:
    """Log the run folder `run_dir`: its execution log (required), and the plan, execution video, demonstration
    and segmentation where the folder holds them (`demonstration=False` leaves the demonstration out)."""
    run_dir = Path(run_dir)
    return _log_run(rec, run_dir, _execution_log(run_dir), demonstration, markers)


def _log_run(rec: rr.RecordingStream, run_dir: Path, log: ExecutionLog, demonstration: bool, markers: bool) -> Logged:
    logged = Logged()
    if (run_dir / PLAN).is_file():
        log_plan(rec, load_plan(run_dir / PLAN), logged)
    else:
        logged.left_out.append(f"{PLAN}: not in the folder")
    log_execution(rec, log, logged)
    if (run_dir / VIDEO).is_file():
        log_video(rec, run_dir / VIDEO, log.duration_s, logged)
    else:
        logged.left_out.append(f"{VIDEO}: not in the folder")
    if not demonstration:
        logged.left_out.append(f"{DEMONSTRATION}: left out on request")
    elif (run_dir / DEMONSTRATION).is_file():
        segmentation = _segmentation(run_dir / SEGMENTATION) if (run_dir / SEGMENTATION).is_file() else None
        if segmentation is None:
            logged.left_out.append(f"{SEGMENTATION}: not in the folder")
        with load(run_dir / DEMONSTRATION) as demo:
            shown = log_demonstration(
                rec, demo, markers=markers, segmentation=segmentation, prefix=DEMONSTRATION_PREFIX
            )
        logged.rows.update(shown.rows)
    else:
        logged.left_out.append(f"{DEMONSTRATION}: not in the folder")
    return logged


def view_run(
    run_dir: str | Path, *, save: str | Path | None = None, demonstration: bool = True, markers: bool = True
) -> Logged:
    """Log the run folder `run_dir` to a Rerun viewer it spawns, or to the `.rrd` file `save`."""
    run_dir = Path(run_dir)
    log = _execution_log(run_dir)  # before a viewer is spawned or a file written
    with recording(f"{log.task} run: {run_dir.resolve().name}", save) as rec:
        logged = _log_run(rec, run_dir, log, demonstration, markers)
    return logged
