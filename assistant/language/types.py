"""What the command parser produces: the stage boundary between language and dialogue.

A parsed utterance is a ``ParseResult`` of one of three kinds (``ParseKind``): ``command`` (one
or more motion ``Command``s, e.g. "move down and left a little" is two), ``meta`` (stop, undo,
yes, no, repeat, help, quit, or teaching a phrase: ``MetaName``), or ``rejected`` (nothing was
executed; the closest commands are offered as suggestions, and ``Rejection`` says why).
Every type has ``to_dict``/``from_dict`` so sessions can replay them.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

PRIMITIVES: tuple[str, ...] = ("L", "R", "F", "B", "U", "D", "RL", "RR", "TU", "TD", "O", "C")
"""The twelve primitive commands (DESIGN.md, "The command language")."""

TRANSLATIONS: frozenset[str] = frozenset({"L", "R", "F", "B", "U", "D"})
ROTATIONS: frozenset[str] = frozenset({"RL", "RR", "TU", "TD"})
GRIPPER: frozenset[str] = frozenset({"O", "C"})


class MetaName(StrEnum):
    """A command about the dialogue rather than the arm."""

    STOP = "stop"
    UNDO = "undo"
    YES = "yes"
    NO = "no"
    REPEAT = "repeat"
    HELP = "help"
    QUIT = "quit"
    TEACH = "teach"
    """Carries the taught phrase and its meaning in ``Meta.argument``."""
    FORGET = "forget"
    """Carries the phrase to forget."""


META_NAMES: tuple[str, ...] = tuple(m.value for m in MetaName)
"""Meta commands, as the grammar names them (``MetaName``'s values)."""


class ParseKind(StrEnum):
    """What a parse is: motion commands, a meta command, or a rejection (nothing executed)."""

    COMMAND = "command"
    META = "meta"
    REJECTED = "rejected"


class Rejection(StrEnum):
    """Why an utterance was rejected (a gloss for logs; ``dialogue.prompts.REJECTIONS`` has the
    sentence the user reads)."""

    EMPTY = "empty"
    """No words at all."""
    TOO_LONG = "too_long"
    """Longer than ``parser.MAX_TEXT_CHARS`` characters or ``parser.MAX_TOKENS`` words."""
    NO_MATCH = "no_match"
    """No command words."""
    LOW_CONFIDENCE = "low_confidence"
    """The words match the grammar too loosely (or, heard, the recognizer was unsure)."""
    NO_DIRECTION = "no_direction"
    """A verb or amount without a direction ("go", "rotate a bit")."""
    NEGATED = "negated"
    """A negated motion ("don't move left")."""
    MIXED = "mixed"
    """A motion together with undo, help or quit."""
    AMBIGUOUS = "ambiguous"
    """The words have more than one reading ("drop it")."""
    BAD_COMBINATION = "bad_combination"
    """A verb and direction that make no primitive ("rotate forward")."""
    NO_UNIT = "no_unit"
    """A number without a unit ("move down two")."""
    UNIT_MISMATCH = "unit_mismatch"
    """A distance on a rotation or an angle on a translation."""
    OUT_OF_RANGE = "out_of_range"
    """An explicit amount beyond the cap."""
    ZERO_AMOUNT = "zero_amount"
    """An explicit amount of zero (no move at all)."""
    UNKNOWN_OBJECT = "unknown_object"
    """A grasp of a thing that is not one of the objects (``ParseResult.subject``)."""
    TOO_MANY = "too_many"
    """More commands at once than ``parser.MAX_COMMANDS``."""
    TEACH_MEANING_UNKNOWN = "teach_meaning_unknown"
    """A taught phrase whose meaning is not a command."""
    BAD_TEACH = "bad_teach"
    """A teaching sentence the grammar's patterns do not fit."""
    INTERNAL_ERROR = "internal_error"
    """A bug in the parser (logged)."""
    NO_SPEECH = "no_speech"
    """Speech: nothing was said (or the recognizer heard nothing)."""
    OUT_OF_GRAMMAR = "out_of_grammar"
    """Speech: something was said, but no phrase of the grammar."""
    BAD_AUDIO = "bad_audio"
    """Speech: the audio could not be read."""
    TEACH_EMPTY = "teach_empty"
    TEACH_TOO_LONG = "teach_too_long"
    TEACH_NOT_WORDS = "teach_not_words"
    TEACH_RESERVED = "teach_reserved"
    TEACH_KNOWN = "teach_known"
    TEACH_BUILTIN = "teach_builtin"
    """Teaching refusals (``phrasebook.TEACH_REFUSALS`` glosses them)."""


class Magnitude(StrEnum):
    """The magnitude descriptor of a motion command (paper, eq. 1)."""

    VERY_SMALL = "very_small"
    DEFAULT = "default"
    MORE = "more"
    A_LOT = "a_lot"
    EXPLICIT = "explicit"
    """An explicit distance or angle ("two centimetres"); beyond the paper."""


MAGNITUDE_FACTORS: dict[Magnitude, float] = {
    Magnitude.VERY_SMALL: 0.1,
    Magnitude.DEFAULT: 0.3,
    Magnitude.MORE: 0.6,
    Magnitude.A_LOT: 0.9,
}
"""The paper's factors f; the grammar files carry the same numbers and are checked against them."""


@dataclass(frozen=True, slots=True)
class Command:
    """One primitive motion with its magnitude."""

    primitive: str
    """One of ``PRIMITIVES``."""
    magnitude: Magnitude = Magnitude.DEFAULT
    factor: float | None = 0.3
    """The paper's f (0.1/0.3/0.6/0.9); None when the magnitude is explicit."""
    distance_m: float | None = None
    """Metres for an explicit translation; None otherwise."""
    angle_deg: float | None = None
    """Degrees for an explicit rotation ("rotate left 45 degrees"); None otherwise."""

    def __post_init__(self) -> None:
        if self.primitive not in PRIMITIVES:
            raise ValueError(f"expected one of {PRIMITIVES}, actually: {self.primitive!r}")

    @property
    def is_translation(self) -> bool:
        return self.primitive in TRANSLATIONS

    @property
    def is_rotation(self) -> bool:
        return self.primitive in ROTATIONS

    def to_dict(self) -> dict[str, Any]:
        return {
            "primitive": self.primitive,
            "magnitude": self.magnitude.value,
            "factor": self.factor,
            "distance_m": self.distance_m,
            "angle_deg": self.angle_deg,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Command:
        return cls(
            primitive=data["primitive"],
            magnitude=Magnitude(data.get("magnitude", "default")),
            factor=data.get("factor"),
            distance_m=data.get("distance_m"),
            angle_deg=data.get("angle_deg"),
        )


@dataclass(frozen=True, slots=True)
class Meta:
    """A command about the dialogue rather than the arm."""

    name: MetaName
    """Which (a ``MetaName``; a string naming one is taken as it)."""
    argument: dict[str, str] | None = None
    """For ``teach``: ``{"phrase": "scoot", "meaning": "move left"}``."""

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "name", MetaName(self.name))
        except ValueError:
            raise ValueError(f"expected one of {META_NAMES}, actually: {self.name!r}") from None

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "argument": self.argument}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Meta:
        return cls(name=data["name"], argument=data.get("argument"))


