"""What a simulated user sees: the true scene (``View``) and its noisy human reading (``Percept``).

A person next to the arm does not read coordinates; they judge the gap between the gripper and
the object along each of their axes, worse in depth (x, away from them) than sideways or
vertically, and worse for large gaps than small ones; they judge whether the gripper points down
and whether its fingers straddle the object's narrow side. ``perceive`` turns the true ``View``
into such a judgement with the user's own seeded noise, so closed-loop control errs the way people
do: overshoots and corrections happen because the percept was off, not because they were scripted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from assistant.robot.types import Vec3
from assistant.study.users.habits import GroupParams

DEPTH_NOISE_FACTOR = 1.4
"""Depth (x, along the user's line of sight) is judged this much worse than y or z."""

PITCH_NOISE_FACTOR = 0.5
"""Whether the gripper points straight down is judged twice as well as its turn (vertical is
salient)."""

HEIGHT_NOISE_ABS_M = 0.0003
"""Noise floor of judging how high the fingertips are above the table top, metres."""

LIFT_SEEN_M = 0.008
"""An object that rose this much with the gripper is seen as lifted."""


@dataclass(frozen=True, slots=True)
class View:
    """The true scene after the last command, as the simulator reports it."""

    tool_xyz: Vec3
    """Tool centre point, metres, world frame (x away from the user, y left, z up)."""
    object_xyz: Vec3
    """The target object's geometric centre now, metres."""
    object_yaw_deg: float
    """The direction of the object's long axis seen from above, degrees from +x."""
    object_rest_z_m: float
    """The object's centre height when it lay at rest at the start, metres."""
    pitch_deg: float
    """Gripper pitch from horizontal; −90 points straight down."""
    roll_error_deg: float
    """Roll change that would align the fingers across the object's narrow side, wrapped to
    [−90, 90]; positive means "rotate left" (RL) reduces it."""
    opening_m: float
    """Distance between the finger pads, metres."""
    fingers_on_object: bool
    """Both finger pads touch the object (a person sees the object pinched between them)."""
    holding: bool
    """Both fingers touch the object and it rose with the gripper."""
    last_ok: bool = True
    """Whether the last command was executed (False: refused, nothing moved)."""
    last_reason: str | None = None
    """The refusal reason code of the last command, if refused."""
    own_tool_xyz: Vec3 | None = None
    """Where the last command itself left the tool, when the arm then moved on by itself (the
    learner's announced move); None when it did not. A person sees both motions apart."""

    @property
    def lifted(self) -> bool:
        """Whether the object is visibly off the table."""
        return self.object_xyz[2] - self.object_rest_z_m >= LIFT_SEEN_M

    @property
    def distance_m(self) -> float:
        """The true eq. 1 distance: tool to the object's geometric centre."""
        return math.dist(self.tool_xyz, self.object_xyz)


@dataclass(frozen=True, slots=True)
class Percept:
    """A user's noisy judgement of a ``View``."""

    gap_xyz: Vec3
    """The point the user means to hold minus the tool, per axis, as judged, metres."""
    distance_m: float
    """Judged distance between gripper and object (its middle), metres."""
    pitch_error_deg: float
    """Judged tilt still needed to point straight down (negative: tilt down)."""
    roll_error_deg: float
    """Judged wrist turn still needed (positive: rotate left)."""
    height_m: float
    """Judged height of the fingertips above the table, metres (a small gap to the table top is
    easy to see, so this is judged much better than the gap to the object)."""
    view: View
    """The truth behind it (for what a person sees unambiguously: opening, lifted, refusals)."""


def perceive(
    view: View, params: GroupParams, rng: np.random.Generator, *, hold_offset_m: float = 0.0
) -> Percept:
    """Judge the scene the way a member of a group would, with seeded noise.

    Args:
        view: the true scene.
        params: the user's group parameters (noise levels).
        hold_offset_m: where along the object's long axis the user means to hold it, from its
            geometric centre (people hold a spoon by the handle); the gaps are to that point.
        rng: the user's generator; draws exactly six normals, so sessions stay reproducible.

    Returns:
        The judged gaps, distance and angle errors.
    """
    yaw = math.radians(view.object_yaw_deg)
    hold = np.array((hold_offset_m * math.cos(yaw), hold_offset_m * math.sin(yaw), 0.0))
    true_gap = np.asarray(view.object_xyz) + hold - np.asarray(view.tool_xyz)
    sd = params.noise_abs_m + params.noise_rel * np.abs(true_gap)
    sd[0] *= DEPTH_NOISE_FACTOR
    gap = true_gap + rng.normal(0.0, 1.0, size=3) * sd
    angle_noise = rng.normal(0.0, params.noise_deg, size=2)
    tool_z = view.tool_xyz[2]
    height = tool_z + float(rng.normal(0.0, HEIGHT_NOISE_ABS_M + params.noise_rel * abs(tool_z)))
    pitch_error = (-90.0 - view.pitch_deg) + PITCH_NOISE_FACTOR * float(angle_noise[0])
    roll_error = view.roll_error_deg + float(angle_noise[1])
    return Percept(
        gap_xyz=(float(gap[0]), float(gap[1]), float(gap[2])),
        # How far the gripper is from the object is judged from the object as a whole (its
        # middle), which is also what eq. 1 measures.
        distance_m=float(np.linalg.norm(gap - hold)),
        pitch_error_deg=pitch_error,
        roll_error_deg=roll_error,
        height_m=height,
        view=view,
    )
