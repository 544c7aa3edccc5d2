"""The arm: the ``Robot`` protocol, eq. 1 motion planning, and the simulated CRS A255.

``from assistant.robot.pybullet_arm import PyBulletArm`` for the simulator (imported on demand:
it loads PyBullet); ``from assistant.robot.motion import plan`` for eq. 1.
"""

from __future__ import annotations

from assistant.robot.motion import plan
from assistant.robot.types import (
    REASONS,
    ActionResult,
    GraspStatus,
    Robot,
    RobotAction,
    RobotState,
)

__all__ = [
    "REASONS",
    "ActionResult",
    "GraspStatus",
    "Robot",
    "RobotAction",
    "RobotState",
    "plan",
]
