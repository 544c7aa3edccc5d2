"""The simulated CRS A255 in PyBullet, implementing the ``Robot`` protocol.

Why this shape: every motion is planned and checked whole (``trajectory``) before the simulator is
touched, so a refusal moves nothing; then it is executed with joint position control limited to
the real arm's speeds while physics steps at a fixed 240 Hz, so contacts, grasps and blocked
motions are physical. Each arm owns one ``BulletClient`` (no global PyBullet state), so several
can live in one process. ``stop()`` only sets a thread-safe flag that the stepping loop checks
every physics step.

The class is built in layers, each in a module of its own: stepping the physics and reading the
arm (``_arm_sim``), the queries of the world and the whole-motion checks (``_arm_queries``), the
motions (``_arm_motion``), and here the world's construction, reset and lifecycle.
"""

from __future__ import annotations

import logging
import threading
from pathlib import Path

import numpy as np

from assistant.errors import SimulationError
from assistant.robot import kinematics as kin
from assistant.robot._arm_motion import ArmMotion
from assistant.robot._arm_sim import SIM_DT_S
from assistant.robot.bullet import connect
from assistant.robot.grasping import ArmBodies, GripperConfig
from assistant.robot.scene import Scene, load_scene
from assistant.robot.types import RobotState

_LOGGER = logging.getLogger(__name__)

SOLVER_ITERATIONS = 100
DEFAULT_LINEAR_SPEED_M_S = 0.15
"""Default tool speed: well under the A255's 0.508 m/s, for safety near a person."""
DEFAULT_JOINT_SPEED_SCALE = 0.5
"""Fraction of the A255's joint speed limits used by default."""
REST_SETTLE_S = 0.1


class PyBulletArm(ArmMotion):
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
