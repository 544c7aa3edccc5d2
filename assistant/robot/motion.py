"""Eq. 1 of the paper: turn a primitive command into a concrete arm motion.

Two readings of eq. 1 (``MOTION_MODES``). ``toward`` (the default): a translation toward the
object moves f × the object's offset along the commanded axis, so "move left a lot" goes most of
the way *in that direction* and never past the object, which is how people read "a lot"; a
translation that does not lead toward the object moves f·d, d the Euclidean distance from the tool
centre point to the object's geometric centre. ``paper``: f·d for every translation, eq. 1 read
literally (with the spoon 17 cm to the left and 24 cm away, "move left a lot" then moves 21 cm and
ends 4 cm past it). Both keep a floor so that a move never vanishes when the gripper is already at
the object; an explicit distance ("two centimetres") overrides eq. 1. A rotation turns f·90° (or
the explicit angle) on the wrist roll (J5) or pitch (J4). This is a pure function: the arm decides
afterwards whether the motion is possible.

The user's axes are the world's (the user stands behind the robot looking along +x):
L +y, R −y, F +x, B −x, U +z, D −z.
"""

from __future__ import annotations

import logging
import math

from assistant.config import Motion
from assistant.language.types import Command
from assistant.robot.types import RobotAction, RobotState, Vec3

_LOGGER = logging.getLogger(__name__)

FLOOR_M = 0.003
"""The smallest translation eq. 1 may produce: 3 mm."""
CARRY_DISTANCE_M = 0.10
"""Eq. 1's d while the fingers hold the object: the distance to it is then about zero, so a
"move up" would only ever lift the floor's 3 mm. The paper's wizard moved a held object by eye;
we use a fixed 10 cm, so "move up" lifts 3 cm, "a little" 1 cm, "a lot" 9 cm."""
MOTION_MODES = tuple(m.value for m in Motion)
"""How a translation's size is read (module docstring); the first is the default."""
QUARTER_TURN_DEG = 90.0
"""A rotation turns f times this."""

AXES: dict[str, Vec3] = {
    "L": (0.0, 1.0, 0.0),
    "R": (0.0, -1.0, 0.0),
    "F": (1.0, 0.0, 0.0),
    "B": (-1.0, 0.0, 0.0),
    "U": (0.0, 0.0, 1.0),
    "D": (0.0, 0.0, -1.0),
}
"""Unit direction of each translation primitive, world frame."""

ROTATIONS: dict[str, tuple[str, float]] = {
    "RL": ("roll", 1.0),
    "RR": ("roll", -1.0),
    "TU": ("pitch", 1.0),
    "TD": ("pitch", -1.0),
}
"""Each rotation primitive: the wrist joint it turns and the sign."""


def translation_distance(
    command: Command,
    tool_xyz: Vec3,
    object_xyz: Vec3,
    *,
    floor_m: float = FLOOR_M,
    motion: str = "toward",
) -> float:
    """Eq. 1: how far a translation command moves, metres, in the ``motion`` reading.

    >>> from assistant.language.types import Command, Magnitude
    >>> translation_distance(Command("D"), (0.3, 0.0, 0.2), (0.3, 0.0, 0.0))
    0.06
    >>> lot = Command("L", Magnitude.A_LOT, 0.9)  # the object 17 cm to the left, 24 cm away
    >>> round(translation_distance(lot, (0.3, 0.0, 0.16), (0.25, 0.17, 0.004)), 3)
    0.153
    >>> round(translation_distance(lot, (0.3, 0.0, 0.16), (0.25, 0.17, 0.004), motion="paper"), 3)
    0.212
    >>> round(translation_distance(Command("R", Magnitude.A_LOT, 0.9), (0.3, 0.0, 0.16),
    ...                            (0.25, 0.17, 0.004)), 3)  # away from the object: as written
    0.212
    >>> translation_distance(Command("D", Magnitude.VERY_SMALL, 0.1), (0.3, 0, 0.01), (0.3, 0, 0))
    0.003
    >>> translation_distance(Command("L", Magnitude.EXPLICIT, None, distance_m=0.02), (0, 0, 0),
    ...                      (1, 1, 1))
    0.02
    """
    if command.distance_m is not None:
        return abs(float(command.distance_m))
    if motion not in MOTION_MODES:
        raise ValueError(f"expected motion in {MOTION_MODES}, actually: {motion!r}")
    factor = 0.3 if command.factor is None else float(command.factor)
    d = math.dist(tool_xyz, object_xyz)
    if motion == "toward" and command.primitive in AXES:
        axis = AXES[command.primitive]
        along = sum(a * (o - t) for a, o, t in zip(axis, object_xyz, tool_xyz, strict=True))
        if along > 0.0:
            d = along
    return round(max(factor * d, floor_m), 9)


