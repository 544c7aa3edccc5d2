"""One-line descriptions of the arm and the object for the terminal: where, how far, what."""

from __future__ import annotations

import math
from collections.abc import Sequence

from assistant.dialogue.hints import render_guidance
from assistant.robot.guidance import grasp_guidance
from assistant.robot.types import RobotState, Vec3
from assistant.robot.views import ObjectView

MESSAGE_STYLES: dict[str, str] = {
    "rejected": "yellow",
    "refused": "yellow",
    "halted": "bold red",
    "stopped": "bold red",
    "announce_autonomous": "bold magenta",
    "offer_autonomous": "bold magenta",
    "prediction": "cyan",
    "grasped": "bold green",
    "moved": "green",
    "taught": "green",
    "forgot": "green",
}
"""The rich style of each kind of message, in the line mode and the app's transcript alike."""


def describe_state(state: RobotState, object_xyz: Vec3, object_name: str) -> str:
    """Where the gripper is and how far it is from the object, in centimetres and degrees.

    >>> from assistant.robot.types import RobotState
    >>> s = RobotState((0, 45, -45, -90, 0), (0.30, 0.0, 0.10), -90.0, 0.0, 0.05)
    >>> for part in describe_state(s, (0.30, 0.0, 0.0), "spoon").split(" | "):
    ...     print(part)
    gripper at x 30.0 y 0.0 z 10.0 cm, pitch -90°, roll 0°, open 5.0 cm
    spoon 10.0 cm away: 10.0 cm below
    """
    x, y, z = state.tool_xyz
    ox, oy, oz = object_xyz
    distance = math.dist(state.tool_xyz, object_xyz)
    parts = [
        f"gripper at x {x * 100:.1f} y {y * 100:.1f} z {z * 100:.1f} cm",
        f"pitch {state.pitch_deg:.0f}°",
        f"roll {state.roll_deg:.0f}°",
        f"open {state.opening_m * 100:.1f} cm",
    ]
    offsets = []
    # Where the object is as seen from the gripper, on the user's axes.
    for name_pos, name_neg, delta in (
        ("ahead", "behind", ox - x),
        ("to the left", "to the right", oy - y),
        ("above", "below", oz - z),
    ):
        if abs(delta) >= 0.005:
            offsets.append(f"{abs(delta) * 100:.1f} cm {name_pos if delta > 0 else name_neg}")
    where = f"{object_name} {distance * 100:.1f} cm away"
    if offsets:
        where += ": " + ", ".join(offsets)
    held = f" | holding the {state.holding}" if state.holding else ""
    return ", ".join(parts) + " | " + where + held


def describe_next(
    state: RobotState, obj: ObjectView, others: Sequence[ObjectView] = ()
) -> str | None:
    """The Arm panel's most pressing piece of guidance, for the line mode (None: nothing to do
    but what the last message said): a tilt, then the roll, then where the fingers are."""
    for hint in grasp_guidance(state, obj, others):
        if hint.key != "roll_ok":
            return render_guidance(hint.key, hint.params)
    return None
