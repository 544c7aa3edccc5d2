"""Forward and analytic inverse kinematics of the CRS A255 with our parallel gripper.

Why analytic: a 5-DOF arm has a closed-form solution, so a refusal ("out of reach", "joint
limit", "singular") is exact and costs microseconds, and there is no iterative drift as with
PyBullet's damped-least-squares IK. Everything here is pure numpy-free maths on floats.

Conventions (sim/README.md has the drawings in words):

* World frame: x forward (away from the user), y to the user's left, z up; the table top is z = 0
  and the J1 axis is the world z axis.
* CRS joint angles (what ``RobotState.joints_deg`` holds), degrees: J1 base yaw (0 = facing +x,
  positive to the left); J2 upper-arm elevation above horizontal (90 = vertical); J3 forearm
  elevation above horizontal, *absolute*; J4 tool pitch above horizontal, *absolute* (−90 = pointing
  straight down); J5 wrist roll (positive = counter-clockwise seen from above when pointing down).
* URDF joint angles (``sim/a255.urdf``, all zero = arm straight up), radians in the simulator:
  q1 = J1, q2 = 90 − J2, q3 = J2 − J3, q4 = J3 − J4, q5 = J5 (the URDF's J5 axis is −z of the hand
  so that the sign matches the CRS roll). ``crs_to_urdf``/``urdf_to_crs`` convert.
* The tool centre point (TCP) is midway between the fingertips, ``TOOL_LENGTH_M`` from the
  wrist-pitch axis along the tool axis.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

_LOGGER = logging.getLogger(__name__)

SHOULDER_HEIGHT_M = 0.254
"""Height of the J2 axis above the table top (the base stands on the table)."""
UPPER_ARM_M = 0.254
FOREARM_M = 0.254
WRIST_TO_FLANGE_M = 0.051
"""From the J4 (wrist-pitch) axis to the tool flange."""
PALM_LENGTH_M = 0.030
FINGER_LENGTH_M = 0.060
TOOL_LENGTH_M = WRIST_TO_FLANGE_M + PALM_LENGTH_M + FINGER_LENGTH_M
"""From the J4 axis to the TCP (midway between the fingertips): 0.141 m."""
FINGER_THICKNESS_M = 0.006
"""Finger thickness across the jaw (the closing direction)."""
FINGER_WIDTH_M = 0.018
"""Finger width along the hand's x axis (the pads' contact length)."""
MAX_OPENING_M = 0.060
"""Widest gap between the finger pads."""

JOINT_LIMITS_DEG: tuple[tuple[float, float], ...] = (
    (-155.0, 155.0),
    (20.0, 90.0),
    (-105.0, 0.0),
    (-90.0, 90.0),
    (-160.0, 160.0),
)
"""Soft limits used at Guelph, CRS convention (J3, J4 absolute), DESIGN.md."""
JOINT_SPEED_DEG_S: tuple[float, ...] = (210.0, 210.0, 210.0, 675.0, 1350.0)
"""The A255's maximum joint speeds."""
MAX_LINEAR_SPEED_M_S = 0.508

WRIST_AXIS_MIN_M = 0.06
"""A wrist point closer than this to the J1 axis is singular: base yaw is undefined on the axis,
and within 6 cm a 1 cm sideways move already swings J1 by more than 9°."""
STRETCH_MIN_DEG = 2.0
"""An elbow within this of fully stretched is singular."""
LIMIT_TOLERANCE_DEG = 1e-6
"""Rounding slack on the soft limits, so that exactly −90° pitch is allowed."""

Vec3 = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class IKSolution:
    """The result of an inverse-kinematics query: joints when ``ok``, else a reason code."""

    ok: bool
    joints_deg: tuple[float, ...] | None = None
    """J1..J5, CRS convention, degrees (set when ok, and for ``joint_limit`` the violating set)."""
    reason: str | None = None
    """None, ``out_of_reach``, ``singular`` or ``joint_limit`` (keys of ``robot.types.REASONS``)."""
    detail: str = ""
    """Specifics for the log: which joint, the distance to reach..."""


