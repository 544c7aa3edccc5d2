"""Everything the assistant says, as typed values: one frozen dataclass per thing it says.

The dialogue decides *what* to say (``Say(message)`` effects of ``manager.transition``, and the
runner's own for teaching); ``prompts.render`` decides the words, one small function per type;
front ends show the words and style or speak them by type. Each type's ``KEY`` names it where a
string is wanted (styles, the spoken set, tests), and ``params`` gives its fields as plain values.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, ClassVar


@dataclass(frozen=True, slots=True)
class Said:
    """Something the assistant says (the base of every message type)."""

    KEY: ClassVar[str] = "said"

    @property
    def key(self) -> str:
        return self.KEY

    @property
    def params(self) -> dict[str, Any]:
        """The fields as plain values (tuples as lists), as a front end or a test reads them."""
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)}


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def _said(key: str) -> Any:
    """A message type's ``KEY``, set on the class a decorator returns."""

    def name(cls: type[Said]) -> type[Said]:
        cls.KEY = key
        return cls

    return name


# --- fixed sentences ----------------------------------------------------------------------


@_said("stopped")
@dataclass(frozen=True, slots=True)
class Stopped(Said):
    """A stop when nothing moved."""


@_said("finished")
@dataclass(frozen=True, slots=True)
class Finished(Said):
    """The session is over; only "quit" is left."""


@_said("goodbye")
@dataclass(frozen=True, slots=True)
class Goodbye(Said):
    pass


@_said("help")
@dataclass(frozen=True, slots=True)
class Help(Said):
    pass


@_said("busy")
@dataclass(frozen=True, slots=True)
class Busy(Said):
    """A command that must wait for the arm to be still."""


@_said("nothing_to_undo")
@dataclass(frozen=True, slots=True)
class NothingToUndo(Said):
    pass


@_said("nothing_to_repeat")
@dataclass(frozen=True, slots=True)
class NothingToRepeat(Said):
    pass


@_said("nothing_to_confirm")
@dataclass(frozen=True, slots=True)
class NothingToConfirm(Said):
    pass


@_said("repeating")
@dataclass(frozen=True, slots=True)
class Repeating(Said):
    pass


@_said("declined")
@dataclass(frozen=True, slots=True)
class Declined(Said):
    """The user said no to an offered autonomous move."""


@_said("say_again")
@dataclass(frozen=True, slots=True)
class SayAgain(Said):
    """The user said no to "did you say ...?"."""


@_said("rest_cancelled")
@dataclass(frozen=True, slots=True)
class RestCancelled(Said):
    """A refused part of a compound command cancels the rest."""


# --- what was heard -----------------------------------------------------------------------


@_said("did_you_say")
@dataclass(frozen=True, slots=True)
class DidYouSay(Said):
    phrase: str


@_said("rejected")
@dataclass(frozen=True, slots=True)
class Rejected(Said):
    reason: str | None
    """Why (``language.types.Rejection``)."""
    suggestions: tuple[str, ...] = ()
    subject: str | None = None
    """For ``unknown_object``: the thing named."""


# --- what the arm did ---------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class ActionOutcome(Said):
    """What came of one action, the user's or the learner's (``manager`` reports it)."""

    action: str
    """The action's kind (``translate``, ``rotate``, ``move_to``, ``open``, ``close``)."""
    primitive: str | None = None
    """The user's command; None for undo and autonomous moves."""
    reason: str | None = None
    """Why it was refused (``robot.types.REASONS``)."""
    detail: str = ""
    autonomous: bool = False
    cause: str | None = None
    """What stood in the way, for a refusal the arm explained (``prompts.CAUSES``)."""
    possible: float | None = None
    """How far the arm could have gone instead, metres."""
    grasp: dict[str, Any] | None = None
    """After a close: what the fingers have (``prompts.grasp_news``)."""
    object: str = "object"
    around: bool = False
    """An autonomous approach that ended with the open fingers around the object."""
    habit: bool = False
    """The learner's move went where the person grasped the object before."""


@_said("moved")
@dataclass(frozen=True, slots=True)
class Moved(ActionOutcome):
    pass


@_said("halted")
@dataclass(frozen=True, slots=True)
class Halted(ActionOutcome):
    pass


@_said("refused")
@dataclass(frozen=True, slots=True)
class Refused(ActionOutcome):
    pass


@_said("undoing")
@dataclass(frozen=True, slots=True)
class Undoing(Said):
    primitive: str | None = None
    autonomous: bool = False


@_said("grasped")
@dataclass(frozen=True, slots=True)
class Grasped(Said):
    object: str


# --- the learner --------------------------------------------------------------------------


@_said("prediction")
@dataclass(frozen=True, slots=True)
class Prediction(Said):
    command: str
    """The predicted primitive."""
    probability: float
    """As shown (``manager.shown_probability``)."""
    seen: int | None = None
    """How often the pattern was followed by it; None when not known."""


@dataclass(frozen=True, slots=True)
class AutonomousMove(Said):
    """The learner's own move, as it is offered or announced."""

    target_xyz: tuple[float, ...] | None
    """Where the move ends, metres."""
    turns: bool
    """It turns the wrist first."""
    object: str
    around: bool
    """It ends with the open fingers around the object."""
    habit_grasps: int = 0
    """It goes where the person grasped the object before, this many times."""
    stage_probability: float | None = None


@_said("announce_autonomous")
@dataclass(frozen=True, slots=True)
class AnnounceAutonomous(AutonomousMove):
    pass


@_said("offer_autonomous")
@dataclass(frozen=True, slots=True)
class OfferAutonomous(AutonomousMove):
    pass


@_said("orientation_predicted")
@dataclass(frozen=True, slots=True)
class OrientationPredicted(Said):
    """Said at the start: the learner's move will turn the gripper, and from whose grasps."""

    object: str
    source: str
    """``own`` or ``everyone``."""
    grasps: int
    habit: bool = False
    """The move comes after the first command (the person grasped it before)."""
    pitch_deg: float | None = None
    roll_deg: float | None = None
    offset_xy_m: tuple[float, ...] | None = None
    height_m: float | None = None


# --- taught words and the person's data ---------------------------------------------------


@_said("taught")
@dataclass(frozen=True, slots=True)
class Taught(Said):
    phrase: str
    meaning: str


@_said("teach_refused")
@dataclass(frozen=True, slots=True)
class TeachRefused(Said):
    phrase: str
    meaning: str
    reason: str | None = None
    words: tuple[str, ...] = ()
    """For ``teach_builtin``: the command words in the phrase."""


@_said("forgot")
@dataclass(frozen=True, slots=True)
class Forgot(Said):
    phrase: str


@_said("forget_unknown")
@dataclass(frozen=True, slots=True)
class ForgetUnknown(Said):
    phrase: str
    taught: tuple[str, ...] = ()


@_said("data_damaged")
@dataclass(frozen=True, slots=True)
class DataDamaged(Said):
    path: str
    backup: str
    what: str
    """What the file held ("learned habits", "taught phrases")."""


@_said("not_kept")
@dataclass(frozen=True, slots=True)
class NotKept(Said):
    why: str
