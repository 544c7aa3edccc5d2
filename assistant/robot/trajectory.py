"""Plan a whole motion before anything moves: joint waypoints, their timing, or a refusal.

Every Cartesian move is a straight tool-space line cut into short steps; each step is solved with
the analytic IK and checked for joint limits, singularity and clearance (the gripper's corners,
``gripper_geometry``, above the table, clear of the robot's own base). If any waypoint fails, the
move is refused with the first failure's reason, and the arm is not touched. Pure maths: no
simulator here.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

from assistant.robot import kinematics as kin
from assistant.robot.gripper_geometry import gripper_points
from assistant.robot.types import Vec3

_LOGGER = logging.getLogger(__name__)

LINE_STEP_M = 0.004
"""Spacing of the waypoints along a straight tool line."""
ANGLE_STEP_DEG = 2.0
"""Spacing of the checks along a joint rotation."""
FINGERTIP_CLEARANCE_M = 0.001
"""The fingertips may come this close to the table (so thin objects can be pinched)."""
BODY_CLEARANCE_M = 0.008
"""Every other part of the arm stays this far above the table."""
BASE_KEEP_OUT_RADIUS_M = 0.11
"""No part of the gripper may come within this radius of the J1 axis ..."""
BASE_KEEP_OUT_HEIGHT_M = 0.29
"""... below this height (the pedestal and turret)."""
FOREARM_HALF_THICKNESS_M = 0.03
"""The forearm and wrist housing below their axis line."""
SMOOTHING_PEAK = 1.5
"""Peak/average speed of the smoothstep time scaling (3τ² − 2τ³)."""


@dataclass(frozen=True, slots=True)
class JointPath:
    """A checked motion: joint waypoints (CRS degrees) and the path time of each, seconds."""

    waypoints: tuple[tuple[float, ...], ...]
    times_s: tuple[float, ...]
    """Cumulative time at each waypoint at the speed limits (before smoothing)."""

    @property
    def duration_s(self) -> float:
        """Wall-clock duration of the smoothed motion (peak speed = the limits)."""
        return self.times_s[-1] * SMOOTHING_PEAK

    def at(self, t_s: float) -> tuple[float, ...]:
        """Joint targets at real time ``t_s`` along the smoothed motion."""
        total = self.duration_s
        if total <= 0.0 or t_s >= total:
            return self.waypoints[-1]
        tau = max(0.0, t_s / total)
        path_t = self.times_s[-1] * (3.0 * tau * tau - 2.0 * tau**3)
        times = self.times_s
        lo, hi = 0, len(times) - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if times[mid] <= path_t:
                lo = mid
            else:
                hi = mid
        span = times[hi] - times[lo]
        u = 0.0 if span <= 0.0 else (path_t - times[lo]) / span
        a, b = self.waypoints[lo], self.waypoints[hi]
        return tuple(x + (y - x) * u for x, y in zip(a, b, strict=True))


def joined(first: JointPath, second: JointPath) -> JointPath:
    """One motion through ``first`` then ``second`` (which starts where ``first`` ends).

    >>> a = JointPath(((0.0,), (1.0,)), (0.0, 1.0))
    >>> joined(a, JointPath(((1.0,), (3.0,)), (0.0, 2.0))).times_s
    (0.0, 1.0, 3.0)
    """
    end = first.times_s[-1]
    return JointPath(
        first.waypoints + second.waypoints[1:],
        first.times_s + tuple(end + t for t in second.times_s[1:]),
    )


@dataclass(frozen=True, slots=True)
class Refusal:
    """Why a motion cannot be made; nothing has moved."""

    reason: str
    detail: str = ""
    cause: str | None = None
    """What stops the motion, in terms a person knows (``CAUSES``), for the dialogue's words."""
    possible: float | None = None
    """How much of the motion could be made before ``cause``: metres along a line, degrees of a
    joint turn (0 when none at all)."""

    def extra(self) -> dict[str, object]:
        """The fields ``ActionResult.extra`` carries to the dialogue."""
        return {"cause": self.cause, "possible": self.possible}


