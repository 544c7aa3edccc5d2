"""The simulated CRS A255 in PyBullet, implementing the ``Robot`` protocol.

Why this shape: every motion is planned and checked whole (``trajectory``) before the simulator is
touched, so a refusal moves nothing; then it is executed with joint position control limited to
the real arm's speeds while physics steps at a fixed 240 Hz, so contacts, grasps and blocked
motions are physical. Each arm owns one ``BulletClient`` (no global PyBullet state), so several
can live in one process. ``stop()`` only sets a thread-safe flag that the stepping loop checks
every physics step.
"""

from __future__ import annotations

import contextlib
import logging
import math
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from assistant.errors import SimulationError
from assistant.robot import kinematics as kin
from assistant.robot import trajectory as traj
from assistant.robot.bullet import connect
from assistant.robot.grasping import (
    ArmBodies,
    GripperConfig,
    grasp_check,
    grasp_status_of,
    jaw_yaw_deg,
)
from assistant.robot.scene import Scene, load_scene
from assistant.robot.types import ActionResult, GraspStatus, RobotAction, RobotState, Vec3

_LOGGER = logging.getLogger(__name__)

SIM_DT_S = 1.0 / 240.0
SOLVER_ITERATIONS = 100
DEFAULT_LINEAR_SPEED_M_S = 0.15
"""Default tool speed: well under the A255's 0.508 m/s, for safety near a person."""
DEFAULT_JOINT_SPEED_SCALE = 0.5
"""Fraction of the A255's joint speed limits used by default."""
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
REST_SETTLE_S = 0.1
STATE_EVERY_STEPS = 12
"""How often the snapshot read by ``state()`` during a motion is refreshed."""