@dataclass(frozen=True, slots=True)
class ParseResult:
    """The parser's verdict on one utterance."""

    text: str
    """The text as given (after decoding; invalid UTF-8 is replaced, never raised)."""
    kind: ParseKind
    """A ``ParseKind`` (a string naming one is taken as it)."""
    commands: tuple[Command, ...] = ()
    """Non-empty exactly when ``kind == "command"``."""
    meta: Meta | None = None
    """Set exactly when ``kind == "meta"``."""
    confidence: float = 0.0
    """0..1: how well the text matched the grammar (the weakest part of a compound)."""
    suggestions: tuple[str, ...] = ()
    """For a rejection, the three closest canonical commands, best first."""
    reason: Rejection | None = None
    """For a rejection, why (a ``Rejection``; a string naming one is taken as it)."""
    subject: str | None = None
    """For ``unknown_object``, the thing named ("fork")."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", ParseKind(self.kind))
        if self.reason is not None:
            object.__setattr__(self, "reason", Rejection(self.reason))

    @property
    def accepted(self) -> bool:
        return self.kind is not ParseKind.REJECTED

    @property
    def meta_name(self) -> MetaName | None:
        """The meta command's name, None for a motion or a rejection."""
        return self.meta.name if self.kind is ParseKind.META and self.meta is not None else None

    @property
    def is_stop(self) -> bool:
        """The stop command, which every front end and the dialogue honour before anything."""
        return self.meta_name is MetaName.STOP

    def to_dict(self) -> dict[str, Any]:
        extra = {} if self.subject is None else {"subject": self.subject}
        return {
            "text": self.text,
            "kind": self.kind,
            "commands": [c.to_dict() for c in self.commands],
            "meta": None if self.meta is None else self.meta.name,
            "meta_argument": None if self.meta is None else self.meta.argument,
            "confidence": round(self.confidence, 4),
            "suggestions": list(self.suggestions),
            "reason": self.reason,
            **extra,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ParseResult:
        meta = None
        if data.get("meta"):
            meta = Meta(name=data["meta"], argument=data.get("meta_argument"))
        return cls(
            text=data["text"],
            kind=data["kind"],
            commands=tuple(Command.from_dict(c) for c in data.get("commands", [])),
            meta=meta,
            confidence=float(data.get("confidence", 0.0)),
            suggestions=tuple(data.get("suggestions", [])),
            reason=data.get("reason"),
            subject=data.get("subject"),
        )
