"""Fakes for unit tests of one stage only; every path is also tested with the real parts."""

from __future__ import annotations

import math
from dataclasses import replace

from assistant.dialogue.types import Intent
from assistant.robot.types import ActionResult, RobotAction, RobotState, Vec3


class FakeRobot:
    """A kinematic point arm that records actions and can be told to refuse or to grasp.

    ``refuse`` maps an action kind to a reason code returned instead of moving. Closing within
    ``grasp_radius_m`` of the object, then moving up, counts as holding it.
    """

    def __init__(self, *, object_xyz: Vec3 = (0.35, 0.0, 0.005), object_name: str = "spoon"):
        self.object_xyz = object_xyz
        self.object_name = object_name
        self.actions: list[RobotAction] = []
        self.refuse: dict[str, str] = {}
        self.stops = 0
        self.grasp_radius_m = 0.02
        self._closed_on_object = False
        self._state = self._home()

    @staticmethod
    def _home() -> RobotState:
        return RobotState((0.0, 60.0, -30.0, -30.0, 0.0), (0.30, 0.0, 0.25), -30.0, 0.0, 0.06)

    def reset(self, *, seed: int | None = None, object_name: str | None = None) -> RobotState:
        self.object_name = object_name or self.object_name
        self._state = self._home()
        self._closed_on_object = False
        self.actions.clear()
        return self._state

    def state(self) -> RobotState:
        return self._state

    def object_position(self, name: str | None = None) -> Vec3:
        return self.object_xyz

    def stop(self) -> None:
        self.stops += 1

    def close(self) -> None:
        pass

    def check(self, action: RobotAction) -> ActionResult:
        reason = self.refuse.get(action.kind)
        return ActionResult(ok=reason is None, before=self._state, after=self._state, reason=reason)

    def execute(self, action: RobotAction) -> ActionResult:
        self.actions.append(action)
        before = self._state
        if action.kind in self.refuse:
            return ActionResult(
                ok=False, before=before, after=before, reason=self.refuse[action.kind]
            )
        s = before
        if action.kind == "translate":
            s = replace(
                s, tool_xyz=tuple(a + d for a, d in zip(s.tool_xyz, action.delta_xyz, strict=True))
            )
        elif action.kind == "move_to" and action.target_xyz is not None:
            s = replace(s, tool_xyz=action.target_xyz)
            if action.pitch_deg is not None:
                s = replace(s, pitch_deg=action.pitch_deg)
        elif action.kind == "rotate":
            if action.joint == "roll":
                s = replace(s, roll_deg=s.roll_deg + action.delta_deg)
            else:
                s = replace(s, pitch_deg=s.pitch_deg + action.delta_deg)
        elif action.kind == "open":
            s = replace(s, opening_m=0.06, holding=None)
            self._closed_on_object = False
        elif action.kind == "close":
            near = math.dist(s.tool_xyz, self.object_xyz) <= self.grasp_radius_m
            self._closed_on_object = near
            s = replace(s, opening_m=0.004 if near else 0.0)
        if (
            self._closed_on_object
            and action.kind == "translate"
            and action.delta_xyz[2] > 0
            and s.tool_xyz[2] > self.object_xyz[2] + 0.01
        ):
            s = replace(s, holding=self.object_name)
        self._state = s
        return ActionResult(ok=True, before=before, after=s, duration_s=0.5)


class ScriptedIntent:
    """An intent source that returns the given intents in turn (then empty ones)."""

    def __init__(self, intents: list[Intent]):
        self.intents = list(intents)
        self.observed: list[str] = []
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1

    def observe(self, primitive: str, step: object = None) -> Intent:
        self.observed.append(primitive)
        return self.intents.pop(0) if self.intents else Intent()
