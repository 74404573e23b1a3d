"""Reasoning about a demonstration: the stages that turn skills, key frames and F/T signals into a task plan.

`lemmo.conditions.sandbox` checks and runs the success conditions a reasoner writes as source text.
"""
