"""The robot's stage boundary: its state, the actions it takes, their results, and the protocol.

Any arm driver that implements ``Robot`` can stand in for the simulated A255. Motions are values
(``RobotAction``); so are their outcomes (``ActionResult``): a refused move is ``ok=False`` with a
``reason`` code that ``assistant/dialogue/prompts.py`` turns into words, never an exception.

World frame (documented in ``sim/scene.toml``): origin on the table top under the robot's base,
x forward (away from the user, who stands behind the robot looking along +x), y to the user's left,
z up. Metres and degrees throughout.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol, runtime_checkable

Vec3 = tuple[float, float, float]

REASONS: dict[str, str] = {
    "out_of_reach": "the target is beyond the arm's reach",
    "joint_limit": "the move would take a joint past its limit",
    "singular": "the target is at or too near a singular pose",
    "table_collision": "the move would hit the table",
    "self_collision": "the move would hit the robot's own base",
    "object_collision": "the move would put the gripper on or into an object",
    "stopped": "the motion was stopped",
    "blocked": "the arm was blocked before reaching the target",
    "no_object": "there is no such object in the scene",
    "invalid": "the action is not valid",
}
"""Reason codes of a refused or interrupted action, with a plain-English gloss for logs."""

ActionKind = Literal["translate", "rotate", "move_to", "open", "close"]


@dataclass(frozen=True, slots=True)
class RobotState:
    """A snapshot of the arm."""

    joints_deg: tuple[float, ...]
    """The five arm joints J1..J5 in the CRS convention (J2..J4 absolute), degrees."""
    tool_xyz: Vec3
    """The tool centre point (midway between the fingertips), metres, world frame."""
    pitch_deg: float
    """Gripper pitch from horizontal; −90 points straight down (the J4 absolute angle)."""
    roll_deg: float
    """Wrist roll (J5), degrees."""
    opening_m: float
    """Distance between the finger pads, metres."""
    holding: str | None = None
    """The object both fingers touch and that rises with the gripper, if any."""
    gripping: str | None = None
    """The object both finger pads touch, lifted or not (a closed grasp before the lift)."""
    sim_time_s: float = 0.0
    """Simulated seconds since reset."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "joints_deg": [round(j, 4) for j in self.joints_deg],
            "tool_xyz": [round(v, 5) for v in self.tool_xyz],
            "pitch_deg": round(self.pitch_deg, 4),
            "roll_deg": round(self.roll_deg, 4),
            "opening_m": round(self.opening_m, 5),
            "holding": self.holding,
            "gripping": self.gripping,
            "sim_time_s": round(self.sim_time_s, 4),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RobotState:
        return cls(
            joints_deg=tuple(data["joints_deg"]),
            tool_xyz=tuple(data["tool_xyz"]),  # type: ignore[arg-type]
            pitch_deg=data["pitch_deg"],
            roll_deg=data["roll_deg"],
            opening_m=data["opening_m"],
            holding=data.get("holding"),
            gripping=data.get("gripping"),
            sim_time_s=data.get("sim_time_s", 0.0),
        )


@dataclass(frozen=True, slots=True)
class RobotAction:
    """One motion for the arm to make."""

    kind: ActionKind
    delta_xyz: Vec3 = (0.0, 0.0, 0.0)
    """For ``translate``: the tool displacement, metres, world frame."""
    joint: Literal["roll", "pitch"] | None = None
    """For ``rotate``: which wrist joint."""
    delta_deg: float = 0.0
    """For ``rotate``: the change of that joint, degrees (positive = roll left / tilt up)."""
    target_xyz: Vec3 | None = None
    """For ``move_to``: the tool target, metres, world frame (orientation kept)."""
    pitch_deg: float | None = None
    """For ``move_to``: the pitch to end with, turned evenly along the line; None keeps it."""
    via_xyz: Vec3 | None = None
    """For ``move_to``: a point the tool passes first, the pitch already turned there (the
    autonomous approach comes down onto a low target from above it); None: one straight line."""

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "kind": self.kind,
            "delta_xyz": [round(v, 5) for v in self.delta_xyz],
            "joint": self.joint,
            "delta_deg": round(self.delta_deg, 4),
            "target_xyz": None
            if self.target_xyz is None
            else [round(v, 5) for v in self.target_xyz],
        }
        if self.pitch_deg is not None:
            out["pitch_deg"] = round(self.pitch_deg, 4)
        if self.via_xyz is not None:
            out["via_xyz"] = [round(v, 5) for v in self.via_xyz]
        return out


@dataclass(frozen=True, slots=True)
class ActionResult:
    """What happened when an action was executed (or refused)."""

    ok: bool
    before: RobotState
    after: RobotState
    reason: str | None = None
    """None when ok; otherwise a key of ``REASONS``."""
    detail: str = ""
    """Specifics for the log: which joint, by how much, the reach distance..."""
    duration_s: float = 0.0
    """Simulated seconds the motion took (0 when refused: nothing moved)."""
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "reason": self.reason,
            "detail": self.detail,
            "duration_s": round(self.duration_s, 4),
            "before": self.before.to_dict(),
            "after": self.after.to_dict(),
        }


@dataclass(frozen=True, slots=True)
class GraspStatus:
    """Whether the gripper physically holds an object (both pads touch it and it has risen)."""

    object: str | None
    """The object judged: the target for ``grasp_status()``; for ``state().holding``, whichever
    object both pads touch (None if none)."""
    both_fingers: bool
    """Both finger pads are in contact with the object."""
    lifted_m: float
    """How far the object's centre is above its rest height, metres."""
    success: bool
    """``both_fingers`` and lifted at least 1 cm."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "object": self.object,
            "both_fingers": self.both_fingers,
            "lifted_m": round(self.lifted_m, 5),
            "success": self.success,
        }


@runtime_checkable
class Robot(Protocol):
    """What the dialogue needs from an arm: the simulated A255 or any real driver."""

    def reset(self, *, seed: int | None = None, object_name: str | None = None) -> RobotState:
        """Put the arm at home, the objects at their starting poses; ``object_name`` the target."""
        ...

    def state(self) -> RobotState:
        """The arm's current state."""
        ...

    def object_position(self, name: str | None = None) -> Vec3:
        """The geometric centre of an object (the target object when ``name`` is None)."""
        ...

    def execute(self, action: RobotAction) -> ActionResult:
        """Make the move, or refuse it with a reason and move nothing."""
        ...

    def check(self, action: RobotAction, *, after: Sequence[RobotAction] = ()) -> ActionResult:
        """Plan the move whole and say whether ``execute`` would make it; nothing moves.

        ``action`` is checked from where the arm is now or, given ``after``, from where those
        actions (made first, in order: the wrist's turn before an approach) would leave it; the
        refusal of any of them is the one returned. Neither ``action`` nor ``after`` is made.
        """
        ...

    def stop(self) -> None:
        """Halt any motion at once; safe to call from another thread."""
        ...

    def close(self) -> None:
        """Release the simulator or the hardware connection."""
        ...
