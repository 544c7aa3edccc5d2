"""The session log's event vocabulary: one JSON object per line, each with ``type`` and ``v``.

Event types (DESIGN.md, "Sessions"):

- ``session_start``: ``session_id``, ``user``, ``group``, ``object``, ``learner_mode``,
  ``simulated`` (bool), ``seed`` (or null), ``started_at`` (ISO time or null for simulated runs).
- ``utterance``: ``source`` (typed | microphone | file | simulated), ``text``, ``audio`` (path or
  null), ``engine``, ``nbest`` (list of ``{"text", "confidence"}``), ``confidence``,
  ``latency_ms``, ``snr_db`` (speech over the background in dB, or null; spoken input only),
  ``parse`` (a ``ParseResult.to_dict()``).
- ``command``: ``index`` (0-based within the session), ``primitive``, ``magnitude``, ``factor``,
  ``distance_m``, ``phrase`` (what was said), ``ok``, ``reason``, ``pose_before``,
  ``pose_after``, ``stage`` (R/T/G/M or null), ``prediction`` (what the learner showed, or null).
- ``autonomous_move``: ``reason``, ``target_xyz``, ``announced`` (bool), ``accepted`` (bool),
  ``ok``, ``stopped`` (bool).
- ``intent``: what the live learner made of command ``index``: ``stage`` (R/T/G/M or null) and
  ``stage_probability``, ``approach`` (bool), ``next_command``, ``next_probability``,
  ``next_seen``, ``shown`` (bool: the prediction was shown) and ``withheld`` (why the arm would
  refuse the prediction, when it was not shown). ``learn fit --sessions`` takes its stage labels
  from here when a command has none.
- ``meta``: ``name`` and ``argument`` (stop, undo, teach...).
- ``confirmation``: ``text`` (what the recognizer was not sure of) and ``confirmed`` (null when
  "did you say ...?" is asked, then true or false with the answer).
- ``grasp``: ``success``, ``object``, ``both_fingers``, ``lifted_m``.
- ``session_end``: ``reason`` (grasped | quit | interrupted, by Ctrl-C twice | gave_up | error),
  ``commands``, ``grasped``.

Every event also has ``t``: seconds since the session started, from the injected clock (the
simulation clock for simulated sessions, so a corpus regenerates byte for byte).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

from assistant.robot.types import ActionResult, RobotAction

SCHEMA_VERSION = 1
"""Bumped when an event's fields change meaning; loaders accept this version and older."""

EVENT_TYPES: frozenset[str] = frozenset(
    {
        "session_start",
        "utterance",
        "command",
        "intent",
        "autonomous_move",
        "meta",
        "confirmation",
        "grasp",
        "session_end",
    }
)

STAGES: tuple[str, ...] = ("R", "T", "G", "M")
"""Grasping stages (paper III-B): orient/rotate, approach/translate, grasp attempt, mixed."""


def make_event(event_type: str, t: float, **fields: Any) -> dict[str, Any]:
    """Build one event dict in the order it is written (type, v, t, then the fields).

    >>> make_event("grasp", 1.5, success=True)
    {'type': 'grasp', 'v': 1, 't': 1.5, 'success': True}
    """
    if event_type not in EVENT_TYPES:
        raise ValueError(f"expected one of {sorted(EVENT_TYPES)}, actually: {event_type!r}")
    return {"type": event_type, "v": SCHEMA_VERSION, "t": round(float(t), 4), **fields}


# --- the events the dialogue logs, as typed values (one definition each) ----------------------
#
# The dialogue builds these; ``SessionWriter.write(event.TYPE, **event.fields())`` writes them.
# ``fields()`` gives exactly the keys and order of the vocabulary above, so logs (and the seed
# corpus) are byte for byte what they were when the dicts were built by hand.


@dataclass(frozen=True, slots=True)
class UtteranceLogged:
    """What was heard or typed, before it is acted on."""

    TYPE: ClassVar[str] = "utterance"
    source: str
    text: str
    parse: dict[str, Any]
    """``ParseResult.to_dict()``."""
    speech: dict[str, Any] = field(default_factory=dict)
    """For spoken input: ``Heard.to_dict()`` without source and parse (engine, nbest, ...)."""

    def fields(self) -> dict[str, Any]:
        return {"source": self.source, "text": self.text, **self.speech, "parse": self.parse}


