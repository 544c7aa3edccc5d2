"""The simulated arm's stepping: fixed 240 Hz physics steps, paced when asked, one caller at a time.

The lowest layer of ``PyBulletArm`` (``pybullet_arm``), under its queries and checks
(``_arm_queries``) and its motions (``_arm_motion``): the state it reads is set up by
``PyBulletArm.__init__`` and ``reset``.
"""

from __future__ import annotations

import contextlib
import math
import threading
import time
from collections.abc import Iterator
from typing import Any

from assistant.errors import SimulationError
from assistant.robot import kinematics as kin
from assistant.robot.grasping import ArmBodies, grasp_status_of
from assistant.robot.types import RobotState

SIM_DT_S = 1.0 / 240.0


class ArmSimulation:
    """The simulator under a ``PyBulletArm``: stepping it, reading the arm, holding it."""

    _p: Any
    _bodies: ArmBodies
    _lock: threading.RLock
    _closed: bool
    _bullet_error: type[Exception]
    _sim_time: float
    _paced: bool
    _pace_origin: tuple[float, float]

    def step(self, n: int = 1) -> RobotState:
        """Advance the physics ``n`` steps holding the current targets."""
        with self._sim():
            for _ in range(n):
                self._physics_step()
            return self._read_state()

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