def rotation_angle(command: Command) -> float:
    """How far a rotation command turns, degrees (unsigned).

    >>> from assistant.language.types import Command, Magnitude
    >>> rotation_angle(Command("RL", Magnitude.MORE, 0.6))
    54.0
    """
    if command.angle_deg is not None:
        return abs(float(command.angle_deg))
    factor = 0.3 if command.factor is None else float(command.factor)
    return round(factor * QUARTER_TURN_DEG, 9)


def plan(
    command: Command,
    state: RobotState,
    object_xyz: Vec3,
    *,
    floor_m: float = FLOOR_M,
    motion: str = "toward",
) -> RobotAction:
    """The motion a primitive command asks for, per eq. 1.

    Args:
        command: the parsed primitive with its magnitude.
        state: the arm now (its tool position is eq. 1's starting point).
        object_xyz: the target object's geometric centre, metres.
        floor_m: the smallest translation.
        motion: ``toward`` or ``paper``, the reading of eq. 1 (module docstring).

    Returns:
        A ``RobotAction``: ``translate`` with a world displacement, ``rotate`` on roll or pitch
        (positive = roll left / tilt up), or ``open``/``close``.

    >>> from assistant.language.types import Command, Magnitude
    >>> s = RobotState((0, 0, 0, 0, 0), (0.3, 0.1, 0.2), -45.0, 0.0, 0.06)
    >>> plan(Command("R", Magnitude.A_LOT, 0.9), s, (0.3, 0.1, 0.0)).delta_xyz
    (0.0, -0.18, 0.0)
    >>> a = plan(Command("TD"), s, (0.3, 0.1, 0.0))
    >>> a.kind, a.joint, a.delta_deg
    ('rotate', 'pitch', -27.0)
    >>> plan(Command("C"), s, (0.3, 0.1, 0.0)).kind
    'close'
    >>> from dataclasses import replace
    >>> plan(Command("U"), replace(s, gripping="key"), (0.3, 0.1, 0.2)).delta_xyz  # carried
    (0.0, 0.0, 0.03)
    """
    code = command.primitive
    if code in AXES:
        if state.gripping is not None and command.distance_m is None:
            factor = 0.3 if command.factor is None else float(command.factor)
            dist = round(max(factor * CARRY_DISTANCE_M, floor_m), 9)
        else:
            dist = translation_distance(
                command, state.tool_xyz, object_xyz, floor_m=floor_m, motion=motion
            )
        ux, uy, uz = AXES[code]
        delta = (round(ux * dist, 9) + 0.0, round(uy * dist, 9) + 0.0, round(uz * dist, 9) + 0.0)
        return RobotAction(kind="translate", delta_xyz=delta)
    if code in ROTATIONS:
        joint, sign = ROTATIONS[code]
        return RobotAction(kind="rotate", joint=joint, delta_deg=sign * rotation_angle(command))  # type: ignore[arg-type]
    if code == "O":
        return RobotAction(kind="open")
    if code == "C":
        return RobotAction(kind="close")
    raise ValueError(f"expected a primitive code, actually: {code!r}")
