"""Each of the 12 primitives moves the simulated gripper the right way by the right amount.

Tolerance: 2 mm on positions, 2° on angles (what a user could notice), measured on the physics
state after the move, not on the plan.
"""

from __future__ import annotations

import math

import pytest
from robot_helpers import command, say

from assistant.robot.grasping import jaw_yaw_deg
from assistant.robot.kinematics import forward
from assistant.robot.motion import AXES, translation_distance
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import RobotAction

MM = 0.002
DEG = 2.0


def _pointing_down_above_comb(arm: PyBulletArm) -> None:
    arm.reset(object_name="comb")
    assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-45.0)).ok
    assert arm.move_to((0.28, 0.02, 0.09)).ok


@pytest.mark.parametrize("code", ["L", "R", "F", "B", "U", "D"])
@pytest.mark.parametrize("mag", ["", "a"])
def test_translation(arm: PyBulletArm, code: str, mag: str) -> None:
    _pointing_down_above_comb(arm)
    before = arm.state()
    want = translation_distance(
        command(f"{code}:{mag}"), before.tool_xyz, arm.object_position(), motion="paper"
    )
    result = say(arm, f"{code}:{mag}")
    assert result.ok, (result.reason, result.detail)
    moved = [a - b for a, b in zip(result.after.tool_xyz, before.tool_xyz, strict=True)]
    for axis, unit in enumerate(AXES[code]):
        assert abs(moved[axis] - unit * want) < MM, (axis, moved, want)
    assert abs(result.after.pitch_deg - before.pitch_deg) < DEG
    jaw_turn = jaw_yaw_deg(result.after.joints_deg) - jaw_yaw_deg(before.joints_deg)
    assert abs((jaw_turn + 90.0) % 180.0 - 90.0) < DEG
    assert result.after.opening_m == pytest.approx(before.opening_m, abs=0.001)
    assert result.duration_s > 0.0


@pytest.mark.parametrize(("code", "sign"), [("RL", 1.0), ("RR", -1.0)])
def test_roll(arm: PyBulletArm, code: str, sign: float) -> None:
    _pointing_down_above_comb(arm)
    before = arm.state()
    result = say(arm, code)
    assert result.ok
    assert result.after.roll_deg - before.roll_deg == pytest.approx(sign * 27.0, abs=DEG)
    assert math.dist(result.after.tool_xyz, before.tool_xyz) < MM
    assert abs(result.after.pitch_deg - before.pitch_deg) < DEG
    # Seen from above, "rotate left" turns the jaw counter-clockwise.
    jaw_turn = jaw_yaw_deg(result.after.joints_deg) - jaw_yaw_deg(before.joints_deg)
    assert (jaw_turn + 90.0) % 180.0 - 90.0 == pytest.approx(sign * 27.0, abs=DEG)


@pytest.mark.parametrize(("code", "sign"), [("TU", 1.0), ("TD", -1.0)])
def test_tilt(arm: PyBulletArm, code: str, sign: float) -> None:
    arm.reset(object_name="comb")
    assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-15.0)).ok
    before = arm.state()
    result = say(arm, code)
    assert result.ok
    assert result.after.pitch_deg - before.pitch_deg == pytest.approx(sign * 27.0, abs=DEG)
    assert abs(result.after.roll_deg - before.roll_deg) < DEG
    # The wrist turns about its own axis: the wrist point stays, the fingertips swing.
    wrist_moved = math.dist(
        forward(result.after.joints_deg).wrist_xyz, forward(before.joints_deg).wrist_xyz
    )
    assert wrist_moved < MM
    dz = result.after.tool_xyz[2] - before.tool_xyz[2]
    assert dz * sign > 0.01


def test_close_and_open(arm: PyBulletArm) -> None:
    _pointing_down_above_comb(arm)
    before = arm.state()
    closed = say(arm, "C")
    assert closed.ok and closed.after.opening_m < 0.001
    opened = say(arm, "O")
    assert opened.ok and opened.after.opening_m == pytest.approx(0.06, abs=0.001)
    assert math.dist(opened.after.tool_xyz, before.tool_xyz) < MM


def test_floor_near_the_object(arm: PyBulletArm) -> None:
    """0.1 × d below the 3 mm floor still moves 3 mm."""
    arm.reset(object_name="clip")
    obj = arm.object_position()
    assert arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-45.0)).ok
    assert arm.move_to((obj[0], obj[1], obj[2] + 0.012)).ok
    before = arm.state()
    result = say(arm, "U:s")
    assert result.ok
    assert result.after.tool_xyz[2] - before.tool_xyz[2] == pytest.approx(0.003, abs=0.0005)
