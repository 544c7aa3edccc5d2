"""What the command parser produces: the stage boundary between language and dialogue.

A parsed utterance is a ``ParseResult`` of one of three kinds: ``command`` (one or more motion
``Command``s, e.g. "move down and left a little" is two), ``meta`` (stop, undo, yes, no, repeat,
help, quit, or teaching a phrase), or ``rejected`` (nothing was executed; the closest commands are
offered as suggestions). Every type has ``to_dict``/``from_dict`` so sessions can replay them.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Literal

PRIMITIVES: tuple[str, ...] = ("L", "R", "F", "B", "U", "D", "RL", "RR", "TU", "TD", "O", "C")
"""The twelve primitive commands (DESIGN.md, "The command language")."""

TRANSLATIONS: frozenset[str] = frozenset({"L", "R", "F", "B", "U", "D"})
ROTATIONS: frozenset[str] = frozenset({"RL", "RR", "TU", "TD"})
GRIPPER: frozenset[str] = frozenset({"O", "C"})

META_NAMES: tuple[str, ...] = (
    "stop",
    "undo",
    "yes",
    "no",
    "repeat",
    "help",
    "quit",
    "teach",
    "forget",
)
"""Meta commands; ``teach`` carries the taught phrase and its meaning in ``Meta.argument``,
``forget`` the phrase."""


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

    name: str
    """One of ``META_NAMES``."""
    argument: dict[str, str] | None = None
    """For ``teach``: ``{"phrase": "scoot", "meaning": "move left"}``."""

    def __post_init__(self) -> None:
        if self.name not in META_NAMES:
            raise ValueError(f"expected one of {META_NAMES}, actually: {self.name!r}")

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "argument": self.argument}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Meta:
        return cls(name=data["name"], argument=data.get("argument"))


Kind = Literal["command", "meta", "rejected"]


@dataclass(frozen=True, slots=True)
class ParseResult:
    """The parser's verdict on one utterance."""

    text: str
    """The text as given (after decoding; invalid UTF-8 is replaced, never raised)."""
    kind: Kind
    commands: tuple[Command, ...] = ()
    """Non-empty exactly when ``kind == "command"``."""
    meta: Meta | None = None
    """Set exactly when ``kind == "meta"``."""
    confidence: float = 0.0
    """0..1: how well the text matched the grammar (the weakest part of a compound)."""
    suggestions: tuple[str, ...] = ()
    """For a rejection, the three closest canonical commands, best first."""
    reason: str | None = None
    """For a rejection, why: ``empty``, ``too_long``, ``no_match``, ``low_confidence``..."""
    subject: str | None = None
    """For ``unknown_object``, the thing named ("fork")."""

    @property
    def accepted(self) -> bool:
        return self.kind != "rejected"

    @property
    def is_stop(self) -> bool:
        """The stop command, which every front end and the dialogue honour before anything."""
        return self.kind == "meta" and self.meta is not None and self.meta.name == "stop"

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
