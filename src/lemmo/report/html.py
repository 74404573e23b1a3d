"""report.html: one static page a person reads top to bottom — the task, the demonstration (key frames and status
timeline), the demonstration task plan, the plan, each executed skill with its return and F/T plot, the video and
the outcome. Images and the video are files beside it in the run folder."""

from __future__ import annotations

import html
from dataclasses import dataclass, field

from lemmo.planning.log import ExecutionLog
from lemmo.planning.plan import Plan
from lemmo.reasoning.demo_plan import DemoTaskPlan
from lemmo.report.plots import FORCE, signal_caption, skill_signal

_STYLE = """body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222;line-height:1.4}
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:3px 8px;font-size:0.9em;
vertical-align:top}th{background:#f2f2f2}pre{background:#f7f7f7;padding:6px;overflow-x:auto;font-size:0.85em}
.ok{color:#1a7f37}.bad{color:#c62828}.expected{color:#9a6700}img{max-width:100%}.frames img{width:240px;margin:2px}"""


@dataclass
class ReportInputs:
    """Everything the report shows; file names are relative to the run folder."""

    title: str
    scene_description: str
    demo_plan: DemoTaskPlan
    plan: Plan
    log: ExecutionLog
    outcome: dict | None = None  # ground truth from the world, where there is one: {"success": .., "done": {..}}
    demonstration_file: str | None = None
    key_frames: list[tuple[str, str]] = field(default_factory=list)  # (file, caption)
    timeline_png: str | None = None
    skill_plots: dict[int, str] = field(default_factory=dict)  # execution index -> file
    video: str | None = None
    video_note: str = ""
    scene_image: str | None = None
    stage_seconds: dict[str, float] = field(default_factory=dict)


def _e(value: object) -> str:
    return html.escape(str(value))


def _ok(flag: bool, yes: str = "yes", no: str = "no") -> str:
    return f'<span class="{"ok" if flag else "bad"}">{yes if flag else no}</span>'


def _table(head: list[str], rows: list[list[str]]) -> str:
    """Cells are HTML already (escape text with _e)."""
    out = ["<table><tr>", *(f"<th>{_e(h)}</th>" for h in head), "</tr>"]
    for row in rows:
        out += ["<tr>", *(f"<td>{c}</td>" for c in row), "</tr>"]
    return "".join(out + ["</table>"])


def _f(value: float | None, unit: str = "") -> str:
    return "–" if value is None else f"{value:.2f}{unit}"


def _at_stop_and_peak(record) -> list[str]:
    """The signal the skill's condition reads, at the stop and at its peak, in its unit."""
    signal = skill_signal(record)
    if signal is FORCE:
        return [_f(record.resistance_force_n, " N"), _f(record.peak_force_n, " N")]
    stop = record.learned_action
    return [_f(stop and stop.resistance_torque_nm, " N*m"), _f(stop and stop.peak_torque_nm, " N*m")]


