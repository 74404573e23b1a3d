"""The simulated rig: the task worlds in MuJoCo, their sensors, the robot a plan drives and the ground truth.

`world` holds the physics loop every simulated task shares; `builder` and `entities` compose a task's world from
the rig's hands, camera and table and the task's props; `robot`, `sensors` and `tactile` model the gripper, the
wrist F/T sensor and the gel pads' loads, and the GelSight-style images; `sim_robot` implements the skills' `RobotController`
and `Perception` on a world; `session` assembles a simulated execution from a scene; `recorder` and `demonstrator`
record demonstrations; `outcome` reads the ground truth; `plugin` is the simulator as a robot (`--robot sim`).

The simulator and its truth are the world side: nothing outside `sim/`, `eval/`, `tasks/`, `cli/` and
`pipeline.py` may import it (tests/test_architecture.py asserts it). Importing this package imports none of its
modules, so `import lemmo.sim` does not load MuJoCo.
"""
