"""Helpers of the arm tests: scripted commands as short tokens, executed through eq. 1."""

from __future__ import annotations

from assistant.language.types import MAGNITUDE_FACTORS, Command, Magnitude
from assistant.robot.motion import plan
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.types import ActionResult

_MAGNITUDES = {
    "s": Magnitude.VERY_SMALL,
    "": Magnitude.DEFAULT,
    "m": Magnitude.MORE,
    "a": Magnitude.A_LOT,
}


def command(token: str) -> Command:
    """``"D:a"`` → move down a lot; ``"TD:45"`` → tilt down 45°; ``"L:20"`` → left 20 mm."""
    code, _, mag = token.partition(":")
    if mag.replace(".", "").isdigit():
        if code in ("RL", "RR", "TU", "TD"):
            return Command(code, Magnitude.EXPLICIT, None, angle_deg=float(mag))
        return Command(code, Magnitude.EXPLICIT, None, distance_m=float(mag) / 1000.0)
    magnitude = _MAGNITUDES[mag]
    return Command(code, magnitude, MAGNITUDE_FACTORS[magnitude])


def say(arm: PyBulletArm, token: str) -> ActionResult:
    """Execute one scripted command as the dialogue does with --motion paper: eq. 1 from the arm's
    state, read literally."""
    return arm.execute(plan(command(token), arm.state(), arm.object_position(), motion="paper"))