CAUSES: dict[str, str] = {
    "table": "the gripper would touch the table",
    "base": "the gripper would come too close to the robot's own base",
    "reach": "the arm would be stretched beyond its reach",
    "turn": "the base cannot turn further (J1)",
    "shoulder": "the arm cannot bend further that way (J2, J3)",
    "tilt": "the wrist cannot tilt further (J4)",
    "roll": "the wrist cannot roll further (J5)",
}
"""Cause codes of a refusal, with a gloss for logs (the user's words live in the dialogue)."""

_JOINT_CAUSES = ("turn", "shoulder", "shoulder", "tilt", "roll")


def cause_of(reason: str, detail: str, joints_deg: tuple[float, ...] | None = None) -> str | None:
    """The person-level cause of a refusal reason (the singular pose near the base axis is the
    base, a fully stretched arm is reach, a joint limit is which joint).

    >>> cause_of("singular", "wrist 40 mm from the base axis")
    'base'
    >>> cause_of("joint_limit", "", (0.0, 50.0, -110.0, -45.0, 0.0))
    'shoulder'
    """
    if reason == "table_collision":
        return "table"
    if reason == "self_collision":
        return "base"
    if reason == "out_of_reach":
        return "reach"
    if reason == "singular":
        return "reach" if "stretched" in detail else "base"
    if reason == "joint_limit":
        if "behind the base" in detail:
            return "base"
        if joints_deg is not None:
            for i, (value, (lo, hi)) in enumerate(
                zip(joints_deg, kin.JOINT_LIMITS_DEG, strict=True)
            ):
                if value < lo - kin.LIMIT_TOLERANCE_DEG or value > hi + kin.LIMIT_TOLERANCE_DEG:
                    return _JOINT_CAUSES[i]
    return None


def _table_heights(
    joints_deg: tuple[float, ...], tips: list[Vec3], others: list[Vec3]
) -> tuple[float, float]:
    """The lowest fingertip corner and the lowest other part of the arm above the table, metres
    (the first may go down to ``FINGERTIP_CLEARANCE_M``, the second to ``BODY_CLEARANCE_M``)."""
    pose = kin.forward(joints_deg)
    wrist = pose.wrist_xyz
    housing = [
        (wrist[0] + k * pose.side[0], wrist[1] + k * pose.side[1], wrist[2] + k * pose.side[2])
        for k in (-0.03, 0.03)
    ]
    low_body = min(p[2] for p in others + housing)
    return min(p[2] for p in tips), min(low_body, wrist[2] - FOREARM_HALF_THICKNESS_M)


def room_below(joints_deg: tuple[float, ...], opening_m: float) -> float:
    """How far the gripper can go straight down (orientation kept) before the table stops it."""
    low_tip, low_body = _table_heights(joints_deg, *gripper_points(joints_deg, opening_m))
    return min(low_tip - FINGERTIP_CLEARANCE_M, low_body - BODY_CLEARANCE_M)


def check_pose(joints_deg: tuple[float, ...], opening_m: float) -> Refusal | None:
    """None when the pose is clear of the table and of the robot's base, else the refusal."""
    tips, others = gripper_points(joints_deg, opening_m)
    low_tip, low_body = _table_heights(joints_deg, tips, others)
    if low_tip < FINGERTIP_CLEARANCE_M - 1e-9:
        return Refusal("table_collision", f"fingertips {low_tip * 1000:.1f} mm above the table")
    if low_body < BODY_CLEARANCE_M:
        return Refusal(
            "table_collision", f"the wrist or hand {low_body * 1000:.1f} mm above the table"
        )
    # The wrist housing itself may pass close in front of the turret (the singular zone is
    # reachable within the soft limits and refused as such); the hand and fingers may not.
    for p in tips + others:
        if p[2] < BASE_KEEP_OUT_HEIGHT_M and math.hypot(p[0], p[1]) < BASE_KEEP_OUT_RADIUS_M:
            return Refusal("self_collision", "the gripper would hit the robot's base")
    return None


def _timed(
    waypoints: list[tuple[float, ...]],
    tcp: list[Vec3],
    linear_speed_m_s: float,
    joint_speeds_deg_s: tuple[float, ...],
) -> JointPath:
    times = [0.0]
    for k in range(1, len(waypoints)):
        a, b = waypoints[k - 1], waypoints[k]
        dt = math.dist(tcp[k - 1], tcp[k]) / linear_speed_m_s
        for i in range(5):
            dt = max(dt, abs(b[i] - a[i]) / joint_speeds_deg_s[i])
        times.append(times[-1] + dt)
    return JointPath(tuple(waypoints), tuple(times))


