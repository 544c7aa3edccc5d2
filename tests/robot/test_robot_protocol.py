"""PyBulletArm keeps the ``Robot`` protocol's promises, in the form the session log records."""

from __future__ import annotations

import json

from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import ActionResult, Robot, RobotAction, RobotState


def test_is_a_robot_and_its_values_serialise(arm: PyBulletArm) -> None:
    assert isinstance(arm, Robot)
    state = arm.reset(object_name="tweezers")
    assert isinstance(state, RobotState)
    assert RobotState.from_dict(json.loads(json.dumps(state.to_dict()))) == RobotState.from_dict(
        state.to_dict()
    )
    result = arm.execute(RobotAction("translate", delta_xyz=(0.0, 0.0, -0.02)))
    assert isinstance(result, ActionResult) and result.ok
    record = json.loads(json.dumps(result.to_dict()))
    assert record["ok"] is True and record["reason"] is None
    assert record["after"]["sim_time_s"] > record["before"]["sim_time_s"]
    assert json.dumps(arm.grasp_status().to_dict())
    assert arm.object_position() == arm.object_position("tweezers")
    assert arm.object_names() == ("comb", "spoon", "tweezers", "key", "clip")
    arm.stop()  # no motion running: harmless, and does not stop the next one
    assert arm.execute(RobotAction("open")).ok
