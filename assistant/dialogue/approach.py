"""The autonomous approach's geometry: where the move ends, how it gets there, what it says of it.

Pure functions of the arm's state, the object's centre and the learner's ``Intent``, with no I/O:
the dialogue manager (``manager.py``) decides when the move is made, the runner
(``assistant.py``) checks it whole on the arm before it is offered, and the study's time model
(``assistant.study.timing``) reads where it ended. ``inverse_of`` is the move that takes a made
one back ("undo", of an autonomous move or a command).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from assistant.learning.orientation import roll_turn_deg, world_roll_deg
from assistant.learning.types import Intent
from assistant.robot.types import ActionResult, RobotAction, RobotState, Vec3

if TYPE_CHECKING:
    from assistant.dialogue.types import DialogueConfig

ENDPOINT_ABOVE_M = 0.023
"""The target endpoint's height above the object's geometric centre, metres: the paper's
"endpoint located directly above the object at a distance of approximately 2.3 cm from the
object's geometric center" (Ralph & Moussa 2010, III-B.3, "Translation Stage Target Endpoint",
derived from where the grasps of their earlier study ended). The one definition: the dialogue's
``DialogueConfig.endpoint_offset_m`` defaults to it."""
AROUND_TOLERANCE_M = 0.0005
"""An approach ending this much below the paper's endpoint went to a learned height."""
ORIENT_TOLERANCE_DEG = 1.0
"""A predicted roll this close to the wrist's own is not worth a turn, degrees."""


def endpoint(object_xyz: Vec3, offset_m: float = ENDPOINT_ABOVE_M) -> Vec3:
    """The paper's target endpoint: directly above the object's geometric centre.

    >>> endpoint((0.4, 0.0, 0.01))
    (0.4, 0.0, 0.033)
    """
    x, y, z = object_xyz
    return (x, y, round(z + offset_m, 6))


def ends_around(target_xyz: Vec3, object_xyz: Vec3, endpoint_offset_m: float) -> bool:
    """True when an approach to ``target_xyz`` ends below the paper's endpoint over the object
    (``endpoint``): at a learned height, the open fingers either side of it. What the
    announcement, the message after the move and the study's time model all say of a move.

    >>> spoon, paper = (0.4, 0.0, 0.004), ENDPOINT_ABOVE_M
    >>> ends_around((0.4, 0.0, 0.004), spoon, paper), ends_around((0.4, 0.0, 0.027), spoon, paper)
    (True, False)
    """
    return target_xyz[2] - object_xyz[2] < endpoint_offset_m - AROUND_TOLERANCE_M


def moves_around(action: RobotAction, object_xyz: Vec3, endpoint_offset_m: float) -> bool:
    """True when ``action`` is an approach (a ``move_to``) that ends around the object."""
    target = action.target_xyz
    if action.kind != "move_to" or target is None:
        return False
    return ends_around(target, object_xyz, endpoint_offset_m)


def too_late(config: DialogueConfig, tool_xyz: Vec3, object_xyz: Vec3, target_xyz: Vec3) -> bool:
    """True when the approach was activated too late (paper, IV-C): the gripper is already at
    the move's end, or at or past the endpoint, within ``config.trigger_margin_m``."""
    return (
        math.dist(tool_xyz, target_xyz) <= config.trigger_margin_m
        or math.dist(tool_xyz, object_xyz) <= config.endpoint_offset_m + config.trigger_margin_m
    )


def roll_turns(robot: RobotState, intent: Intent) -> tuple[RobotAction, ...]:
    """The wrist turn to a predicted roll, made before the approach (none without a prediction).

    Turning first, while the gripper is still far from the object, keeps the fingers' sweep away
    from it; the roll does not move the tool point, so the approach checked from here still holds.
    The prediction is a world roll (J1 + J5): the approach turns the base and, ending pointing
    down, rolls J5 back by as much, so J1 + J5 set now is J1 + J5 at the endpoint.

    >>> r = RobotState((0, 0, 0, -45, 10), (0.3, 0, 0.16), -45.0, 10.0, 0.06)
    >>> [(a.joint, a.delta_deg) for a in roll_turns(r, Intent(roll_deg=-150.0))]
    [('roll', 20.0)]
    """
    if intent.roll_deg is None:
        return ()
    delta = roll_turn_deg(world_roll_deg(robot.joints_deg), intent.roll_deg)
    if abs(delta) < ORIENT_TOLERANCE_DEG:
        return ()
    return (RobotAction(kind="rotate", joint="roll", delta_deg=round(delta, 4)),)


