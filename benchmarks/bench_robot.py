"""The simulated arm's speed: one primitive move's wall time against its simulated duration.

The target is ≥ 20× faster than real time in DIRECT mode, and ≤ ~30 ms wall per typical move so
that the simulated users can generate the corpus quickly. Moves are eq. 1 commands at the default
magnitude ("move left", "tilt up", ...) from a ready pose above the comb, cycled so the arm stays
in the workspace; every figure is measured here, on this machine, at the time of the run.
"""

from __future__ import annotations

import statistics
import time

from assistant.language.types import Command
from assistant.robot.motion import plan
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import RobotAction

_CYCLE = ("L", "R", "F", "B", "D", "U", "RL", "RR", "TU", "TD")
"""Each pair undoes itself (eq. 1 distances differ slightly, the arm drifts little)."""


def run(quick: bool = False) -> dict[str, object]:
    moves = 20 if quick else 100
    resets = 5 if quick else 20
    t0 = time.perf_counter()
    arm = PyBulletArm()
    startup_ms = (time.perf_counter() - t0) * 1000.0
    try:
        reset_ms = []
        for _ in range(resets):
            t = time.perf_counter()
            arm.reset(object_name="comb")
            reset_ms.append((time.perf_counter() - t) * 1000.0)
        # Ready pose: tilted further down, 10 cm above the comb.
        arm.execute(RobotAction("rotate", joint="pitch", delta_deg=-27.0))
        comb = arm.object_position()
        arm.move_to((comb[0] - 0.03, comb[1], 0.10))
        wall_ms: list[float] = []
        sim_s: list[float] = []
        ratios: list[float] = []
        refused = 0
        for i in range(moves):
            code = _CYCLE[i % len(_CYCLE)]
            action = plan(Command(code), arm.state(), arm.object_position())
            t = time.perf_counter()
            result = arm.execute(action)
            wall = time.perf_counter() - t
            if not result.ok:
                refused += 1
                continue
            wall_ms.append(wall * 1000.0)
            sim_s.append(result.duration_s)
            ratios.append(result.duration_s / wall)
        grip_wall_ms: list[float] = []
        grip_sim_s: list[float] = []
        for i in range(10):
            t = time.perf_counter()
            grip = arm.execute(RobotAction("close" if i % 2 == 0 else "open"))
            grip_wall_ms.append((time.perf_counter() - t) * 1000.0)
            grip_sim_s.append(grip.duration_s)
    finally:
        arm.close()
    return {
        "moves_measured": len(wall_ms),
        "moves_refused": refused,
        "move_wall_median_ms": statistics.median(wall_ms),
        "move_wall_p90_ms": statistics.quantiles(wall_ms, n=10)[-1],
        "move_sim_median_s": statistics.median(sim_s),
        "realtime_ratio_median": statistics.median(ratios),
        "realtime_ratio_min": min(ratios),
        "gripper_wall_median_ms": statistics.median(grip_wall_ms),
        "gripper_sim_median_s": statistics.median(grip_sim_s),
        "startup_ms": startup_ms,
        "reset_median_ms": statistics.median(reset_ms),
    }
