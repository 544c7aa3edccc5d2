"""A wrist rotation that overshoots its soft limit slightly stops at the limit (not refused)."""

from __future__ import annotations

import pytest

from assistant.robot.types import RobotAction


def test_tilting_down_near_the_vertical_stops_at_minus_ninety(arm):
    arm.reset(object_name="spoon")
    start = arm.state().pitch_deg
    assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-85.4 - start)).ok
    result = arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-9.0))
    assert result.ok
    assert result.after.pitch_deg == pytest.approx(-90.0, abs=0.05)
    # Already at the limit: a further tilt down is refused and nothing moves.
    again = arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-9.0))
    assert not again.ok and again.reason == "joint_limit"
    assert again.after.joints_deg == pytest.approx(again.before.joints_deg, abs=1e-3)


def test_a_large_overshoot_is_still_refused(arm):
    arm.reset(object_name="spoon")
    result = arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-54.0))  # −45 → −99
    assert not result.ok and result.reason == "joint_limit"


def test_a_turn_asked_beforehand_answers_as_the_arm_does_at_the_limit(arm):
    """The Arm panel asks ``check_turn`` from the measured joints, which trail the commanded
    ones by a hair: at J4 = −90.001° every roll was refused as a joint limit, and the panel said
    the wrist could not turn, while the arm turned it."""
    from assistant.robot.trajectory import check_turn

    arm.reset(object_name="spoon")
    start = arm.state().pitch_deg
    assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-90.0 - start)).ok
    measured = list(arm.state().joints_deg)
    measured[3] = -90.001  # as measured after such a tilt
    assert check_turn(tuple(measured), 4, 9.0, arm.state().opening_m) is None
    assert arm.execute(RobotAction("rotate", joint="roll", delta_deg=9.0)).ok
    refused = check_turn(tuple(measured), 3, -9.0, arm.state().opening_m)  # past the limit
    assert refused is not None and refused.reason == "joint_limit"
