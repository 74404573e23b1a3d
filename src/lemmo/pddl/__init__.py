"""PDDL for skill libraries: the domain model, reading reasoners' text, problems from scenes, planning, validation."""
