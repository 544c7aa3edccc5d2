"""The arm: the ``Robot`` protocol, eq. 1 motion planning, and the simulated CRS A255."""

from __future__ import annotations

from assistant.robot.types import ActionResult, Robot, RobotAction, RobotState

__all__ = ["ActionResult", "Robot", "RobotAction", "RobotState"]
