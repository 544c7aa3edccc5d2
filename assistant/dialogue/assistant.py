"""The runner: carries out the dialogue manager's effects on the robot, the log and the learner.

``Assistant`` is what every front end drives — the typed prompt, speech replay, the simulated
users of the corpus — so a human's typed session and a simulated one go through the same code
and produce the same log format. It holds no terminal or audio code: it returns a ``Reply`` with
the sentences to show, and front ends render them.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any, Protocol

from assistant.dialogue import messages as m
from assistant.dialogue import prompts
from assistant.dialogue.approach import approach_action, roll_turns
from assistant.dialogue.manager import transition
from assistant.dialogue.types import (
    ActionCompleted,
    DialogueConfig,
    DialogueState,
    Effect,
    Event,
    Execute,
    Finish,
    Forget,
    IntentInferred,
    ObserveIntent,
    Record,
    Say,
    StopMotion,
    Teach,
    UtteranceHeard,
)
from assistant.language.types import PRIMITIVES, Command, ParseResult
from assistant.learning.types import Intent
from assistant.robot.motion import plan
from assistant.robot.types import ActionResult, Robot, RobotAction, RobotState, Vec3
from assistant.sessions.events import SessionEnded, SessionEvent, UtteranceLogged
from assistant.sessions.store import SessionWriter

_LOGGER = logging.getLogger(__name__)


class TextParser(Protocol):
    def parse(self, text: str | bytes) -> ParseResult: ...


class IntentSource(Protocol):
    """What the runner needs from the learner (``assistant.learning.intent.IntentEngine``)."""

    def reset(self) -> None: ...

    def observe(self, primitive: str, step: Any = None) -> Intent: ...


@dataclass(frozen=True, slots=True)
class Message:
    """One thing to show the user: what is said (typed) and its sentence."""

    said: m.Said
    text: str

    @classmethod
    def of(cls, said: m.Said) -> Message:
        """``said`` with its words (``prompts.render``)."""
        return cls(said, prompts.render(said))

    @property
    def key(self) -> str:
        """The message's type, as a name (for styling and the spoken set)."""
        return self.said.key

    @property
    def params(self) -> dict[str, Any]:
        return self.said.params


@dataclass(frozen=True, slots=True)
class Reply:
    """What came of one utterance."""

    parse: ParseResult
    results: tuple[ActionResult, ...]
    messages: tuple[Message, ...]
    grasped: bool
    done: bool

    @property
    def lines(self) -> tuple[str, ...]:
        return tuple(m.text for m in self.messages)


