"""Grasp guidance from the real geometry: which roll the jaws need, where the fingers are, why a
close missed. Codes and numbers only; ``dialogue.hints.render_guidance`` turns them into words.

Why: the person at the terminal never sees the arm. What they need to grasp a 12 mm handle is the
three facts a person would see at a glance — do the jaws cross the object, are the fingers
around it or above or beside it, did the close catch it — computed here from the arm's joint
snapshot (``kinematics.forward``), the finger sizes, and the object URDF's boxes.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from assistant.language.types import MAGNITUDE_FACTORS, Command, Magnitude
from assistant.robot import kinematics as kin
from assistant.robot import trajectory
from assistant.robot.motion import QUARTER_TURN_DEG, translation_distance
from assistant.robot.types import RobotState, Vec3
from assistant.robot.views import GripperView, ObjectView

ROLL_OK_DEG = 12.0
"""The jaws cross the object's long axis well enough within this (a pad's grip survives it)."""
DOWN_PITCH_DEG = -75.0
"""Steeper than this the gripper counts as pointing down (the roll then turns the jaws flat)."""
STRAIGHT_DOWN_DEG = -88.0
"""Steeper than this the fingers hang level: no tilt brings their corners lower."""
PINCH_M = 0.0015
"""The pads must reach this far below the object's top to pinch it (or half its thickness,
if it is thinner): a close with less overlap slides over the top (seen on the spoon's handle)."""
HEIGHT_TOLERANCE_M = 0.0005
"""Closer than this to the pinching height is there (the arm's moves are not finer)."""
ROOM_MARGIN_M = 0.0002
"""A move down is quoted only this far short of the table's limit (the arm's line drifts by
a fraction of a millimetre from the straight one, and refused a step that used all of it)."""
CLOSED_M = 0.0015
"""Pads closer than this have met: nothing is between them."""
OPEN_M = kin.MAX_OPENING_M - 0.003
"""Pads farther apart than this: the gripper is open."""


def turn_for(degrees: float) -> tuple[str, float]:
    """The largest magnitude whose turn does not overshoot ``degrees`` by more than a few
    degrees (a little, when even that does): (``Magnitude`` value, its degrees).

    >>> turn_for(50.0)
    ('more', 54.0)
    >>> turn_for(18.0)
    ('very_small', 9.0)
    """
    best = (Magnitude.VERY_SMALL.value, MAGNITUDE_FACTORS[Magnitude.VERY_SMALL] * QUARTER_TURN_DEG)
    for magnitude, factor in sorted(MAGNITUDE_FACTORS.items(), key=lambda item: item[1]):
        turn = factor * QUARTER_TURN_DEG
        if turn <= abs(degrees) + 4.0:
            best = (magnitude.value, round(turn, 1))
    return best


PITCH_JOINT, ROLL_JOINT = 3, 4
"""The wrist joints "tilt" and "rotate" turn (J4, J5)."""


@dataclass(frozen=True, slots=True)
class Blocked:
    """Why not even the smallest turn fits: the arm's refusal reason (``table_collision``...)
    or ``object``, with the object the fingers would push into."""

    reason: str
    into: str | None = None


def fitting_turn(
    state: RobotState, joint_index: int, degrees: float, objects: Sequence[ObjectView] = ()
) -> tuple[str, float] | Blocked:
    """``turn_for(degrees)``, or the largest smaller magnitude whose turn the arm would make from
    ``state`` (signed ``degrees``: the joint's direction) without a finger going into one of
    ``objects``; else what stops even "a little"."""
    magnitude, turn = turn_for(degrees)
    delta = turn if degrees >= 0 else -turn
    refusal = trajectory.check_turn(state.joints_deg, joint_index, delta, state.opening_m)
    room, blocked = (
        (refusal.possible or 0.0, Blocked(refusal.reason)) if refusal else (math.inf, None)
    )
    pushed = _turn_into(objects, state, joint_index, delta)
    if pushed is not None and pushed[0] < room:
        room, blocked = pushed[0], Blocked("object", pushed[1])
    if blocked is None:
        return magnitude, turn
    for smaller, factor in sorted(MAGNITUDE_FACTORS.items(), key=lambda item: -item[1]):
        degrees_of = round(factor * QUARTER_TURN_DEG, 1)
        if degrees_of < turn and degrees_of <= room + 1e-6:
            return smaller.value, degrees_of
    return blocked


def _turn_into(
    objects: Sequence[ObjectView], state: RobotState, joint_index: int, delta: float
) -> tuple[float, str] | None:
    """The degrees of the turn made before a corner of the gripper would go into one of the
    objects (over it and below its top), at the arm's own angle steps, and which; None when
    none would. The arm's check knows the table, not the objects: pushed, it stops with the
    object shoved."""
    if not objects:
        return None
    steps = trajectory.turn_steps(state.joints_deg, joint_index, delta)
    start = _inside(objects, steps[0], state.opening_m)
    for k, joints in enumerate(steps[1:], start=1):
        entered = _inside(objects, joints, state.opening_m) - start
        if entered:
            return abs(delta) * (k - 1) / (len(steps) - 1), min(entered)[0]
    return None


def _highest(obj: ObjectView) -> float:
    """No part of the object is higher than this (world z; a sloping box's far end included)."""
    return obj.xyz[2] + max(
        box.centre[2] + box.size[2] / 2 + abs(math.sin(box.pitch_rad)) * box.size[0] / 2
        for box in obj.boxes
    )


def _inside(
    objects: Sequence[ObjectView], joints_deg: tuple[float, ...], opening_m: float
) -> set[tuple[str, int]]:
    """Which corners of the gripper in this pose are inside which object (below its top: a
    corner passing just over it touches nothing, and the arm makes that move)."""
    points = [p for part in trajectory.gripper_points(joints_deg, opening_m) for p in part]
    low = min(p[2] for p in points)
    inside = set()
    for obj in objects:
        if low > _highest(obj):  # the whole gripper is above it
            continue
        for i, point in enumerate(points):
            local = obj.to_local(point)
            span = obj.span_at(local[0], local[1])
            if span is not None and point[2] < span[1]:
                inside.add((obj.name, i))
    return inside


def step_for(primitive: str, gap_m: float, tool_xyz: Vec3, object_xyz: Vec3) -> tuple[str, float]:
    """The largest magnitude whose ``primitive`` move (eq. 1, as the arm will make it) is no
    longer than ``gap_m`` (a little, when even that is): (``Magnitude`` value, its step in metres).

    >>> step_for("D", 0.0095, (0.3, 0.0, 0.016), (0.3, 0.0, 0.004))  # 12 mm over the centre
    ('more', 0.0072)
    >>> step_for("D", 0.001, (0.3, 0.0, 0.008), (0.3, 0.0, 0.004))  # every step is 3 mm or more
    ('very_small', 0.003)
    >>> step_for("L", 0.17, (0.3, 0.0, 0.16), (0.25, 0.17, 0.004))  # "a lot" is 0.9 of the way
    ('a_lot', 0.153)
    """
    best: tuple[str, float] | None = None
    for magnitude, factor in sorted(MAGNITUDE_FACTORS.items(), key=lambda item: item[1]):
        step = translation_distance(Command(primitive, magnitude, factor), tool_xyz, object_xyz)
        if best is None or step <= gap_m + 1e-9:
            best = (magnitude.value, step)
    assert best is not None
    return best


@dataclass(frozen=True, slots=True)
class Hint:
    """One piece of guidance: a code for ``dialogue.hints.render_guidance`` and its numbers."""

    key: str
    params: dict[str, Any] = field(default_factory=dict)


def roll_error_deg(gripper: GripperView, obj: ObjectView) -> float:
    """The roll that makes the jaws cross the object's long axis, degrees in [−90, 90).

    Positive is "rotate left" (counter-clockwise seen from above), as ``grasp_yaw_error_deg``.
    """
    jaw = gripper.pose.jaw
    jaw_yaw = math.degrees(math.atan2(jaw[1], jaw[0]))
    return ((obj.yaw_deg + 90.0) - jaw_yaw + 90.0) % 180.0 - 90.0


def grasp_guidance(
    state: RobotState, obj: ObjectView, others: Sequence[ObjectView] = ()
) -> tuple[Hint, ...]:
    """What a person should know about the grasp of ``obj`` now, most pressing first (no turn
    is quoted that would push a finger into it or into one of the ``others`` on the table)."""
    objects = (obj, *others)
    name = obj.name
    if state.holding == name:
        return (Hint("holding", {"object": name}),)
    if state.gripping == name:
        return (Hint("gripping", {"object": name}),)
    gripper = GripperView.of(state)
    room = trajectory.room_below(state.joints_deg, state.opening_m)
    # Pointing straight down is both the first hint and, by the table, what lets the fingers
    # lower: worked out once, and only if one of them asks.
    tilt = functools.cache(lambda: _turn(state, PITCH_JOINT, -(state.pitch_deg + 90.0), objects))
    where = _where(
        gripper, obj, room_m=room, tilt=tilt if state.pitch_deg > STRAIGHT_DOWN_DEG else None
    )
    if state.opening_m < OPEN_M:
        if state.opening_m < CLOSED_M:
            # Why it missed: where the jaws were, judged as they were before closing.
            before = GripperView(gripper.pose, kin.MAX_OPENING_M)
            cause = _where(before, obj).key
            return (Hint("missed", {"object": name, "cause": cause}), Hint("reopen"))
        return (Hint("partly_closed", {"object": name, "opening_cm": state.opening_m * 100}),)
    hints: list[Hint] = []
    if state.pitch_deg > DOWN_PITCH_DEG:
        hints.append(Hint("tilt_down", {"object": name, "pitch_deg": state.pitch_deg, **tilt()}))
    error = roll_error_deg(gripper, obj)
    if abs(error) <= ROLL_OK_DEG:
        hints.append(Hint("roll_ok", {"object": name}))
    else:
        lo, hi = kin.JOINT_LIMITS_DEG[ROLL_JOINT]
        wrist = state.joints_deg[ROLL_JOINT]
        if not lo <= wrist + error <= hi:  # the jaws line up as well the other way round
            error -= math.copysign(180.0, error)
        turn = _turn(state, ROLL_JOINT, error, objects)
        hints.append(
            Hint(
                "roll",
                {
                    "object": name,
                    "direction": "left" if error > 0 else "right",
                    "degrees": abs(error),
                    "along": 45.0 < abs(error) < 135.0,
                    **turn,
                },
            )
        )
    hints.append(where)
    return tuple(hints)


def _turn(
    state: RobotState, joint_index: int, degrees: float, objects: Sequence[ObjectView]
) -> dict[str, Any]:
    """A turn hint's numbers: the magnitude to say and its degrees, or what stops it."""
    fit = fitting_turn(state, joint_index, degrees, objects)
    if isinstance(fit, Blocked):
        return {"blocked": fit.reason, **({"into": fit.into} if fit.into else {})}
    return {"magnitude": fit[0], "turn": fit[1]}


def _where(
    gripper: GripperView,
    obj: ObjectView,
    *,
    room_m: float = math.inf,
    tilt: Callable[[], dict[str, Any]] | None = None,
) -> Hint:
    """Fingers around, above, beside (and which way) or on the object; above it with the table
    in the way (``room_m``: how far the gripper can still go down; ``tilt``: the turn to point
    straight down, which brings a tilted finger's lowest corner up, when it is tilted)."""
    tip = gripper.pose.xyz
    local = obj.to_local(tip)
    name = obj.name
    if obj.top_at(local[0], local[1]) is None:
        # Beside it: say where its centre is from the fingertips, on the user's axes.
        dx, dy = obj.xyz[0] - tip[0], obj.xyz[1] - tip[1]
        code = ("F" if dx > 0 else "B") if abs(dx) > abs(dy) else ("L" if dy > 0 else "R")
        magnitude, step = step_for(code, max(abs(dx), abs(dy)) + HEIGHT_TOLERANCE_M, tip, obj.xyz)
        offsets = {"ahead_cm": dx * 100, "left_cm": dy * 100}
        return Hint("beside", {"object": name, **offsets, "move": code, "magnitude": magnitude,
                               "step_cm": step * 100})  # fmt: skip
    left, right = (obj.top_at(*obj.to_local(p)[:2]) is not None for p in gripper.pads())
    landing = "left" if left else "right" if right else None
    span = obj.span_at(local[0], local[1])
    assert span is not None
    bottom, top = span
    reach = top - min(PINCH_M, (top - bottom) / 2)
    height = tip[2] - reach
    if height > HEIGHT_TOLERANCE_M:
        room = room_m - ROOM_MARGIN_M
        magnitude, step = step_for("D", min(height + HEIGHT_TOLERANCE_M, room), tip, obj.xyz)
        if step > room + 1e-9:  # even the smallest step meets the table
            if tilt is not None and "blocked" not in tilt():
                return Hint("table_tilt", {"object": name, "height_cm": height * 100,
                                           **tilt()})  # fmt: skip
            return Hint("table_close", {"object": name, "height_cm": height * 100})
        return Hint("above", {"object": name, "height_cm": height * 100, "landing": landing,
                              "magnitude": magnitude, "step_cm": step * 100})  # fmt: skip
    if landing is not None:
        return Hint("pad_on", {"object": name, "side": landing})
    return Hint("around", {"object": name})
