"""Orientation prediction: the gripper pitch and roll a grasp of an object is likely to end in.

Beyond the paper (IV-B expects it to bring most grasps to about ten commands): the autonomous
move of Phase II brings the gripper above the object but keeps its orientation, so users spend
commands re-orienting it. This predictor reads the final poses of earlier *successful* grasps
of the same object — the user's own first, then everyone's — and proposes the pitch and roll to
turn to during the autonomous move.

- Pitch: the arithmetic mean of the past pitches (they lie in [−90, 90]°, no wrap-around).
- Roll: a circular mean on the parallel gripper's half-turn symmetry (a roll of r and of r + 180°
  put the two identical finger pads in the same places), i.e. the mean direction of 2·r halved,
  returned in [−90, 90). A plain mean of 85° and −95° (the same grasp) would give a
  perpendicular −5°; the axial mean gives 85°. The dialogue turns the wrist by the shortest
  equivalent amount (:func:`roll_turn_deg`).
- The roll is measured from the world's x axis, not from the turret: J1 + J5
  (:func:`world_roll_deg`). The wrist's own J5 says nothing about the fingers without the
  base's turn: the approach turns the base and, pointing down, turns J5 back by as much so the
  jaw keeps its direction (``robot.trajectory.plan_line``), so only J1 + J5 survives the move.
- Where: the mean offset of the tool at those closes from the object's geometric centre, seen
  from above (``offset_xy_m``): the endpoint of the autonomous move goes above that point,
  not above the centre, as the paper's 2.3 cm came from where study-1 grasps ended (III-B.3).
  People hold a spoon by its handle: the centre is 2 cm from where every grasp of it ended.
- How high: the height of the tool at those closes above the object's centre (``height_m``),
  the mean plus one standard deviation of them — above where most of the earlier grasps
  closed, derived as the paper derived its 2.3 cm (from where earlier sessions ended, III-C.3)
  and as conservative as the earlier grasps are spread: the move ends with the open fingers
  around the object, where a close grasps it. The arm checks the whole move first and refuses
  one that would bring a finger within 1 mm of an object (``object_collision``); the dialogue
  then falls back to the paper's 2.3 cm (``dialogue.assistant``).

The final pose of a session is ``pose_after`` of its last ``C`` (close) command before the grasp
succeeded (a lift does not change the orientation), else of its last command.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

_LOGGER = logging.getLogger(__name__)

MIN_OWN_GRASPS = 1
"""How many of the user's own grasps of the object are enough to predict from them alone."""
RESOLUTION_DEG = 0.1
"""Predictions are rounded to this: a logged pitch of −90.0003° (the arm's reading, a hair
past the wrist's −90° limit) must not ask for a pose the arm refuses."""


@dataclass(frozen=True, slots=True)
class GraspPose:
    """The gripper's orientation at the end of one successful grasp."""

    user: str
    object_name: str
    pitch_deg: float
    """Gripper pitch from horizontal; −90 points straight down."""
    roll_deg: float
    """Wrist roll from the world's x axis (J1 + J5, :func:`world_roll_deg`), degrees."""
    offset_xy_m: tuple[float, float] = (0.0, 0.0)
    """The tool at the close minus the object's geometric centre, x and y, metres."""
    height_m: float | None = None
    """The tool's height at the close above the object's geometric centre, metres (None: not
    known, e.g. a history without the object's position)."""


