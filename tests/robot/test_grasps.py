"""Scripted command sequences grasp and lift each of the five objects, physically.

Each script is what a user might say (via eq. 1, from the home pose): tilt down, rotate the jaw
across the object, approach, descend, close, lift. Success is judged by the simulator's contacts:
both finger pads touch the object and it rose at least 1 cm with the gripper.
"""

from __future__ import annotations

import numpy as np
import pytest
from robot_helpers import say

from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import RobotAction

SCRIPTS: dict[str, str] = {
    "comb": "TD TD:s TD:s RL RL:s F:m F:s D:a D:a C U U U U",
    "spoon": "TD TD:s TD:s RL:m L:a F R:s F:s R:s D:a D:a D C U U U U",
    "tweezers": "TD TD:s TD:s RL:a RR:s R:a F L:s F:s L:s D:a D:a D:m C U U U U",
    "key": "TD TD:s TD:s RR:m RL:s F:m L:m F:s L:s D:a D:a C U U U U",
    "clip": "TD TD:s TD:s RR F:m R:m F:s R:s D:a D:a C U U U U",
}
"""Tokens: primitive code, then ``:s`` a little, (none) default, ``:m`` more, ``:a`` a lot."""


@pytest.mark.parametrize("name", list(SCRIPTS))
def test_script_grasps_and_lifts(arm: PyBulletArm, name: str) -> None:
    arm.reset(object_name=name)
    rest = arm.object_position()
    closed_at = None
    for token in SCRIPTS[name].split():
        result = say(arm, token)
        assert result.ok, (token, result.reason, result.detail)
        if token == "C":
            closed_at = result.after.tool_xyz[2]
            assert result.after.opening_m > 0.002, "the fingers closed on nothing"
    status = arm.grasp_status()
    assert status.object == name
    assert status.both_fingers
    assert status.lifted_m >= 0.01
    assert status.success
    assert arm.state().holding == name
    # It rose with the gripper, not merely tipped up.
    assert closed_at is not None
    tool_rise = arm.state().tool_xyz[2] - closed_at
    assert status.lifted_m == pytest.approx(tool_rise, abs=0.003)
    assert arm.object_position()[2] - rest[2] == pytest.approx(status.lifted_m)


def test_held_object_travels_and_drops_on_open(arm: PyBulletArm) -> None:
    arm.reset(object_name="comb")
    for token in SCRIPTS["comb"].split():
        assert say(arm, token).ok
    assert say(arm, "U:30").ok and say(arm, "L:40").ok
    assert arm.grasp_status().success
    assert say(arm, "O").ok
    arm.step(120)
    status = arm.grasp_status()
    assert not status.success and not status.both_fingers
    assert status.lifted_m < 0.002
    assert arm.state().holding is None


def test_closing_beside_an_object_is_no_grasp(arm: PyBulletArm) -> None:
    arm.reset(object_name="clip")
    x, y, z = arm.object_position()
    assert say(arm, "TD:45").ok
    assert arm.move_to((x - 0.035, y, z)).ok  # 35 mm short of the clip's centre
    for token in ["C", "U", "U", "U", "U"]:
        assert say(arm, token).ok, token
    status = arm.grasp_status()
    assert not status.success and not status.both_fingers
    assert arm.state().holding is None


@pytest.mark.parametrize("name", list(SCRIPTS))
def test_grasps_tolerate_a_users_imprecision(arm: PyBulletArm, name: str) -> None:
    """Closing a few mm and degrees off the ideal pose, at or a little below the object's centre
    height, still grasps: the physics is not tuned to one exact pose."""
    rng = np.random.default_rng(2026)
    for _ in range(4):
        arm.reset(object_name=name)
        x, y, z = arm.object_position()
        dx, dy = rng.uniform(-0.003, 0.003, 2)
        dyaw = rng.uniform(-8.0, 8.0)
        grasp_z = max(0.0015, z + rng.uniform(-0.0015, 0.0005))
        assert say(arm, "TD:45").ok
        assert arm.move_to((x + dx, y + dy, 0.04)).ok
        turn = arm.grasp_yaw_error_deg() + dyaw
        assert arm.execute(RobotAction("rotate", joint="roll", delta_deg=turn)).ok
        assert arm.move_to((x + dx, y + dy, grasp_z)).ok
        assert say(arm, "C").ok
        assert say(arm, "U:20").ok
        assert arm.grasp_status().success, (dx, dy, dyaw, grasp_z)


@pytest.mark.parametrize(
    ("along_m", "tips_z", "above_m"),
    [(-0.04, 0.0085, 0.0039), (0.05, 0.012, 0.0040), (-0.04, 0.006, 0.0014)],
)
def test_a_close_over_the_object_says_how_far_above_the_part_under_the_jaws(
    arm: PyBulletArm, along_m: float, tips_z: float, above_m: float
) -> None:
    """Over the spoon's handle (4.3 mm high there), lower than its bowl (8 mm): the fingertips
    closed above the handle, not "it slipped out" (the bounding box's top, the bowl's, had
    judged a close 8.5 mm up over the handle as on the spoon); over the bowl, by the bowl."""
    arm.reset(object_name="spoon")
    assert say(arm, "TD:45").ok
    assert arm.execute(RobotAction("rotate", joint="roll", delta_deg=arm.grasp_yaw_error_deg())).ok
    (x, y, _), yaw = arm.object_position(), np.radians(arm.object_yaw_deg())
    point = (x + along_m * np.cos(yaw), y + along_m * np.sin(yaw), tips_z)
    assert arm.move_to(point).ok
    grasp = arm.execute(RobotAction("close")).extra["grasp"]
    assert grasp["held"] is False and grasp["miss"] == "above"
    assert grasp["by"] == pytest.approx(above_m, abs=0.0005)
