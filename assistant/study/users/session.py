"""One simulated session, closed loop: the user sees the arm, speaks, the system acts, and so on.

The words go through a ``SessionDriver``: ``AssistantDriver`` hands them to the real assistant
(``assistant.app.build_assistant``, the same code path and session log as a person typing), and
``DirectDriver`` — used only when the assistant cannot be built — parses, plans (eq. 1) and
executes them itself and writes the log with ``SessionWriter`` using the documented event fields.
Either way the arm is a real ``Robot`` (the PyBullet A255), time is the simulation clock, and the
session ends in a physical grasp, a give-up after ``COMMAND_CAP`` commands, or a user who has no
move left to try (also a give-up).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from assistant.robot.types import ActionResult
from assistant.study.users.perception import View
from assistant.study.users.policy import SimulatedUser
from assistant.study.users.voice import Utterance

_LOGGER = logging.getLogger(__name__)

CORPUS_MOTION = "paper"
"""The simulated users judge their moves by eq. 1 read literally (``policy.py``), as the paper's
wizard moved the arm, so their sessions use the ``paper`` reading, not the interactive default."""
COMMAND_CAP = 45
"""A simulated user gives up after this many commands on one object (recorded as gave_up)."""


@dataclass(frozen=True, slots=True)
class StepOutcome:
    """What the system did with one utterance."""

    ok: bool
    """The command was executed (False: parsed but refused by the arm, nothing moved)."""
    reason: str | None = None
    grasped: bool = False
    """The object is physically grasped: both fingers on it and lifted with the gripper."""
    own_tool_xyz: tuple[float, float, float] | None = None
    """Where the command itself left the tool, when the arm then moved on by itself (an
    autonomous move); None when it did not."""


@dataclass(frozen=True, slots=True)
class SessionSummary:
    """The outcome of one simulated session."""

    user: str
    group: str
    object_name: str
    commands: int
    grasped: bool
    end_reason: str
    """grasped | gave_up"""
    attempts: int
    """Grasp attempts (closes) beyond the first."""
    overshoots: int
    stages: dict[str, int]


class SessionDriver(Protocol):
    """Carries a simulated user's words to the system and records the session."""

    def say(self, utterance: Utterance) -> StepOutcome: ...

    def finish(self, reason: str) -> None: ...


def view_of(arm: Any, object_name: str, rest_z_m: float, last: StepOutcome | None) -> View:
    """What the user sees now: the arm's state, the object's pose, the last refusal if any.

    The roll still needed is the arm's ``grasp_yaw_error_deg``: how far to turn the wrist so the
    line between the finger pads crosses the object's long axis (positive: rotate left).
    """
    state = arm.state()
    object_xyz = arm.object_position(object_name)
    status = arm.grasp_status()
    return View(
        tool_xyz=state.tool_xyz,
        object_xyz=object_xyz,
        object_yaw_deg=float(arm.object_yaw_deg(object_name)),
        object_rest_z_m=rest_z_m,
        pitch_deg=state.pitch_deg,
        roll_error_deg=float(arm.grasp_yaw_error_deg(object_name)),
        opening_m=state.opening_m,
        fingers_on_object=bool(status.both_fingers),
        holding=bool(status.success),
        last_ok=True if last is None else last.ok,
        last_reason=None if last is None else last.reason,
        own_tool_xyz=None if last is None else last.own_tool_xyz,
    )


def run_session(
    user: SimulatedUser,
    arm: Any,
    object_name: str,
    driver: SessionDriver,
    *,
    cap: int = COMMAND_CAP,
) -> SessionSummary:
    """Let ``user`` grasp ``object_name`` with ``arm`` through ``driver`` until done or give-up.

    The arm must already be reset for this object and the user ``begin``-ed on it.
    """
    rest_z = arm.object_position(object_name)[2]
    last: StepOutcome | None = None
    stages = {s: 0 for s in ("R", "T", "G", "M")}
    commands = 0
    grasped = False
    while commands < cap:
        utterance = user.next_command(view_of(arm, object_name, rest_z, last))
        if utterance is None:
            break
        last = driver.say(utterance)
        commands += 1
        stages[utterance.stage] += 1
        if last.grasped:
            grasped = True
            break
    reason = "grasped" if grasped else "gave_up"
    driver.finish(reason)
    _LOGGER.info(
        "%s (%s) %s: %d commands, %s", user.user_id, user.group, object_name, commands, reason
    )
    return SessionSummary(
        user=user.user_id,
        group=user.group,
        object_name=object_name,
        commands=commands,
        grasped=grasped,
        end_reason=reason,
        attempts=user.attempts,
        overshoots=user.overshoots,
        stages=stages,
    )