@dataclass(frozen=True, slots=True)
class ToolPose:
    """Where the tool is: the TCP and the hand's orientation."""

    xyz: Vec3
    """TCP, metres, world frame."""
    pitch_deg: float
    roll_deg: float
    wrist_xyz: Vec3
    """The J4 axis point, metres."""
    elbow_xyz: Vec3
    axis: Vec3
    """Unit tool axis (from the wrist towards the fingertips)."""
    jaw: Vec3
    """Unit closing axis (from the right finger to the left finger)."""
    side: Vec3
    """Unit third axis of the hand (axis × jaw ... completes the frame)."""


def crs_to_urdf(joints_deg: tuple[float, ...] | list[float]) -> tuple[float, ...]:
    """CRS angles (degrees) to the URDF's relative joint angles (radians).

    >>> [round(math.degrees(q), 6) for q in crs_to_urdf((10.0, 90.0, 0.0, -90.0, 5.0))]
    [10.0, 0.0, 90.0, 90.0, 5.0]
    """
    j1, j2, j3, j4, j5 = joints_deg
    return tuple(math.radians(v) for v in (j1, 90.0 - j2, j2 - j3, j3 - j4, j5))


def urdf_to_crs(q_rad: tuple[float, ...] | list[float]) -> tuple[float, ...]:
    """The URDF's relative joint angles (radians) to CRS angles (degrees)."""
    q1, q2, q3, q4, q5 = (math.degrees(v) for v in q_rad)
    j2 = 90.0 - q2
    j3 = j2 - q3
    j4 = j3 - q4
    return (q1, j2, j3, j4, q5)


def check_limits(joints_deg: tuple[float, ...]) -> str | None:
    """None when every joint is within its soft limit, else a description of the first one out."""
    for i, (value, (lo, hi)) in enumerate(zip(joints_deg, JOINT_LIMITS_DEG, strict=True)):
        if value < lo - LIMIT_TOLERANCE_DEG or value > hi + LIMIT_TOLERANCE_DEG:
            return f"J{i + 1}={value:.1f}° outside [{lo:g}, {hi:g}]°"
    return None


def forward(joints_deg: tuple[float, ...]) -> ToolPose:
    """Forward kinematics: CRS joints (degrees) to the tool pose.

    >>> p = forward((0.0, 90.0, 0.0, -90.0, 0.0))
    >>> tuple(round(v, 3) for v in p.xyz)
    (0.254, 0.0, 0.367)
    """
    j1, j2, j3, j4, j5 = (math.radians(v) for v in joints_deg)
    c1, s1 = math.cos(j1), math.sin(j1)
    er = UPPER_ARM_M * math.cos(j2)
    ez = SHOULDER_HEIGHT_M + UPPER_ARM_M * math.sin(j2)
    wr = er + FOREARM_M * math.cos(j3)
    wz = ez + FOREARM_M * math.sin(j3)
    ar, az = math.cos(j4), math.sin(j4)
    tr = wr + TOOL_LENGTH_M * ar
    tz = wz + TOOL_LENGTH_M * az
    axis = (ar * c1, ar * s1, az)
    # At J5 = 0 the jaw is the arm plane's lateral axis (+y of the turret).
    lateral = (-s1, c1, 0.0)
    # The hand's "up" in the arm plane, perpendicular to the tool axis.
    up = (-az * c1, -az * s1, ar)
    # Positive J5 turns counter-clockwise seen from above when pointing down: about −axis.
    c5, s5 = math.cos(j5), math.sin(j5)
    jaw = tuple(c5 * lateral[i] - s5 * up[i] for i in range(3))
    side = (
        axis[1] * jaw[2] - axis[2] * jaw[1],
        axis[2] * jaw[0] - axis[0] * jaw[2],
        axis[0] * jaw[1] - axis[1] * jaw[0],
    )
    return ToolPose(
        xyz=(tr * c1, tr * s1, tz),
        pitch_deg=joints_deg[3],
        roll_deg=joints_deg[4],
        wrist_xyz=(wr * c1, wr * s1, wz),
        elbow_xyz=(er * c1, er * s1, ez),
        axis=axis,
        jaw=jaw,  # type: ignore[arg-type]
        side=side,
    )


