"""docs/robots.md states the simulator's reach and the scene workspace, and the conformance suite's tolerances:
the numbers must be the code's."""

from __future__ import annotations

from pathlib import Path

from lemmo.robots import conformance
from lemmo.scene.workspace import REACHABLE
from lemmo.sim.sim_robot import REACH

DOC = (Path(__file__).parents[2] / "docs" / "robots.md").read_text()


def test_the_reach_and_the_workspace_are_the_codes():
    assert "x 0.15–0.90, y −0.70–0.70, z 0–0.50 m" in DOC and REACH.x_m == (0.15, 0.90)
    assert (REACH.y_m, REACH.z_m) == ((-0.70, 0.70), (0.0, 0.50))
    assert "x 0.30–0.80, y −0.45–0.45, z 0–0.30 m" in DOC
    assert (REACHABLE.x_m, REACHABLE.y_m, REACHABLE.z_m) == ((0.30, 0.80), (-0.45, 0.45), (0.0, 0.30))


def test_the_conformance_tolerances_are_the_codes():
    assert f"at least {conformance.MIN_CONDITION_RATE_HZ:.0f} Hz" in DOC
    assert f"under {conformance.FREE_RESISTANCE_N:.0f} N in a" in DOC
    assert f"*(checked: {conformance.POSITION_TOLERANCE_M * 1000:.0f} mm)*" in DOC


def test_the_ros2_robots_tolerances_are_the_codes():
    from lemmo.robots.ros2 import robot

    assert f"within {robot.POSITION_TOLERANCE_M * 1000:.0f} mm and {robot.ANGLE_TOLERANCE_RAD} rad of the target" in DOC
    assert f"narrower than {robot.MIN_OBJECT_WIDTH_M * 1000:.0f} mm closed on nothing" in DOC


def test_the_declared_limits_table_is_the_codes():
    """Each row of the declared limits table gives the simulator's value and the ros2 default."""
    from lemmo.robots.ros2.config import Limits
    from lemmo.sim.sim_robot import LIMITS

    defaults = Limits()
    for field in Limits.model_fields:
        row = next(line for line in DOC.splitlines() if line.startswith(f"| `{field}` |"))
        sim, ros2 = (cell.strip().split()[0] for cell in row.strip("|").split("|")[2:4])
        assert float(sim) == getattr(LIMITS, field) and float(ros2) == getattr(defaults, field), row