class DirectDriver:
    """Parse, plan (eq. 1), execute and log without the dialogue (fallback, same event fields).

    Args:
        arm: the reset ``Robot``.
        parser: a ``CommandParser``.
        path: the session file (created; an existing file is never overwritten), or None to
            run without writing (the practice object).
        start: the ``session_start`` fields (session_id, user, group, object, ...).
    """

    def __init__(self, arm: Any, parser: Any, path: Path | None, start: dict[str, Any]) -> None:
        from assistant.robot.motion import plan
        from assistant.sessions import SessionWriter

        self._arm = arm
        self._parser = parser
        self._plan = plan
        self._object = start["object"]
        self._index = 0
        self._writer = (
            None if path is None else SessionWriter(path, clock=lambda: arm.state().sim_time_s)
        )
        self._write("session_start", **{"motion": CORPUS_MOTION, **start})

    def _write(self, event_type: str, **fields: Any) -> None:
        if self._writer is not None:
            self._writer.write(event_type, **fields)

    def say(self, utterance: Utterance) -> StepOutcome:
        parse = self._parser.parse(utterance.phrase)
        self._write(
            "utterance",
            source="simulated",
            text=utterance.phrase,
            audio=None,
            engine=None,
            nbest=[],
            confidence=round(parse.confidence, 4),
            latency_ms=0,
            parse=parse.to_dict(),
        )
        command = parse.commands[0]
        state = self._arm.state()
        action = self._plan(
            command, state, self._arm.object_position(self._object), motion=CORPUS_MOTION
        )
        result: ActionResult = self._arm.execute(action)
        self._write(
            "command",
            index=self._index,
            primitive=command.primitive,
            magnitude=command.magnitude.value,
            factor=command.factor,
            distance_m=command.distance_m,
            phrase=utterance.phrase,
            ok=result.ok,
            reason=result.reason,
            pose_before=result.before.to_dict(),
            pose_after=result.after.to_dict(),
            stage=utterance.stage,
            prediction=None,
        )
        self._index += 1
        status = self._arm.grasp_status()
        return StepOutcome(ok=result.ok, reason=result.reason, grasped=bool(status.success))

    def finish(self, reason: str) -> None:
        status = self._arm.grasp_status()
        self._write(
            "grasp",
            success=bool(status.success),
            object=self._object,
            both_fingers=bool(status.both_fingers),
            lifted_m=round(float(status.lifted_m), 5),
        )
        self._write("session_end", reason=reason, commands=self._index, grasped=status.success)
        if self._writer is not None:
            self._writer.close()


class AssistantDriver:
    """Say the words to the real assistant (``build_assistant``), which executes and logs them.

    This is the path a person's typed session takes: the same parser, dialogue manager, arm
    protocol and session log. The learner is off by default (the corpus is what the learner
    learns from); the usability study passes ``learner`` options.

    Args:
        arm: the ``Robot``; ``build_assistant`` resets it with ``object_name`` and ``seed``.
        path: the session file, or None to record nothing (the practice object).
        user, group, object_name, seed: the session's identity.
        extra_start: more ``session_start`` fields (e.g. the generator version).
        learner: more ``build_assistant`` options for the learner (``learner``, ``intent``,
            ``paper_approach``); default the learner off.
    """

    def __init__(
        self,
        arm: Any,
        path: Path | None,
        *,
        user: str,
        group: str,
        object_name: str,
        seed: int,
        extra_start: dict[str, Any] | None = None,
        learner: dict[str, Any] | None = None,
    ) -> None:
        from assistant.app import build_assistant
        from assistant.config import Config

        options = {"learner": "off", **(learner or {})}
        intent = options.pop("intent", None)
        self._arm = arm
        config = Config.of(object_name=object_name, user=user, group=group, session_path=path,
                           record=path is not None, simulated=True, seed=seed,
                           extra_start=dict(extra_start or {}), motion=CORPUS_MOTION,
                           **options)  # fmt: skip
        self._assistant = build_assistant(config, robot=arm, intent=intent)

    def say(self, utterance: Utterance) -> StepOutcome:
        reply = self._assistant.handle_text(
            utterance.phrase, source="simulated", stage=utterance.stage
        )
        if reply.parse.commands[:1] != (utterance.command,):
            raise AssertionError(
                f"{utterance.phrase!r} parsed to {reply.parse.to_dict()!r}, "
                f"not {utterance.command!r}"
            )
        result = reply.results[0] if reply.results else None
        grasped = reply.grasped or bool(self._arm.grasp_status().success)
        # The user watched their command's own step before the arm moved on by itself.
        moved_on = result is not None and any(r.ok for r in reply.results[1:])
        return StepOutcome(
            ok=bool(result is not None and result.ok),
            reason=None if result is None else result.reason,
            grasped=grasped,
            own_tool_xyz=result.after.tool_xyz if moved_on and result is not None else None,
        )

    def finish(self, reason: str) -> None:
        if not self._assistant.done:
            self._assistant.finish(reason=reason)