def inverse(xyz: Vec3, pitch_deg: float, roll_deg: float) -> IKSolution:
    """Analytic IK: a TCP position with an absolute pitch and a roll, to CRS joints.

    J1 turns the arm plane toward the target, the wrist point follows from the pitch, a planar
    two-link solve on the elbow-up branch gives J2/J3, J4 is the pitch and J5 the roll. Never
    raises: an impossible target is an ``IKSolution`` with ``ok=False`` and a reason.

    >>> s = inverse((0.3, 0.0, 0.1), -90.0, 0.0)
    >>> s.ok, [round(v, 2) for v in s.joints_deg]
    (True, [0.0, 51.28, -56.25, -90.0, 0.0])
    >>> inverse((0.9, 0.0, 0.2), -30.0, 0.0).reason
    'out_of_reach'
    """
    x, y, z = xyz
    p = math.radians(pitch_deg)
    r_tool = math.hypot(x, y)
    # Wrist point in the arm plane, assuming the plane faces the target (r >= 0).
    wr = r_tool - TOOL_LENGTH_M * math.cos(p)
    wz = z - TOOL_LENGTH_M * math.sin(p)
    if abs(wr) < WRIST_AXIS_MIN_M:
        return IKSolution(
            False, reason="singular", detail=f"wrist {abs(wr) * 1000:.0f} mm from the base axis"
        )
    j1 = 0.0 if r_tool < 1e-9 else math.atan2(y, x)
    if wr < 0:
        # The wrist would be behind the base axis: reachable only by bending over backwards.
        return IKSolution(False, reason="joint_limit", detail="wrist behind the base axis")
    dr = wr
    dz = wz - SHOULDER_HEIGHT_M
    reach = math.hypot(dr, dz)
    max_reach = UPPER_ARM_M + FOREARM_M
    if reach > max_reach:
        return IKSolution(
            False,
            reason="out_of_reach",
            detail=f"wrist {reach * 1000:.0f} mm from the shoulder, "
            f"reach {max_reach * 1000:.0f} mm",
        )
    cos_beta = (UPPER_ARM_M**2 + reach**2 - FOREARM_M**2) / (2 * UPPER_ARM_M * reach)
    beta = math.acos(max(-1.0, min(1.0, cos_beta)))
    phi = math.atan2(dz, dr)
    j2 = phi + beta
    er = UPPER_ARM_M * math.cos(j2)
    ez = UPPER_ARM_M * math.sin(j2)
    j3 = math.atan2(dz - ez, dr - er)
    bend_deg = math.degrees(j2 - j3)
    joints = (
        math.degrees(j1),
        math.degrees(j2),
        math.degrees(j3),
        float(pitch_deg),
        float(roll_deg),
    )
    if abs(bend_deg) < STRETCH_MIN_DEG:
        return IKSolution(False, joints, "singular", detail="arm fully stretched")
    problem = check_limits(joints)
    if problem is not None:
        return IKSolution(False, joints, "joint_limit", detail=problem)
    return IKSolution(True, joints)


def wrap_deg(angle: float) -> float:
    """An angle in degrees wrapped to [−180, 180).

    >>> wrap_deg(190.0), wrap_deg(-180.0)
    (-170.0, -180.0)
    """
    return (angle + 180.0) % 360.0 - 180.0


LIMIT_SNAP_DEG = 5.0
"""A wrist rotation that would pass its soft limit by at most this stops at the limit instead of
being refused: after a blocked move or drift the wrist may sit at −85.4° or −90.001°, and "tilt
down a little" (9°) must still reach the vertical rather than never getting there."""


def snap_to_limit(current: float, delta: float, limits: tuple[float, float]) -> float:
    """The rotation to make: ``delta``, or up to the limit when it overshoots it only slightly.

    >>> snap_to_limit(-85.4, -9.0, (-90.0, 90.0))
    -4.6
    >>> snap_to_limit(-80.0, -27.0, (-90.0, 90.0))  # far past: left to the refusal
    -27.0
    >>> snap_to_limit(-90.001, -9.0, (-90.0, 90.0))  # at the limit already: nothing to snap to
    -9.0
    """
    lo, hi = limits
    target = current + delta
    if lo - LIMIT_SNAP_DEG <= target < lo and current > lo + 0.01:
        return round(lo - current, 6)
    if hi < target <= hi + LIMIT_SNAP_DEG and current < hi - 0.01:
        return round(hi - current, 6)
    return delta
