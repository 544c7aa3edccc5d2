"""The dialogue's vocabulary: the state it keeps, the events it reacts to, the effects it asks for.

The dialogue manager (``assistant/dialogue/manager.py``) is a pure function
``transition(state, event) -> (state, effects)``; the runner (``assistant/dialogue/assistant.py``)
carries effects out against the robot, the session recorder and the learner, and feeds what
happened back as events. Nothing here does I/O.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from assistant.dialogue.approach import ENDPOINT_ABOVE_M
from assistant.dialogue.messages import Said
from assistant.language.types import Command, ParseResult
from assistant.learning.types import Intent
from assistant.robot.types import ActionResult, RobotAction, RobotState, Vec3
from assistant.sessions.events import SessionEvent


@dataclass(frozen=True, slots=True)
class PendingMove:
    """An autonomous move waiting for the user's yes (confirm mode only)."""

    action: RobotAction
    reason: str
    stage: str | None = None
    """The stage the learner saw when it offered the move."""
    rest: tuple[RobotAction, ...] = ()
    """The actions that follow ``action`` in the same autonomous move (the approach after
    turning the wrist to a predicted roll)."""
    around: bool = False
    """The move ends with the open fingers around the object (said so when it starts)."""
    habit_grasps: int = 0
    """The move goes to where the person grasped the object before, this many times (said so)."""


@dataclass(frozen=True, slots=True)
class UndoStep:
    """One executed move that "undo" can take back: the inverse action and what it undoes."""

    action: RobotAction
    primitive: str | None = None
    """The user's command it undoes; None for an autonomous move."""


@dataclass(frozen=True, slots=True)
class DialogueConfig:
    """How the dialogue behaves; fixed for a session."""

    object_name: str
    confirm_autonomous: bool = False
    """Ask "shall I?" before an autonomous move (beyond the paper; the paper only announced)."""
    endpoint_offset_m: float = ENDPOINT_ABOVE_M
    """The target endpoint's height above the object's geometric centre, metres (paper, III-B-3)."""
    trigger_margin_m: float = 0.015
    """An autonomous move is only worth making when the tool is this much farther away."""
    approaches_per_session: int | None = 1
    """How many autonomous approaches a session gets (None: no limit). Once the gripper is at
    the endpoint the user fine-tunes it toward where they mean to hold the object, and Phase II
    reads those small translations as the approach stage again: a second move pulls the gripper
    back above the endpoint, undoing the user's correction (``docs/study.md``). The paper's
    users, once it was reached, "continued issuing commands to reach the object"; its learner
    fired again only after a move it could not make (IV-C), which a refused move, not counted
    here, still allows."""
    max_undo: int = 50
    approach_pitch_deg: float | None = -90.0
    """The pitch an autonomous approach ends with: pointing down, from which "move down" and
    "close" finish the grasp, or the pitch of this user's last grasp of this object (``app``);
    None keeps the user's pitch, as the paper's move did."""
    offer_backoff_commands: int = 3
    """After a "no" to an offered move, offer again only once the stage changes or this many
    commands have passed."""
    motion: str = "toward"
    """How a translation's size is read: ``toward`` or ``paper`` (``robot.motion.MOTION_MODES``)."""


@dataclass(frozen=True, slots=True)
class DialogueState:
    """What the dialogue remembers between utterances."""

    last_commands: tuple[Command, ...] = ()
    """The last executed command group, for "repeat"."""
    undo_stack: tuple[UndoStep, ...] = ()
    """Executed moves, newest last, for "undo"."""
    pending: PendingMove | None = None
    unconfirmed: ParseResult | None = None
    """What the user may have said, asked about ("did you say ...?") and awaiting yes or no."""
    queued: tuple[Command, ...] = ()
    """The rest of a compound command ("down and left"), planned one at a time."""
    autonomous_rest: tuple[RobotAction, ...] = ()
    """The rest of an autonomous move under way, carried out one action at a time (so a stop or
    a refusal ends it)."""
    autonomous_reason: str = "approach_stage"
    """Why the autonomous move under way was made (``Intent.reason``), as its log says."""
    queued_stage: str | None = None
    queued_phrase: str | None = None
    """What was said for the queued commands (logged with each of them)."""
    in_flight: int = 0
    """Executes issued whose completion has not come back yet."""
    last_prediction: dict[str, Any] | None = None
    """What the learner last showed ({"command", "probability"}), logged with the next command."""
    commands_executed: int = 0
    autonomous_moves: int = 0
    declined: tuple[int, str | None] | None = None
    """When the user last said no to an offered move: (commands executed then, the stage)."""
    halted: bool = False
    """The last move was halted (and said so) and nothing has been said since: the stop that
    halted it needs no second "Stopped."."""
    finished: bool = False