@dataclass(frozen=True, slots=True)
class CommandLogged:
    """A user's command as executed (or refused), with the poses around it."""

    TYPE: ClassVar[str] = "command"
    index: int
    primitive: str
    magnitude: str
    factor: float | None
    distance_m: float | None
    angle_deg: float | None
    action: RobotAction
    result: ActionResult
    phrase: str | None
    stage: str | None
    prediction: dict[str, Any] | None

    def fields(self) -> dict[str, Any]:
        r = self.result
        found: dict[str, Any] = {}  # what the arm found out: a refusal's cause, a grasp check
        if not r.ok and "cause" in r.extra:
            found = {"cause": r.extra["cause"], "possible": r.extra.get("possible")}
        if "grasp" in r.extra:
            found = {"grasp": r.extra["grasp"]}
        return {
            "index": self.index,
            "primitive": self.primitive,
            "magnitude": self.magnitude,
            "factor": self.factor,
            "distance_m": self.distance_m,
            "angle_deg": self.angle_deg,
            "action": self.action.to_dict(),
            "ok": r.ok,
            "reason": r.reason,
            "detail": r.detail,
            **found,
            "duration_s": round(r.duration_s, 4),
            "pose_before": r.before.to_dict(),
            "pose_after": r.after.to_dict(),
            "phrase": self.phrase,
            "stage": self.stage,
            "prediction": self.prediction,
        }


@dataclass(frozen=True, slots=True)
class AutonomousMoveLogged:
    """A move the assistant made (or offered) on its own; ``result`` is None when not made, and
    ``refusal`` says why when it was not even offered (the arm would refuse it)."""

    TYPE: ClassVar[str] = "autonomous_move"
    reason: str
    target_xyz: list[float] | None
    accepted: bool
    result: ActionResult | None = None
    announced: bool = True
    refusal: str | None = None
    action: RobotAction | None = None
    """The move made, when it is not just a move to ``target_xyz`` (an orientation turn)."""

    def fields(self) -> dict[str, Any]:
        r = self.result
        out: dict[str, Any] = {
            "reason": self.reason,
            **({"action": self.action.to_dict()} if self.action is not None else {}),
            "target_xyz": self.target_xyz,
            "announced": self.announced,
            "accepted": self.accepted,
            "ok": r is not None and r.ok,
            "stopped": r is not None and r.reason == "stopped",
        }
        if r is not None:
            out["refusal"] = None if r.ok else r.reason
            out["pose_before"] = r.before.to_dict()
            out["pose_after"] = r.after.to_dict()
        elif self.refusal is not None:
            out["refusal"] = self.refusal
        return out


@dataclass(frozen=True, slots=True)
class IntentLogged:
    """What the live learner made of command ``index`` (and whether its prediction was shown)."""

    TYPE: ClassVar[str] = "intent"
    index: int
    stage: str | None
    stage_probability: float
    approach: bool
    next_command: str | None
    next_probability: float
    next_seen: int
    next_total: int
    shown: bool
    withheld: str | None

    def fields(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "stage": self.stage,
            "stage_probability": round(self.stage_probability, 4),
            "approach": self.approach,
            "next_command": self.next_command,
            "next_probability": round(self.next_probability, 4),
            "next_seen": self.next_seen,
            "next_total": self.next_total,
            "shown": self.shown,
            "withheld": self.withheld,
        }


@dataclass(frozen=True, slots=True)
class ConfirmationLogged:
    """A "did you say ...?" (``confirmed`` None) and then its answer (True or False)."""

    TYPE: ClassVar[str] = "confirmation"
    text: str
    confirmed: bool | None

    def fields(self) -> dict[str, Any]:
        return {"text": self.text, "confirmed": self.confirmed}


_NO_ARGUMENT = object()


@dataclass(frozen=True, slots=True)
class MetaLogged:
    """A meta command (stop, undo, teach, quit...); a stop carries no argument."""

    TYPE: ClassVar[str] = "meta"
    name: str
    argument: Any = _NO_ARGUMENT

    def fields(self) -> dict[str, Any]:
        if self.argument is _NO_ARGUMENT:
            return {"name": self.name}
        return {"name": self.name, "argument": self.argument}


@dataclass(frozen=True, slots=True)
class GraspLogged:
    TYPE: ClassVar[str] = "grasp"
    success: bool
    object: str

    def fields(self) -> dict[str, Any]:
        return {"success": self.success, "object": self.object}


@dataclass(frozen=True, slots=True)
class SessionEnded:
    TYPE: ClassVar[str] = "session_end"
    reason: str
    commands: int
    autonomous_moves: int
    grasped: bool

    def fields(self) -> dict[str, Any]:
        return {
            "reason": self.reason,
            "commands": self.commands,
            "autonomous_moves": self.autonomous_moves,
            "grasped": self.grasped,
        }


SessionEvent = (
    UtteranceLogged
    | CommandLogged
    | AutonomousMoveLogged
    | IntentLogged
    | ConfirmationLogged
    | MetaLogged
    | GraspLogged
    | SessionEnded
)