def _solve(
    start_joints: tuple[float, ...],
    start_xyz: Vec3,
    delta_xyz: Vec3,
    u: float,
    end_pitch_deg: float,
) -> kin.IKSolution:
    """IK of the point a fraction ``u`` along the line, the pitch turned a fraction ``u`` of the
    way to ``end_pitch_deg``, the roll compensated so the jaw keeps its direction."""
    target = (
        start_xyz[0] + u * delta_xyz[0],
        start_xyz[1] + u * delta_xyz[1],
        start_xyz[2] + u * delta_xyz[2],
    )
    pitch = start_joints[3] + u * (end_pitch_deg - start_joints[3])
    compensation = max(0.0, -math.sin(math.radians(pitch)))
    j1 = math.degrees(math.atan2(target[1], target[0]))
    roll = start_joints[4] - kin.wrap_deg(j1 - start_joints[0]) * compensation
    return kin.inverse(target, pitch, roll)


def plan_line(
    start_joints: tuple[float, ...],
    delta_xyz: Vec3,
    opening_m: float,
    *,
    linear_speed_m_s: float,
    joint_speeds_deg_s: tuple[float, ...],
    end_pitch_deg: float | None = None,
) -> JointPath | Refusal:
    """A straight tool-space line from the current pose, jaw direction kept.

    The pitch (absolute J4) is held, or turned evenly along the line to ``end_pitch_deg`` (the
    autonomous approach ends pointing down). Turning the base (J1) would turn the jaw with it;
    when the gripper points down that is undone by J5 (ΔJ5 = −ΔJ1 · max(0, −sin pitch)), so a
    user who has lined the fingers up with an object keeps them lined up while translating.
    """
    start = kin.forward(start_joints)
    pitch_end = start_joints[3] if end_pitch_deg is None else float(end_pitch_deg)
    length = math.sqrt(sum(d * d for d in delta_xyz))
    n = max(
        1,
        math.ceil(length / LINE_STEP_M),
        math.ceil(abs(pitch_end - start_joints[3]) / ANGLE_STEP_DEG),
    )
    # The target itself first: one the arm cannot take at all is refused for that (beyond its
    # reach, behind its base); one inside the table is the table's doing, whatever joint the
    # solver trips on down there. Otherwise the first point on the way that fails is the cause
    # ("move back 25 cm" meets the robot's base, not a singular pose). Either way the points
    # that pass are how far the arm could go.
    end = _solve(start_joints, start.xyz, delta_xyz, 1.0, pitch_end)
    end_z = start.xyz[2] + delta_xyz[2]
    blame: tuple[str, str] | None = None
    if end_z < 0.0:
        blame = ("table_collision", f"the target is {-end_z * 1000:.0f} mm inside the table")
    elif not end.ok:
        blame = (end.reason or "invalid", f"{end.detail} (at the target)")
    waypoints: list[tuple[float, ...]] = [tuple(start_joints)]
    tcp: list[Vec3] = [start.xyz]
    for k in range(1, n + 1):
        u = k / n
        sol = _solve(start_joints, start.xyz, delta_xyz, u, pitch_end)
        target = tuple(start.xyz[i] + u * delta_xyz[i] for i in range(3))
        where = f"at {u * length * 1000:.0f} of {length * 1000:.0f} mm"
        if sol.ok:
            assert sol.joints_deg is not None
            refusal = check_pose(sol.joints_deg, opening_m)
            joints = sol.joints_deg
        else:
            refusal = Refusal(sol.reason or "invalid", sol.detail)
            joints = sol.joints_deg
        if refusal is not None:
            reason, detail = blame or (refusal.reason, f"{refusal.detail} ({where})")
            return Refusal(
                reason,
                detail,
                cause=cause_of(reason, detail, end.joints_deg if blame else joints),
                possible=round((k - 1) / n * length, 4),
            )
        waypoints.append(sol.joints_deg)  # type: ignore[arg-type]
        tcp.append(target)  # type: ignore[arg-type]
    return _timed(waypoints, tcp, linear_speed_m_s, joint_speeds_deg_s)