def render_report(r: ReportInputs) -> str:
    demo, plan, log = r.demo_plan, r.plan, r.log
    parts = [
        f"<!doctype html><html><head><meta charset='utf-8'><title>{_e(r.title)}</title>",
        f"<style>{_STYLE}</style></head><body><h1>{_e(r.title)}</h1>",
    ]
    parts.append(
        f"<h2>1. The task</h2><p>{_e(demo.task_description or demo.task)}</p>"
        f"<p>New scene: {_e(r.scene_description)}</p>"
    )
    if r.scene_image:
        parts.append(f"<img src='{_e(r.scene_image)}' alt='the new scene'>")
    if r.stage_seconds:
        parts.append(_table(["stage", "wall time (s)"], [[_e(k), f"{v:.1f}"] for k, v in r.stage_seconds.items()]))

    parts.append("<h2>2. The demonstration</h2>")
    if r.demonstration_file:
        parts.append(f"<p>Recording: <code>{_e(r.demonstration_file)}</code></p>")
    if r.timeline_png:
        parts.append(
            f"<p>Object status in each hand from the tactile images, with the key timestamps:</p>"
            f"<img src='{_e(r.timeline_png)}' alt='segmentation timeline'>"
        )
    if r.key_frames:
        parts.append(
            "<div class='frames'>"
            + "".join(
                f"<figure style='display:inline-block'><img src='{_e(f)}'><figcaption>{_e(c)}</figcaption></figure>"
                for f, c in r.key_frames
            )
            + "</div>"
        )

    parts.append("<h2>3. What was learned: the demonstration task plan</h2>")
    parts.append(f"<p>Reasoner: {_e(demo.provenance.reasoner)}, ablation {_e(demo.provenance.ablation)}.</p>")
    parts.append(
        _table(
            ["#", "skill", "time in the demonstration (s)"],
            [
                [str(i + 1), _e(s.to_pddl()), "–" if s.start_s is None else f"{s.start_s:.2f} – {s.end_s:.2f}"]
                for i, s in enumerate(demo.steps)
            ],
        )
    )
    if demo.learned_preconditions:
        parts.append(
            "<p>Learned preconditions: "
            + ", ".join(f"<code>{_e(p.action)}: {_e(p.literal)}</code>" for p in demo.learned_preconditions)
            + "</p>"
        )
    parts.append(
        _table(
            ["skill", "variant", "initial condition", "after the F/T update"],
            [
                [
                    _e(c.skill),
                    _e(c.variant or "all"),
                    f"<pre>{_e(c.initial.source.strip())}</pre>",
                    f"<pre>{_e(c.updated.source.strip())}</pre>" if c.updated else "<i>not updated</i>",
                ]
                for c in demo.conditions
            ],
        )
    )

    parts.append(
        f"<h2>4. The plan for the new scene</h2><p>Planner {_e(plan.provenance.reasoner)}, "
        f"{plan.provenance.rounds} round(s); goals in order: <code>{_e(' '.join(plan.goal))}</code></p>"
    )
    for reason in plan.provenance.rejected:
        parts.append(f"<p class='bad'>rejected: {_e(reason)}</p>")
    parts.append(
        _table(
            ["#", "skill", "object pose", "parameters", "condition"],
            [
                [
                    str(i + 1),
                    _e(s),
                    _e(
                        ""
                        if s.context_pose is None
                        else f"({', '.join(f'{v:.3f}' for v in s.context_pose.position_m)}) m, "
                        f"yaw {s.context_pose.yaw_rad:.3f} rad"
                    ),
                    _e(s.params or ""),
                    _e("" if s.condition is None else f"{s.condition.version}: {s.condition.source.strip()}"),
                ]
                for i, s in enumerate(plan.steps)
            ],
        )
    )

    parts.append(
        f"<h2>5. Execution</h2><p>Status: {_ok(log.status == 'completed', 'completed', 'aborted')} "
        f"{_e(log.reason)}; {len(log.skills)} skills run, {log.retries} retries, {log.replans} re-plans, "
        f"{log.duration_s:.1f} s on the robot clock.</p><p>{_e(log.summary())}</p>"
    )
    parts.append(
        _table(
            [
                "#",
                "skill",
                "try",
                "start–end (s)",
                "return R",
                "condition at stop",
                "its signal at stop",
                "peak",
                "why",
                "decision",
            ],
            [
                [
                    str(s.index + 1),
                    _e(s.step),
                    str(s.attempt),
                    f"{s.start_s:.2f} – {s.end_s:.2f}",
                    (
                        f"<span class='expected'>{_e(s.outcome)}</span><br><i>demonstrated recovery</i>"
                        if s.recovery
                        else _ok(s.ok, "success", _e(s.outcome))
                    )
                    + (f"<br>{_e(s.message)}" if s.message else ""),
                    _e("–" if s.condition_at_stop is None else s.condition_at_stop),
                    *_at_stop_and_peak(s),
                    _e(s.diagnosis or ""),
                    _e(s.decision + (f": {s.decision_reason}" if s.decision_reason else "")),
                ]
                for s in log.skills
            ],
        )
    )
    for index, plot in sorted(r.skill_plots.items()):
        record = log.skills[index]
        parts.append(
            f"<h3>{_e(record.step)} (try {record.attempt})</h3><figure><img src='{_e(plot)}' "
            f"alt='F/T trace of {_e(record.step)}'><figcaption>{_e(signal_caption(record))}</figcaption></figure>"
        )
    if r.video:
        parts.append(
            f"<h3>Camera</h3><p>{_e(r.video_note)}</p><video controls width='640' src='{_e(r.video)}'></video>"
        )

    parts.append("<h2>6. Outcome</h2>")
    parts.append(
        f"<p>Goals the executor believes reached: <code>{_e(' '.join(log.goals_believed_reached) or 'none')}</code></p>"
    )
    if r.outcome is not None:
        parts.append(f"<p>The simulator's ground truth: task {_ok(r.outcome['success'], 'succeeded', 'failed')}</p>")
        parts.append(_table(["goal object", "done"], [[_e(k), _ok(v)] for k, v in r.outcome["done"].items()]))
    parts.append("</body></html>\n")
    return "".join(parts)
