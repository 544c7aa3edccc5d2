"""Grasp guidance from the real geometry: which roll the jaws need, where the fingers are, why a
close missed. Codes and numbers only; ``prompts.render_guidance`` turns them into words.

Why: the person at the terminal never sees the arm. What they need to grasp a 12 mm handle is the
three facts a person would see at a glance — do the jaws cross the object, are the fingers
around it or above or beside it, did the close catch it — computed here from the arm's joint
snapshot (``kinematics.forward``), the finger sizes, and the object URDF's boxes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from assistant.robot import kinematics as kin
from assistant.robot.types import RobotState
from assistant.tui.geometry import GripperView, ObjectView

ROLL_OK_DEG = 12.0
"""The jaws cross the object's long axis well enough within this (a pad's grip survives it)."""
DOWN_PITCH_DEG = -75.0
"""Steeper than this the gripper counts as pointing down (the roll then turns the jaws flat)."""
ABOVE_SLACK_M = 0.002
"""Fingertips this little above the object's top already count as around it."""
CLOSED_M = 0.0015
"""Pads closer than this have met: nothing is between them."""
OPEN_M = kin.MAX_OPENING_M - 0.003
"""Pads farther apart than this: the gripper is open."""


@dataclass(frozen=True, slots=True)
class Hint:
    """One piece of guidance: a code for ``prompts.render_guidance`` and its numbers."""

    key: str
    params: dict[str, Any] = field(default_factory=dict)


def roll_error_deg(gripper: GripperView, obj: ObjectView) -> float:
    """The roll that makes the jaws cross the object's long axis, degrees in [−90, 90).

    Positive is "rotate left" (counter-clockwise seen from above), as ``grasp_yaw_error_deg``.
    """
    jaw = gripper.pose.jaw
    jaw_yaw = math.degrees(math.atan2(jaw[1], jaw[0]))
    return ((obj.yaw_deg + 90.0) - jaw_yaw + 90.0) % 180.0 - 90.0


def grasp_guidance(state: RobotState, obj: ObjectView) -> tuple[Hint, ...]:
    """What a person should know about the grasp now, most pressing first."""
    name = obj.name
    if state.holding == name:
        return (Hint("holding", {"object": name}),)
    if state.gripping == name:
        return (Hint("gripping", {"object": name}),)
    gripper = GripperView.of(state)
    where = _where(gripper, obj)
    if state.opening_m < OPEN_M:
        if state.opening_m < CLOSED_M:
            return (Hint("missed", {"object": name, "cause": where.key}), Hint("reopen"))
        return (Hint("partly_closed", {"object": name, "opening_cm": state.opening_m * 100}),)
    hints: list[Hint] = []
    if state.pitch_deg > DOWN_PITCH_DEG:
        hints.append(Hint("tilt_down", {"pitch_deg": state.pitch_deg}))
    error = roll_error_deg(gripper, obj)
    if abs(error) <= ROLL_OK_DEG:
        hints.append(Hint("roll_ok", {"object": name}))
    else:
        hints.append(
            Hint(
                "roll",
                {
                    "object": name,
                    "direction": "left" if error > 0 else "right",
                    "degrees": abs(error),
                    "along": abs(error) > 45.0,
                },
            )
        )
    hints.append(where)
    return tuple(hints)


def _where(gripper: GripperView, obj: ObjectView) -> Hint:
    """Fingers around, above, beside (and which way) or on the object."""
    tip = gripper.pose.xyz
    local = obj.to_local(tip)
    top = obj.top_at(local[0], local[1])
    name = obj.name
    if top is None:
        # Beside it: say where its centre is from the fingertips, on the user's axes.
        dx, dy = obj.xyz[0] - tip[0], obj.xyz[1] - tip[1]
        return Hint("beside", {"object": name, "ahead_cm": dx * 100, "left_cm": dy * 100})
    left, right = (obj.top_at(*obj.to_local(p)[:2]) is not None for p in gripper.pads())
    landing = "left" if left else "right" if right else None
    height = tip[2] - top
    if height > ABOVE_SLACK_M:
        return Hint("above", {"object": name, "height_cm": height * 100, "landing": landing})
    if landing is not None:
        return Hint("pad_on", {"object": name, "side": landing})
    return Hint("around", {"object": name})
