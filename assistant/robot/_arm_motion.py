"""The simulated arm's motions: follow a checked path at the real arm's speeds, halt, grip.

The top layer of ``PyBulletArm``'s behaviour (``pybullet_arm``), over its queries and checks
(``_arm_queries``) and its stepping (``_arm_sim``): a motion planned whole is executed with joint
position control while physics steps at a fixed 240 Hz, so contacts, grasps and blocked motions
are physical. ``stop()`` only sets a thread-safe flag that the stepping loop checks every physics
step.
"""

from __future__ import annotations

import logging
import math
import threading
import time

from assistant.robot import kinematics as kin
from assistant.robot import trajectory as traj
from assistant.robot._arm_queries import ArmQueries
from assistant.robot._arm_sim import SIM_DT_S
from assistant.robot.grasping import GripperConfig
from assistant.robot.types import ActionResult, RobotAction, RobotState, Vec3

_LOGGER = logging.getLogger(__name__)

BLOCKED_TOLERANCE_M = 0.004
"""The tool lagging its planned position by more than this means something is in the way."""
LAG_CHECK_EVERY_STEPS = 3
BLOCKED_CHECKS = 2
"""Lagging at this many consecutive checks (every ``LAG_CHECK_EVERY_STEPS``) is blocked."""
BLOCKED_FORCE_N = 3.0
"""A net push above this on an object or the table stops the motion (collision detection)."""
BLOCKED_RETREAT_STEPS = 3
"""On a blocked motion the arm backs off to where its plan was this many steps earlier."""
SETTLE_TOLERANCE_DEG = 0.02
SETTLE_MAX_S = 0.15
STATE_EVERY_STEPS = 12
"""How often the snapshot read by ``state()`` during a motion is refreshed."""


class ArmMotion(ArmQueries):
    """The arm's motions: ``execute`` an action (or refuse it), ``stop`` the one under way."""

    _stop: threading.Event
    _extra: dict[str, object]
    _finger_cmd: float
    _gripper: GripperConfig

    def stop(self) -> None:
        """Halt the current motion at the next physics step; thread-safe, never blocks."""
        self._stop.set()

    def move_to(self, xyz: Vec3) -> ActionResult:
        """Move the tool centre point in a straight line to ``xyz``, orientation kept."""
        return self.execute(RobotAction(kind="move_to", target_xyz=xyz))

    def execute(self, action: RobotAction) -> ActionResult:
        """Make the move, or refuse it with a reason and move nothing (see ``REASONS``)."""
        with self._sim():
            self._stop.clear()
            self._extra = {}
            before = self._read_state()
            t0 = self._sim_time
            self._pace_origin = (time.perf_counter(), t0)
            if action.kind in ("translate", "move_to"):
                outcome = self._translate(action, before)
            elif action.kind == "rotate":
                outcome = self._rotate(action)
            elif action.kind in ("open", "close"):
                outcome = self._grip(action.kind)
            else:
                outcome = ("invalid", f"unknown action kind {action.kind!r}")
            after = self._read_state()
            if action.kind == "close" and outcome[0] is None:
                self._extra = {"grasp": self._grasp_check(after)}
            self._snapshot = after
            reason, detail = outcome
            result = ActionResult(
                ok=reason is None,
                before=before,
                after=after,
                reason=reason,
                detail=detail,
                duration_s=self._sim_time - t0,
                extra=self._extra,
            )
            _LOGGER.debug("%s -> %s %s", action.kind, reason or "ok", detail)
            return result

    def _translate(self, action: RobotAction, before: RobotState) -> tuple[str | None, str]:
        return self._follow(self._plan_translation(action, before))

    def _rotate(self, action: RobotAction) -> tuple[str | None, str]:
        return self._follow(self._plan_rotation(action))

    def _follow(self, path: traj.JointPath | traj.Refusal) -> tuple[str | None, str]:
        if isinstance(path, traj.Refusal):
            self._extra = path.extra()
            return (path.reason, path.detail)
        total = path.duration_s
        n = max(1, math.ceil(total / SIM_DT_S))
        lagging = 0
        for k in range(1, n + 1):
            if self._stop.is_set():
                return self._halt("stopped", f"after {k * SIM_DT_S:.2f} of {total:.2f} s")
            q = path.at(k * SIM_DT_S)
            self._q_cmd = q
            self._bodies.command_arm(q)
            self._physics_step()
            push = self._bodies.push_force_n()
            if push > BLOCKED_FORCE_N:
                back = path.at(max(0, k - BLOCKED_RETREAT_STEPS) * SIM_DT_S)
                return self._halt("blocked", f"pushing with {push:.0f} N", hold=back)
            if k % LAG_CHECK_EVERY_STEPS:
                continue
            measured = self._bodies.arm_joints_deg()
            lag = math.dist(kin.forward(measured).xyz, kin.forward(q).xyz)
            lagging = lagging + 1 if lag > BLOCKED_TOLERANCE_M else 0
            if lagging >= BLOCKED_CHECKS:
                return self._halt("blocked", f"tool {lag * 1000:.0f} mm short of its path")
            if k % STATE_EVERY_STEPS == 0:
                self._snapshot = self._read_state()
        return self._settle()

    def _settle(self) -> tuple[str | None, str]:
        for _ in range(math.ceil(SETTLE_MAX_S / SIM_DT_S)):
            measured = self._bodies.arm_joints_deg()
            if (
                max(abs(a - b) for a, b in zip(measured, self._q_cmd, strict=True))
                < SETTLE_TOLERANCE_DEG
            ):
                return (None, "")
            if self._stop.is_set():
                return self._halt("stopped", "while settling")
            self._physics_step()
        measured = self._bodies.arm_joints_deg()
        lag = math.dist(kin.forward(measured).xyz, kin.forward(self._q_cmd).xyz)
        if lag > BLOCKED_TOLERANCE_M:
            return self._halt("blocked", f"tool {lag * 1000:.0f} mm short of its target")
        return (None, "")

    def _halt(
        self, reason: str, detail: str, hold: tuple[float, ...] | None = None
    ) -> tuple[str | None, str]:
        """Hold where the arm is now (not where it was going), or at ``hold`` just behind it."""
        self._q_cmd = self._bodies.arm_joints_deg() if hold is None else hold
        self._bodies.command_arm(self._q_cmd)
        for _ in range(BLOCKED_RETREAT_STEPS if hold is not None else 1):
            self._physics_step()
        return (reason, detail)

    def _grip(self, kind: str) -> tuple[str | None, str]:
        cfg = self._gripper
        self._finger_cmd = 0.0 if kind == "close" else kin.MAX_OPENING_M / 2.0
        self._bodies.command_fingers(self._finger_cmd)
        still = 0
        for k in range(math.ceil(cfg.max_time_s / SIM_DT_S)):
            if self._stop.is_set():
                self._finger_cmd = self._bodies.finger_positions()[0]
                self._bodies.command_fingers(self._finger_cmd)
                return ("stopped", f"gripper {kind} stopped")
            self._physics_step()
            speeds = self._bodies.finger_speeds()
            still = still + 1 if max(abs(v) for v in speeds) < cfg.still_speed_m_s else 0
            if k > cfg.min_steps and still >= cfg.still_steps:
                break
        return (None, "")