class Assistant:
    """One session: a user, an object, an arm, a log, and optionally a learner.

    Args:
        robot: any ``Robot``; already reset with the target object.
        parser: text → ``ParseResult`` (``CommandParser``).
        config: the dialogue's settings (target object, confirm mode...).
        writer: where the session log goes; None records nothing.
        intent: the learner; None runs without predictions or autonomous moves.
        phrasebook: where taught phrases go; None refuses teaching.
        session_info: the ``session_start`` fields (user, group, object, learner_mode...).
        notices: what the front end should show before the first command (a damaged file...).
    """

    def __init__(
        self,
        *,
        robot: Robot,
        parser: TextParser,
        config: DialogueConfig,
        writer: SessionWriter | None = None,
        intent: IntentSource | None = None,
        phrasebook: Any | None = None,
        session_info: dict[str, Any] | None = None,
        notices: tuple[Message, ...] = (),
    ):
        self.robot = robot
        self.parser = parser
        self.config = config
        self.writer = writer
        self.intent = intent
        self.phrasebook = phrasebook
        self.state = DialogueState()
        self._lock = threading.RLock()
        self._moving = threading.Event()
        self.moving_since: float | None = None
        """``time.monotonic()`` when the action executing now started (None: not moving)."""
        self._ended = False
        self.end_reason: str | None = None
        self.on_message: Callable[[Message], None] | None = None
        """Called with each message as soon as it is produced (e.g. announce before a move)."""
        self.on_event: Callable[[Event], None] | None = None
        """Called with each dialogue event as the state machine takes it, on the thread that
        handles the utterance: what was heard, each action completed, each learner inference."""
        self.notices = notices
        self.after_command: Callable[[], object] | None = None
        """Called after each utterance that executed a command, once its reply is complete
        (``app`` saves what the learner learned)."""
        self.after_reply: Callable[[Any | None, Reply], object] | None = None
        """Called with what was heard (None: typed) and the reply of each input (``app`` keeps
        the person's takes of what they said, ``voice_takes.VoiceTakes``)."""
        if intent is not None:
            intent.reset()
        if writer is not None:
            writer.write("session_start", **(session_info or {}))

    # --- public API -----------------------------------------------------------------------

    @property
    def done(self) -> bool:
        return self.state.finished

    @property
    def grasped(self) -> bool:
        return self.end_reason == "grasped"

    @property
    def moving(self) -> bool:
        """True while an action is executing (another thread may then call ``stop_now``)."""
        return self._moving.is_set()

    def handle_text(
        self,
        text: str | bytes,
        *,
        source: str = "typed",
        stage: str | None = None,
        utterance: dict[str, Any] | None = None,
    ) -> Reply:
        """Parse a typed (or simulated) line and act on it."""
        return self.handle_parse(
            self.parser.parse(text), source=source, stage=stage, utterance=utterance
        )

    def handle_heard(self, heard: Any, *, stage: str | None = None) -> Reply:
        """Act on a recognised utterance (``assistant.speech.types.Heard``)."""
        fields = heard.to_dict() if hasattr(heard, "to_dict") else {}
        fields.pop("parse", None)
        source = fields.pop("source", "microphone")
        ask = bool(getattr(heard, "ask", False))
        return self.handle_parse(heard.parse, source=source, stage=stage, utterance=fields,
                                 ask=ask, heard=heard)  # fmt: skip

    def handle_parse(
        self,
        parse: ParseResult,
        *,
        source: str = "typed",
        stage: str | None = None,
        utterance: dict[str, Any] | None = None,
        ask: bool = False,
        heard: Any | None = None,
    ) -> Reply:
        """Act on an already parsed utterance; records it, executes it, returns the reply.

        ``ask``: the recognizer is not sure of it; the user is asked to confirm first.
        ``heard``: the recognised utterance it came from (None: typed), for ``after_reply``."""
        with self._lock:
            self._record(
                UtteranceLogged(source, parse.text, parse.to_dict(), speech=utterance or {})
            )
            robot_state = self.robot.state()
            event = UtteranceHeard(
                parse=parse,
                robot=robot_state,
                object_xyz=self.robot.object_position(),
                stage=stage,
                ask=ask,
            )
            results: list[ActionResult] = []
            messages: list[Message] = []
            executed = self.state.commands_executed
            self._run(event, results, messages)
            if self.after_command is not None and self.state.commands_executed != executed:
                self.after_command()  # once everything has been said: a save takes ~0.1 s
            reply = Reply(
                parse=parse,
                results=tuple(results),
                messages=tuple(messages),
                grasped=self.grasped,
                done=self.done,
            )
            if self.after_reply is not None:
                self.after_reply(heard, reply)
            return reply

    def stop_now(self) -> None:
        """Halt the arm at once; safe from any thread, also while ``handle_*`` is running."""
        self.robot.stop()

    def finish(self, reason: str = "quit") -> None:
        """End the session: writes ``session_end`` once and closes the log."""
        if self._ended:
            return
        self._ended = True
        self.end_reason = self.end_reason or reason
        self.state = replace(self.state, finished=True)
        self._record(
            SessionEnded(
                reason=self.end_reason,
                commands=self.state.commands_executed,
                autonomous_moves=self.state.autonomous_moves,
                grasped=self.end_reason == "grasped",
            )
        )
        if self.writer is not None:
            self.writer.close()

    # --- the effect loop ------------------------------------------------------------------

    def _run(self, first: Event, results: list[ActionResult], messages: list[Message]) -> None:
        events: deque[Event] = deque([first])
        while events:
            event = events.popleft()
            if self.on_event is not None:
                self.on_event(event)
            self.state, effects = transition(self.config, self.state, event)
            for effect in effects:
                follow = self._carry_out(effect, results, messages)
                if follow is not None:
                    events.append(follow)

    def _carry_out(
        self, effect: Effect, results: list[ActionResult], messages: list[Message]
    ) -> Event | None:
        if isinstance(effect, Say):
            self._say(effect.message, messages)
        elif isinstance(effect, Record):
            self._record(effect.event)
        elif isinstance(effect, StopMotion):
            self.robot.stop()
        elif isinstance(effect, Execute):
            self.moving_since = time.monotonic()
            self._moving.set()
            try:
                result = self.robot.execute(effect.action)
            finally:
                self._moving.clear()
                self.moving_since = None
            results.append(result)
            return ActionCompleted(
                action=effect.action,
                result=result,
                command=effect.command,
                autonomous=effect.autonomous,
                stage=effect.stage,
                object_xyz=self.robot.object_position(),
                phrase=effect.phrase,
            )
        elif isinstance(effect, ObserveIntent):
            if self.intent is None:
                return None
            step = None
            if effect.result is not None:
                from assistant.learning.pose_stages import CommandStep

                step = CommandStep.from_result(effect.primitive, effect.magnitude, effect.result)
            intent = self.intent.observe(effect.primitive, step)
            robot, object_xyz = self.robot.state(), self.robot.object_position()
            refusal, learned = (
                self._approach_refusal(intent, object_xyz) if intent.approach else (None, True)
            )
            return IntentInferred(
                intent=intent,
                robot=robot,
                object_xyz=object_xyz,
                prediction_refusal=self._refusal_of_prediction(intent, robot, object_xyz),
                approach_refusal=refusal,
                approach_learned_height=learned,
            )
        elif isinstance(effect, Teach):
            self._teach(effect, messages)
        elif isinstance(effect, Forget):
            self._forget(effect, messages)
        elif isinstance(effect, Finish):
            self.end_reason = effect.reason
            self.finish(effect.reason)
        return None

    def _approach_refusal(self, intent: Intent, object_xyz: Vec3) -> tuple[str | None, bool]:
        """Why the arm would refuse the autonomous approach (None: it would not), and whether
        it ends at the learned height: safety first, a learned endpoint the arm refuses (a
        joint limit, the table, a finger on the object) falls back to the paper's height."""
        turns = roll_turns(self.robot.state(), intent)
        refusal = self._refusal_of(approach_action(self.config, object_xyz, intent), after=turns)
        if refusal is None or intent.height_m is None:
            return refusal, True
        paper = approach_action(self.config, object_xyz, intent, learned_height=False)
        fallback = self._refusal_of(paper, after=turns)
        if fallback is not None:
            return fallback, False
        _LOGGER.info("the learned endpoint would be refused (%s): the paper's height", refusal)
        return None, False

    def _refusal_of(self, action: RobotAction, after: tuple[RobotAction, ...] = ()) -> str | None:
        """Why the arm would refuse ``action`` from where it is now, or after the actions
        ``after`` (checked whole), or None."""
        result = self.robot.check(action, after=after)
        return None if result.ok else result.reason or "invalid"

    def _refusal_of_prediction(
        self, intent: Intent, robot: RobotState, object_xyz: Vec3
    ) -> str | None:
        if intent.next_command is None or intent.next_command not in PRIMITIVES:
            return None
        action = plan(Command(intent.next_command), robot, object_xyz, motion=self.config.motion)
        return self._refusal_of(action)

    def _say(self, said: m.Said, messages: list[Message]) -> None:
        message = Message.of(said)
        messages.append(message)
        if self.on_message is not None:
            self.on_message(message)

    def _record(self, event: SessionEvent) -> None:
        if self.writer is not None and not (self._ended and event.TYPE != "session_end"):
            self.writer.write(event.TYPE, **_json_safe(event.fields()))

    def _teach(self, effect: Teach, messages: list[Message]) -> None:
        phrase, meaning = effect.phrase, effect.meaning
        if self.phrasebook is None:
            self._say(m.TeachRefused(phrase, meaning), messages)
            return
        outcome = self.phrasebook.teach(phrase, meaning, self.parser)
        if outcome.accepted:
            self._say(m.Taught(phrase, meaning), messages)
            return
        words = ()
        if outcome.reason == "teach_builtin":
            words = tuple(self.parser.command_words(phrase))  # type: ignore[attr-defined]
        self._say(m.TeachRefused(phrase, meaning, outcome.reason, words), messages)

    def _forget(self, effect: Forget, messages: list[Message]) -> None:
        book = self.phrasebook
        if book is not None and book.forget(effect.phrase):
            self._say(m.Forgot(effect.phrase), messages)
            return
        taught = tuple(sorted(book.phrases())) if book is not None else ()
        self._say(m.ForgetUnknown(effect.phrase, taught), messages)


def _json_safe(value: Any) -> Any:
    """Make floats finite and tuples lists so every event serialises as strict JSON."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