class PyBulletArm:
    """A CRS A255 with a parallel gripper on a table with the paper's five objects.

    Args:
        gui: open a PyBullet window (needs a display) instead of running headless.
        scene: a scene file (default ``sim/scene.toml``).
        seed: seed of the start-pose jitter (no effect while the jitter is zero).
        linear_speed_m_s: tool speed of Cartesian moves (≤ 0.508 m/s, the A255's limit).
        joint_speed_scale: fraction (0, 1] of the A255's joint speed limits.
        start_jitter_m: uniform ± noise on each object's start x and y at reset.
        start_jitter_deg: uniform ± noise on each object's start yaw at reset.
        gripper: finger force, speed and friction.
        realtime: pace the physics to the wall clock (always on with ``gui``), so that a person
            sees moves take their real time and can say "stop" during one.
    """

    def __init__(
        self,
        *,
        gui: bool = False,
        scene: Path | None = None,
        seed: int | None = None,
        linear_speed_m_s: float = DEFAULT_LINEAR_SPEED_M_S,
        joint_speed_scale: float = DEFAULT_JOINT_SPEED_SCALE,
        start_jitter_m: float = 0.0,
        start_jitter_deg: float = 0.0,
        gripper: GripperConfig | None = None,
        realtime: bool = False,
    ) -> None:
        if not 0.0 < linear_speed_m_s <= kin.MAX_LINEAR_SPEED_M_S:
            raise ValueError(
                f"expected 0 < linear_speed_m_s <= 0.508, actually: {linear_speed_m_s!r}"
            )
        if not 0.0 < joint_speed_scale <= 1.0:
            raise ValueError(
                f"expected 0 < joint_speed_scale <= 1, actually: {joint_speed_scale!r}"
            )
        self._scene: Scene = load_scene(scene)
        self._gui = gui
        self._paced = gui or realtime
        self._pace_origin = (0.0, 0.0)
        self._linear_speed = linear_speed_m_s
        self._joint_speeds = tuple(v * joint_speed_scale for v in kin.JOINT_SPEED_DEG_S)
        self._jitter_m = start_jitter_m
        self._jitter_deg = start_jitter_deg
        self._gripper = gripper or GripperConfig()
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._p = connect(gui)
        import pybullet

        self._bullet_error: type[Exception] = pybullet.error
        self._closed = False
        self._extra: dict[str, object] = {}
        """What the last ``execute`` adds to its result (a refusal's cause and room)."""
        self._target = self._scene.objects[0].name
        home = kin.inverse(
            self._scene.home_tool_xyz, self._scene.home_pitch_deg, self._scene.home_roll_deg
        )
        if not home.ok or home.joints_deg is None:
            raise SimulationError(
                f"the scene's home pose is not reachable: {home.reason} {home.detail}"
            )
        self._home = home.joints_deg
        self._seed = seed
        self._bodies: ArmBodies
        self._snapshot: RobotState
        self.reset(seed=seed)

    # -- lifecycle ---------------------------------------------------------------------------

    def __enter__(self) -> PyBulletArm:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Disconnect the simulator; safe to call twice."""
        with self._lock:
            if not self._closed:
                self._closed = True
                try:
                    self._p.disconnect()
                except Exception:  # the server may already be gone; nothing left to release
                    _LOGGER.debug("disconnect failed", exc_info=True)

    def reset(self, *, seed: int | None = None, object_name: str | None = None) -> RobotState:
        """Rebuild the world: arm at home, gripper open, objects at their start poses.

        The whole simulation is reloaded (not restored), so the same seed and the same actions
        give bit-identical states. ``object_name`` sets the target object (kept otherwise).

        Raises:
            ValueError: ``object_name`` is not in the scene (the message lists the names).
        """
        if object_name is not None:
            self._scene.object(object_name)
            self._target = object_name
        if seed is not None:
            self._seed = seed
        rng = np.random.default_rng(self._seed)
        with self._sim():
            p = self._p
            p.resetSimulation()
            p.setGravity(0.0, 0.0, -9.81)
            p.setTimeStep(SIM_DT_S)
            p.setPhysicsEngineParameter(numSolverIterations=SOLVER_ITERATIONS, numSubSteps=0)
            if self._gui:
                p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 0)
            starts = []
            for obj in self._scene.objects:
                dx, dy = rng.uniform(-1.0, 1.0, 2) * self._jitter_m
                dyaw = rng.uniform(-1.0, 1.0) * self._jitter_deg
                starts.append(((obj.xyz[0] + dx, obj.xyz[1] + dy, obj.xyz[2]), obj.yaw_deg + dyaw))
            self._bodies = ArmBodies.load(p, self._scene, starts, self._gripper)
            self._q_cmd = tuple(self._home)
            self._finger_cmd = kin.MAX_OPENING_M / 2.0
            self._bodies.set_arm(self._q_cmd, self._finger_cmd)
            self._sim_time = 0.0
            self._hold(REST_SETTLE_S)
            self._bodies.record_rest()
            self._sim_time = 0.0
            if self._gui:
                # The user's view: from behind the robot, looking along +x and down at the table.
                p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0)
                p.resetDebugVisualizerCamera(1.0, -90.0, -35.0, (0.3, 0.0, 0.05))
                p.configureDebugVisualizer(p.COV_ENABLE_RENDERING, 1)
            self._snapshot = self._read_state()
            _LOGGER.info("arm reset; target %s, seed %s", self._target, self._seed)
            return self._snapshot

    # -- queries -----------------------------------------------------------------------------

    def state(self) -> RobotState:
        """The arm now; during a motion in another thread, the latest snapshot (≤ 50 ms old)."""
        if self._lock.acquire(blocking=False):
            try:
                with self._sim():
                    self._snapshot = self._read_state()
            finally:
                self._lock.release()
        return self._snapshot

    def object_names(self) -> tuple[str, ...]:
        """The scene's objects, in the order of ``sim/scene.toml``."""
        return self._scene.names()

    @property
    def target_object(self) -> str:
        """The object the session is about (set by ``reset``)."""
        return self._target

    def object_position(self, name: str | None = None) -> Vec3:
        """The geometric centre of an object now (the target object when ``name`` is None)."""
        with self._sim():
            return self._bodies.object_pose(name or self._target)[0]

    def object_yaw_deg(self, name: str | None = None) -> float:
        """The yaw of an object's long axis now, degrees in [−180, 180)."""
        with self._sim():
            return self._bodies.object_pose(name or self._target)[1]

    def jaw_yaw_deg(self) -> float:
        """The direction of the line between the finger pads seen from above, degrees [−90, 90)."""
        return jaw_yaw_deg(self.state().joints_deg)

    def grasp_yaw_error_deg(self, name: str | None = None) -> float:
        """How far to roll so the jaw crosses the object's long axis, degrees in [−90, 90).

        Positive means "rotate left" (RL) when the gripper points down.
        """
        want = self.object_yaw_deg(name) + 90.0
        return (want - self.jaw_yaw_deg() + 90.0) % 180.0 - 90.0

    def grasp_status(self) -> GraspStatus:
        """Physical grasp check: both finger pads touch the object and it rose ≥ 1 cm."""
        with self._sim():
            return grasp_status_of(self._bodies, self._target)

    # -- motion ------------------------------------------------------------------------------

    def stop(self) -> None:
        """Halt the current motion at the next physics step; thread-safe, never blocks."""
        self._stop.set()

    def move_to(self, xyz: Vec3) -> ActionResult:
        """Move the tool centre point in a straight line to ``xyz``, orientation kept."""
        return self.execute(RobotAction(kind="move_to", target_xyz=xyz))

    def step(self, n: int = 1) -> RobotState:
        """Advance the physics ``n`` steps holding the current targets."""
        with self._sim():
            for _ in range(n):
                self._physics_step()
            return self._read_state()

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

    def check(self, action: RobotAction, *, after: Sequence[RobotAction] = ()) -> ActionResult:
        """Plan ``action`` whole, as ``execute`` would, and say whether it could be made.

        Nothing moves: ``ok`` with ``after`` equal to ``before``, or the refusal ``execute``
        would give. The dialogue asks this before it announces an autonomous move and before it
        shows a prediction, so neither offers what the arm would refuse. ``after``: actions made
        first (the wrist's turn before the approach), from whose end ``action`` is planned: a
        turn moves the fingers, so an approach checked from before it is not the one made.
        """
        with self._sim():
            before = self._read_state()
            with self._planning_from(self._q_cmd):
                path: traj.JointPath | traj.Refusal | None = None
                for first in after:
                    path = self._plan(first, before)
                    if isinstance(path, traj.Refusal):
                        break
                    if path is not None:
                        self._q_cmd = path.waypoints[-1]
                else:
                    path = self._plan(action, before)
            refusal = path if isinstance(path, traj.Refusal) else None
            return ActionResult(
                ok=refusal is None,
                before=before,
                after=before,
                reason=None if refusal is None else refusal.reason,
                detail="" if refusal is None else refusal.detail,
                extra={} if refusal is None else refusal.extra(),
            )

    @contextlib.contextmanager
    def _planning_from(self, joints_deg: tuple[float, ...]) -> Iterator[None]:
        """Plan from ``joints_deg`` (where an earlier part of the motion ends) instead of the
        commanded joints, which are back as they were afterwards: planning moves nothing."""
        start = self._q_cmd
        self._q_cmd = joints_deg
        try:
            yield
        finally:
            self._q_cmd = start

    def _plan(
        self, action: RobotAction, before: RobotState
    ) -> traj.JointPath | traj.Refusal | None:
        """``action``'s checked path from the commanded joints (None: a gripper action)."""
        if action.kind in ("translate", "move_to"):
            path = self._plan_translation(action, before)
        elif action.kind == "rotate":
            path = self._plan_rotation(action)
        elif action.kind in ("open", "close"):
            return None
        else:
            return traj.Refusal("invalid", f"unknown action kind {action.kind!r}")
        if action.kind == "move_to" and isinstance(path, traj.JointPath):
            path = self._clear_of_objects(path, before.opening_m)
        return path

    def _clear_of_objects(
        self, path: traj.JointPath, opening_m: float
    ) -> traj.JointPath | traj.Refusal:
        """``path``, or ``object_collision`` if the gripper would touch an object on it.

        Asked of a ``move_to`` (the autonomous approach) only: the arm moves on its own, so it
        must not end inside an object or land a finger on one on the way. At every waypoint the
        fingers and the palm (``trajectory.gripper_boxes``) must stay ``FINGERTIP_CLEARANCE_M``
        (the margin the fingertips keep from the table) from every object's collision shapes;
        open fingers may end around an object, as a grasp does. A person's own commands may
        touch the object: that is how they grasp it.
        """
        for q in path.waypoints:
            boxes = traj.gripper_boxes(q, opening_m)
            hit = self._bodies.object_near(boxes, traj.FINGERTIP_CLEARANCE_M)
            if hit is not None:
                return traj.Refusal("object_collision", f"the gripper would touch the {hit}")
        return path

    def _plan_translation(
        self, action: RobotAction, before: RobotState
    ) -> traj.JointPath | traj.Refusal:
        if action.kind == "move_to" and action.via_xyz is not None:
            if math.dist(before.tool_xyz, action.via_xyz) < 1e-4:  # already there: one line
                return self._plan_translation(replace(action, via_xyz=None), before)
            # Two lines, checked as one motion: to the point above, then down onto the target.
            # The line straight above the target keeps the pitch: the fingers go down (or, undone,
            # up) around the object without swinging; the other line turns it.
            rising = math.dist(before.tool_xyz[:2], action.via_xyz[:2]) < 1e-3
            to_via = replace(action, target_xyz=action.via_xyz, via_xyz=None,
                             pitch_deg=None if rising else action.pitch_deg)  # fmt: skip
            first = self._plan_translation(to_via, before)
            if isinstance(first, traj.Refusal):
                return first
            with self._planning_from(first.waypoints[-1]):
                at_via = replace(before, tool_xyz=action.via_xyz)
                second = self._plan_translation(replace(action, via_xyz=None), at_via)
            return second if isinstance(second, traj.Refusal) else traj.joined(first, second)
        if action.kind == "move_to":
            if action.target_xyz is None:
                return traj.Refusal("invalid", "move_to without a target")
            delta = tuple(t - c for t, c in zip(action.target_xyz, before.tool_xyz, strict=True))
        else:
            delta = tuple(action.delta_xyz)
        if not all(math.isfinite(d) for d in delta):
            return traj.Refusal("invalid", f"non-finite displacement {delta!r}")
        turn = 0.0 if action.pitch_deg is None else abs(action.pitch_deg - before.pitch_deg)
        if math.sqrt(sum(d * d for d in delta)) < 1e-5 and turn < 1e-3:
            return traj.Refusal("invalid", "zero displacement")
        return traj.plan_line(
            self._q_cmd,
            delta,  # type: ignore[arg-type]
            before.opening_m,
            linear_speed_m_s=self._linear_speed,
            joint_speeds_deg_s=self._joint_speeds,
            end_pitch_deg=action.pitch_deg if action.kind == "move_to" else None,
        )

    def _plan_rotation(self, action: RobotAction) -> traj.JointPath | traj.Refusal:
        if action.joint not in ("roll", "pitch"):
            return traj.Refusal(
                "invalid", f"rotate needs joint 'roll' or 'pitch', actually: {action.joint!r}"
            )
        if not math.isfinite(action.delta_deg) or abs(action.delta_deg) < 1e-6:
            return traj.Refusal("invalid", f"rotation of {action.delta_deg!r}°")
        index = 3 if action.joint == "pitch" else 4
        delta = kin.snap_to_limit(self._q_cmd[index], action.delta_deg, kin.JOINT_LIMITS_DEG[index])
        return traj.plan_joint(
            self._q_cmd,
            index,
            delta,
            self._bodies.opening_m(),
            linear_speed_m_s=self._linear_speed,
            joint_speeds_deg_s=self._joint_speeds,
        )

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

    def _grasp_check(self, after: RobotState) -> dict[str, object]:
        """Whether the closed fingers hold the target, and if not why (``grasp_check``)."""
        tips, _ = traj.gripper_points(after.joints_deg, after.opening_m)
        tips_z = min(p[2] for p in tips)
        yaw = self._bodies.object_pose(self._target)[1]
        yaw_error = (yaw + 90.0 - jaw_yaw_deg(after.joints_deg) + 90.0) % 180.0 - 90.0
        # The object's top under the jaws: the slab of their footprint at the tips, and how far
        # below it the object is (a close over a spoon's handle is judged by the handle).
        slab = traj.jaw_footprint(after.joints_deg, tips_z)
        within = tips_z + 0.01
        gap = self._bodies.gap_to(self._target, slab, within_m=within)
        return grasp_check(
            gripping=after.gripping == self._target,
            tips_z=tips_z,
            bounds=self._bodies.object_bounds(self._target),
            tool_xyz=after.tool_xyz,
            yaw_error_deg=yaw_error,
            top_z=None if gap >= within else tips_z - traj.FOOTPRINT_THICKNESS_M - gap,
        )

    # -- internals ---------------------------------------------------------------------------

    def _hold(self, seconds: float) -> None:
        for _ in range(math.ceil(seconds / SIM_DT_S)):
            self._physics_step()

    def _physics_step(self) -> None:
        self._bodies.step()
        self._sim_time += SIM_DT_S
        if self._paced:
            wall0, sim0 = self._pace_origin
            ahead = (self._sim_time - sim0) - (time.perf_counter() - wall0)
            if ahead > 0.002:
                time.sleep(ahead)

    def _read_state(self) -> RobotState:
        joints = self._bodies.arm_joints_deg()
        pose = kin.forward(joints)
        status = grasp_status_of(self._bodies, None)
        return RobotState(
            joints_deg=joints,
            tool_xyz=pose.xyz,
            pitch_deg=joints[3],
            roll_deg=joints[4],
            opening_m=self._bodies.opening_m(),
            holding=status.object if status.success else None,
            gripping=status.object if status.both_fingers else None,
            sim_time_s=self._sim_time,
        )

    @contextlib.contextmanager
    def _sim(self) -> Iterator[None]:
        """Hold the simulator: one caller at a time, open, and its failures as ours."""
        with self._lock:
            if self._closed:
                raise SimulationError("the simulated arm has been closed; create a new PyBulletArm")
            try:
                yield
            except self._bullet_error as e:
                raise SimulationError(f"the physics simulator failed: {e}") from e