def plan_joint(
    start_joints: tuple[float, ...],
    joint_index: int,
    delta_deg: float,
    opening_m: float,
    *,
    linear_speed_m_s: float,
    joint_speeds_deg_s: tuple[float, ...],
) -> JointPath | Refusal:
    """Turn one joint by ``delta_deg`` (the wrist pitch or roll), the others held."""
    end = list(start_joints)
    end[joint_index] += delta_deg
    problem = kin.check_limits(tuple(end))
    if problem is not None:
        lo, hi = kin.JOINT_LIMITS_DEG[joint_index]
        edge = hi if delta_deg > 0 else lo
        room = max(0.0, (edge - start_joints[joint_index]) * (1.0 if delta_deg > 0 else -1.0))
        return Refusal(
            "joint_limit",
            problem,
            cause=_JOINT_CAUSES[joint_index],
            possible=round(min(room, abs(delta_deg)), 2),
        )
    steps = turn_steps(start_joints, joint_index, delta_deg)
    n = len(steps) - 1
    for k, qt in enumerate(steps[1:], start=1):
        refusal = check_pose(qt, opening_m)
        if refusal is not None:
            return Refusal(
                refusal.reason,
                f"{refusal.detail} (after {delta_deg * k / n:.0f}°)",
                cause=cause_of(refusal.reason, refusal.detail, qt),
                possible=round(abs(delta_deg) * (k - 1) / n, 2),
            )
    tcp = [kin.forward(qt).xyz for qt in steps]
    return _timed(steps, tcp, linear_speed_m_s, joint_speeds_deg_s)


def turn_steps(
    start_joints: tuple[float, ...], joint_index: int, delta_deg: float
) -> list[tuple[float, ...]]:
    """The poses a turn of one joint passes through, at most ``ANGLE_STEP_DEG`` apart, from the
    start to the end: where the planner checks the table, and the guidance the objects."""
    n = max(1, math.ceil(abs(delta_deg) / ANGLE_STEP_DEG))
    steps = []
    for k in range(n + 1):
        q = list(start_joints)
        q[joint_index] += delta_deg * k / n
        steps.append(tuple(q))
    return steps


def check_turn(
    joints_deg: tuple[float, ...], joint_index: int, delta_deg: float, opening_m: float
) -> Refusal | None:
    """None when the arm would turn one wrist joint by ``delta_deg`` from ``joints_deg``, else
    its refusal (``possible``: the degrees it would turn first): ``plan_joint`` asked
    beforehand, a slight overshoot of the joint's limit snapped to it as the arm does. A
    measured pose a hair past a limit (J4 at −90.001°) is taken at the limit: the arm plans
    from its commanded joints, which are within them."""
    joints_deg = tuple(
        min(max(v, lo), hi) for v, (lo, hi) in zip(joints_deg, kin.JOINT_LIMITS_DEG, strict=True)
    )
    delta = kin.snap_to_limit(joints_deg[joint_index], delta_deg, kin.JOINT_LIMITS_DEG[joint_index])
    path = plan_joint(
        joints_deg,
        joint_index,
        delta,
        opening_m,
        linear_speed_m_s=kin.MAX_LINEAR_SPEED_M_S,
        joint_speeds_deg_s=kin.JOINT_SPEED_DEG_S,
    )
    return path if isinstance(path, Refusal) else None


__all__ = [
    "ANGLE_STEP_DEG",
    "BASE_KEEP_OUT_HEIGHT_M",
    "BASE_KEEP_OUT_RADIUS_M",
    "BODY_CLEARANCE_M",
    "CAUSES",
    "FINGERTIP_CLEARANCE_M",
    "FOREARM_HALF_THICKNESS_M",
    "LINE_STEP_M",
    "SMOOTHING_PEAK",
    "JointPath",
    "Refusal",
    "cause_of",
    "check_pose",
    "check_turn",
    "gripper_points",
    "joined",
    "plan_joint",
    "plan_line",
    "room_below",
    "turn_steps",
]