@dataclass(frozen=True, slots=True)
class OrientationPrediction:
    """The orientation the autonomous move should end in."""

    pitch_deg: float
    roll_deg: float
    """In [−90, 90): the world roll (J1 + J5) modulo the gripper's half-turn symmetry."""
    source: str
    """``own`` (the user's grasps of the object) or ``everyone`` (all users' grasps of it)."""
    grasps: int
    """How many past grasps the prediction comes from."""
    offset_xy_m: tuple[float, float] = (0.0, 0.0)
    """Where above the object the grasps ended: the mean tool offset from its centre, metres."""
    height_m: float | None = None
    """How high above the object's centre the move should end: the mean plus one standard
    deviation of the closes' heights, metres; None when no grasp's height is known."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "pitch_deg": round(self.pitch_deg, 3),
            "roll_deg": round(self.roll_deg, 3),
            "offset_xy_m": [round(v, 4) for v in self.offset_xy_m],
            "height_m": None if self.height_m is None else round(self.height_m, 4),
            "source": self.source,
            "grasps": self.grasps,
        }


def axial_mean_deg(angles: Sequence[float]) -> float:
    """The circular mean of angles with a 180° period, in [−90, 90).

    >>> round(axial_mean_deg([85.0, -95.0]), 6)
    85.0
    >>> round(axial_mean_deg([10.0, 30.0]), 6)
    20.0

    Raises:
        ValueError: no angles, or angles spread so evenly that they have no mean direction.
    """
    if not angles:
        raise ValueError("expected at least one angle, actually: none")
    s = sum(math.sin(math.radians(2.0 * a)) for a in angles)
    c = sum(math.cos(math.radians(2.0 * a)) for a in angles)
    if math.hypot(s, c) < 1e-9 * len(angles):
        raise ValueError(f"angles {list(angles)!r} have no mean direction")
    mean = math.degrees(math.atan2(s, c)) / 2.0
    return (mean + 90.0) % 180.0 - 90.0


def roll_turn_deg(current_deg: float, target_deg: float) -> float:
    """The shortest wrist turn from ``current_deg`` to any roll equivalent to ``target_deg``.

    >>> roll_turn_deg(0.0, 85.0), roll_turn_deg(80.0, -95.0), roll_turn_deg(10.0, -80.0)
    (85.0, 5.0, -90.0)
    """
    return (target_deg - current_deg + 90.0) % 180.0 - 90.0 or 0.0


def world_roll_deg(joints_deg: Sequence[float]) -> float:
    """The wrist's roll from the world's x axis: J1 + J5, degrees (CRS joints).

    It is what the approach keeps (pointing down, a turn of the base is rolled back by J5) and
    what lines the fingers up with an object that has not moved, wherever the arm is.

    >>> world_roll_deg((-30.0, 40.0, -70.0, -90.0, 100.0))
    70.0
    """
    return float(joints_deg[0]) + float(joints_deg[4])


def final_pose(
    commands: Sequence[dict[str, Any]], object_xyz: Sequence[float] | None = None
) -> tuple[float, float, tuple[float, float], float | None] | None:
    """(pitch, world roll, tool offset x/y from ``object_xyz``, tool height above it) of a
    grasped session's last close, else of its last command; None if none. Without
    ``object_xyz`` the offset is 0 and the height None."""
    closes = [c for c in commands if c.get("primitive") == "C" and c.get("pose_after")]
    chosen = closes[-1] if closes else (commands[-1] if commands else None)
    if chosen is None or not chosen.get("pose_after"):
        return None
    pose = chosen["pose_after"]
    offset, height = (0.0, 0.0), None
    if object_xyz is not None:
        tool = [float(v) for v in pose["tool_xyz"]]
        centre = [float(v) for v in object_xyz]
        offset = (tool[0] - centre[0], tool[1] - centre[1])
        height = tool[2] - centre[2]
    return float(pose["pitch_deg"]), world_roll_deg(pose["joints_deg"]), offset, height


def grasp_poses(sessions: Iterable[Any]) -> list[GraspPose]:
    """The final pose of every successful session (``assistant.sessions.Session`` objects)."""
    out = []
    for s in sessions:
        if not s.grasped:
            continue
        pose = final_pose(s.commands, s.start.get("object_xyz"))
        if pose is not None:
            out.append(GraspPose(s.user, s.object_name, *pose))
    return out


class OrientationPredictor:
    """Predicts a grasp's pitch and roll from the final poses of earlier grasps of the object.

    Args:
        min_own: the user's own grasps of the object needed to predict from them alone;
            with fewer, everyone's grasps of it are used.
    """

    def __init__(self, *, min_own: int = MIN_OWN_GRASPS):
        self.min_own = min_own

    def fit(self, poses: Iterable[GraspPose]) -> OrientationPredictor:
        """Remember the poses (the history); returns self."""
        self.poses_: tuple[GraspPose, ...] = tuple(poses)
        return self

    def predict(self, user: str, object_name: str) -> OrientationPrediction | None:
        """The orientation for ``user`` grasping ``object_name``; None when nobody grasped it.

        Raises:
            NotFittedError: before ``fit``.
        """
        from assistant.errors import NotFittedError

        if not hasattr(self, "poses_"):
            raise NotFittedError("OrientationPredictor is not fitted; call fit(poses) first")
        same = [p for p in self.poses_ if p.object_name == object_name]
        own = [p for p in same if p.user == user]
        chosen, source = (own, "own") if len(own) >= max(1, self.min_own) else (same, "everyone")
        if not chosen:
            return None
        try:
            roll = axial_mean_deg([p.roll_deg for p in chosen])
        except ValueError:
            _LOGGER.info("the past rolls of %s have no mean direction; none predicted", object_name)
            return None
        n = len(chosen)
        pitch = sum(p.pitch_deg for p in chosen) / n
        offset = tuple(round(sum(p.offset_xy_m[i] for p in chosen) / n, 4) + 0.0 for i in (0, 1))
        return OrientationPrediction(
            _rounded(pitch),
            _rounded(roll),
            source,
            n,
            offset,  # type: ignore[arg-type]
            close_height_m([p.height_m for p in chosen if p.height_m is not None]),
        )


def close_height_m(heights: Sequence[float]) -> float | None:
    """How high above the object's centre to end the move: the mean plus one (population)
    standard deviation of the earlier closes' heights, metres, to 0.1 mm; None without any.

    The spread is the margin: above where most earlier grasps closed, as conservative as they
    are scattered (one grasp gives its own height).

    >>> close_height_m([0.001, 0.003])
    0.003
    >>> close_height_m([]) is None
    True
    """
    if not heights:
        return None
    mean = sum(heights) / len(heights)
    spread = math.sqrt(sum((h - mean) ** 2 for h in heights) / len(heights))
    return round(mean + spread, 4) + 0.0


def _rounded(angle_deg: float) -> float:
    """``angle_deg`` to ``RESOLUTION_DEG``, without a negative zero."""
    return round(round(angle_deg / RESOLUTION_DEG) * RESOLUTION_DEG, 6) + 0.0
