"""Evaluation of the method as the paper's experiments do it, in the simulator (which evaluation may read).

`reference` the reference model (would a planned sequence accomplish the task?), `metrics` per-trial criteria,
Wilson intervals and group rates, `world` the simulated world per task, `trial` one paired trial over the groups,
`sharing` an execution shared by groups that would run it alike, `recall` skills a trial's executions share,
`conditions` Table I's condition trials, `runner` sequential / process / Ray execution, `report` JSON, tables,
charts and report.html, `paper` the paper's reported numbers.
"""