# --- events (past tense: what happened) -------------------------------------------------------


@dataclass(frozen=True, slots=True)
class UtteranceHeard:
    """A parsed utterance, with the arm's state at that moment (so planning stays pure)."""

    parse: ParseResult
    robot: RobotState
    object_xyz: Vec3
    stage: str | None = None
    """The stage label when the speaker knows it (simulated users); None for people."""
    ask: bool = False
    """The recognizer was not sure: confirm ("did you say ...?") before acting on it."""


@dataclass(frozen=True, slots=True)
class ActionCompleted:
    """The runner executed (or the robot refused) an action."""

    action: RobotAction
    result: ActionResult
    command: Command | None
    """The user's command it came from; None for undo and autonomous moves."""
    autonomous: bool = False
    stage: str | None = None
    object_xyz: Vec3 = (0.0, 0.0, 0.0)
    phrase: str | None = None
    """The words the command was said with (the utterance's text)."""


@dataclass(frozen=True, slots=True)
class IntentInferred:
    """The learner's view after a command; may trigger an autonomous move."""

    intent: Intent
    robot: RobotState
    object_xyz: Vec3
    prediction_refusal: str | None = None
    """Why the arm would refuse the predicted command now (a reason code), if it would."""
    approach_refusal: str | None = None
    """Why the arm would refuse the autonomous approach now, if it would (checked whole)."""
    approach_learned_height: bool = True
    """False when the approach to the learned height (``Intent.height_m``) would be refused
    and the one to the paper's height would not: the move then ends at the paper's height."""


Event = UtteranceHeard | ActionCompleted | IntentInferred


# --- effects (imperative: what the runner must do) ----------------------------------------------


@dataclass(frozen=True, slots=True)
class Say:
    """Show (or speak) a message (``dialogue.messages``; ``prompts.render`` words it)."""

    message: Said

    @property
    def key(self) -> str:
        return self.message.key

    @property
    def params(self) -> dict[str, Any]:
        return self.message.params


@dataclass(frozen=True, slots=True)
class Execute:
    action: RobotAction
    command: Command | None = None
    autonomous: bool = False
    stage: str | None = None
    phrase: str | None = None


@dataclass(frozen=True, slots=True)
class StopMotion:
    """Halt the arm at once."""


@dataclass(frozen=True, slots=True)
class Record:
    """Append one event to the session log (a typed value of ``assistant.sessions.events``)."""

    event: SessionEvent

    @property
    def event_type(self) -> str:
        return self.event.TYPE

    @property
    def fields(self) -> dict[str, Any]:
        return self.event.fields()


@dataclass(frozen=True, slots=True)
class Teach:
    phrase: str
    meaning: str


@dataclass(frozen=True, slots=True)
class Forget:
    """Drop a phrase the user taught."""

    phrase: str


@dataclass(frozen=True, slots=True)
class ObserveIntent:
    """Tell the learner the user's latest command and ask what it now believes."""

    primitive: str
    magnitude: str = "default"
    """The command's magnitude word (``Magnitude`` value)."""
    result: ActionResult | None = None
    """What the arm did with it (its pose before and after), for the arm-aware Phase II."""


@dataclass(frozen=True, slots=True)
class Finish:
    reason: str
    """grasped | quit | gave_up | error"""


Effect = Say | Execute | StopMotion | Record | Teach | Forget | ObserveIntent | Finish