def approach_action(
    config: DialogueConfig,
    object_xyz: Vec3,
    intent: Intent | None = None,
    *,
    learned_height: bool = True,
) -> RobotAction:
    """The autonomous approach: to the endpoint above the object, pointing down (by default).

    The runner checks it whole on the arm before the manager may announce it. An orientation
    prediction in ``intent`` sets the pitch it ends in (``pitch_deg``), where above the object
    it ends (``offset_xy_m``: where earlier grasps of the object ended) and, unless
    ``learned_height`` is False (the runner found that move refused), how high above its
    centre (``height_m``: as high as they closed, the fingers around the object); else the
    paper's 2.3 cm; a move to a learned height passes that point first (``via_xyz``) and comes
    straight down. The arm's check refuses a move whose gripper would come within 1 mm of an
    object on the way (``object_collision``), and the runner then falls back to 2.3 cm.

    >>> from assistant.dialogue.types import DialogueConfig
    >>> approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.01)).pitch_deg
    -90.0
    >>> approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.01), Intent(pitch_deg=-80)).pitch_deg
    -80
    >>> by_handle = Intent(offset_xy_m=(-0.02, 0.01))
    >>> held = approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.01), by_handle)
    >>> [round(v, 6) for v in held.target_xyz]
    [0.38, 0.01, 0.033]
    >>> low = approach_action(DialogueConfig("spoon"), (0.4, 0.0, 0.004), Intent(height_m=0.0))
    >>> low.target_xyz, low.via_xyz  # down onto it from the paper's height
    ((0.4, 0.0, 0.004), (0.4, 0.0, 0.027))
    """
    if intent is not None and intent.offset_xy_m is not None:
        dx, dy = intent.offset_xy_m
        object_xyz = (object_xyz[0] + dx, object_xyz[1] + dy, object_xyz[2])
    offset = config.endpoint_offset_m
    if learned_height and intent is not None and intent.height_m is not None:
        offset = intent.height_m
    target = endpoint(object_xyz, offset)
    # Below the paper's height, the open fingers come straight down onto the target from
    # there, as a hand does: a slanting line from afar would sweep them through the object.
    via = (
        endpoint(object_xyz, config.endpoint_offset_m)
        if offset < config.endpoint_offset_m
        else None
    )
    pitch = config.approach_pitch_deg
    if intent is not None and intent.pitch_deg is not None:
        pitch = intent.pitch_deg
    return RobotAction(kind="move_to", target_xyz=target, pitch_deg=pitch, via_xyz=via)


def inverse_of(action: RobotAction, result: ActionResult) -> RobotAction | None:
    """The action that undoes ``action`` as it was actually executed ("undo", of an
    autonomous move or a command): back to where it started, the turn it made turned back.

    >>> s = RobotState((0, 60, -30, -30, 0), (0.3, 0, 0.25), -30.0, 0.0, 0.06)
    >>> inverse_of(RobotAction(kind="open"), ActionResult(True, s, s)).kind
    'close'
    """
    before, after = result.before, result.after
    if action.kind in ("translate", "move_to"):
        pitch = None if action.pitch_deg is None else before.pitch_deg
        # Back the way it came: up to the point it came down from, if any, then back.
        return RobotAction(
            kind="move_to", target_xyz=before.tool_xyz, pitch_deg=pitch, via_xyz=action.via_xyz
        )
    if action.kind == "rotate":
        if action.joint == "roll":
            return RobotAction(
                kind="rotate", joint="roll", delta_deg=before.roll_deg - after.roll_deg
            )
        return RobotAction(
            kind="rotate", joint="pitch", delta_deg=before.pitch_deg - after.pitch_deg
        )
    if action.kind == "open":
        return RobotAction(kind="close")
    if action.kind == "close":
        return RobotAction(kind="open")
    return None


def target_params(action: RobotAction, rest: tuple[RobotAction, ...] = ()) -> dict[str, object]:
    """The announcement's facts: where the move ends, and whether it turns the wrist first."""
    moves = [a for a in (action, *rest) if a.kind == "move_to"]
    turns = any(a.kind == "rotate" for a in (action, *rest))
    return {"target_xyz": listed(moves[-1].target_xyz if moves else None), "turns": turns}


def announced(
    config: DialogueConfig,
    action: RobotAction,
    rest: tuple[RobotAction, ...],
    *,
    around: bool,
    habit_grasps: int = 0,
) -> dict[str, object]:
    """What an autonomous move's offer and announcement say: its facts, the object, whether it
    ends around the object, and whether it goes where the person grasped it before."""
    params = {**target_params(action, rest), "object": config.object_name, "around": around}
    return {**params, "habit_grasps": habit_grasps} if habit_grasps else params


def listed(xyz: Vec3 | None) -> list[float] | None:
    """A point as the log and the announcement give it: a list, rounded to 0.1 mm.

    >>> listed((0.123456, 0.0, 0.03304)), listed(None)
    ([0.1235, 0.0, 0.033], None)
    """
    return None if xyz is None else [round(v, 4) for v in xyz]
