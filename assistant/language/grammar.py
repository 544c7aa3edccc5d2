"""The command grammar, read from ``grammar/*.toml``: what people say, as data, and its phrase list.

The files hold the twelve primitives and their phrasings, the magnitude words with their
factors, explicit amounts, meta commands, fillers and known mis-recognitions. ``load_grammar``
reads and checks them (a broken file is a ``GrammarError`` naming the file and line) and builds
two views of the same words: the parser's lexicon (word sequences → ``Lexeme``) and the finite
list of complete utterances that speech recognizers are constrained to (``Grammar.phrases``).

>>> g = load_grammar()
>>> g.canonical("D", Magnitude.VERY_SMALL)
'move down a little'
>>> "go lower a bit" in g.phrases()
True
"""

from __future__ import annotations

import logging
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from assistant import paths
from assistant.language.normalize import spoken
from assistant.language.types import (
    META_NAMES,
    PRIMITIVES,
    ROTATIONS,
    TRANSLATIONS,
    Command,
    Magnitude,
)

_LOGGER = logging.getLogger(__name__)

FILES: tuple[str, ...] = (
    "primitives.toml",
    "magnitudes.toml",
    "lexicon.toml",
    "amounts.toml",
    "meta.toml",
    "fillers.toml",
    "corrections.toml",
)
"""The grammar's files; every one must be present."""

MIN_PHRASINGS = 6
"""Each primitive needs at least this many phrasings (issue 2: what people actually say)."""

VERB_CLASSES: tuple[str, ...] = ("move", "rotate", "tilt")
DIRECTIONS: tuple[str, ...] = (
    "left",
    "right",
    "forward",
    "back",
    "up",
    "down",
    "clockwise",
    "counterclockwise",
)
PHRASE_RE = re.compile(r"^[a-z']+( [a-z']+)*$")
"""A spoken phrase: lower-case words (apostrophes inside), single spaces, no digits."""
_SAID_MAGNITUDES = (Magnitude.VERY_SMALL, Magnitude.MORE, Magnitude.A_LOT)


@dataclass(frozen=True, slots=True)
class Lexeme:
    """What a word or word sequence means to the parser.

    ``kind`` is one of: ``verb`` (value: verb class), ``dir`` (a direction), ``implied`` (value:
    ``(verb class, direction)``, "lower"), ``grip`` (O or C), ``mag`` (a ``Magnitude``), ``meta``
    (a meta name), ``conj``, ``neg``, ``num`` (a number), ``unit`` (value: ``("length"|"angle",
    size)``), ``unit_digits`` (a unit only after written digits, "10 in"), ``filler``,
    ``ambiguous`` (value: the readings), ``not_command``, ``taught`` (value: the meaning's
    lexemes).
    """

    kind: str
    value: Any = None


@dataclass(frozen=True, slots=True)
class PrimitiveSpec:
    """One primitive as the grammar files describe it."""

    code: str
    name: str
    canonical: str
    phrasings: tuple[str, ...]
    """Spoken phrasings; a "|" marks where a magnitude may go inside."""


@dataclass(frozen=True, slots=True)
class MagnitudeSpec:
    """One magnitude descriptor: its factor and how it is said."""

    magnitude: Magnitude
    factor: float
    suffix: tuple[str, ...]
    infix: tuple[str, ...]
    also: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class Grammar:
    """The loaded grammar: phrasings for speech and simulated users, a lexicon for the parser."""

    folder: Path
    primitives: dict[str, PrimitiveSpec]
    magnitudes: dict[Magnitude, MagnitudeSpec]
    meta: dict[str, tuple[str, ...]]
    """Meta name → its phrasings, canonical first."""
    teach_patterns: tuple[str, ...]
    forget_patterns: tuple[str, ...]
    entries: dict[tuple[str, ...], Lexeme]
    """The lexicon: a word sequence (fillers kept as written) → what it means."""
    aliases: dict[str, tuple[str, ...]]
    literal: frozenset[str]
    """Real words never fuzzily corrected into command words ("light")."""
    resolve: dict[str, dict[str, str]]
    """Verb class → direction → primitive code."""
    max_distance_m: float
    max_angle_deg: float
    spoken_distances: tuple[str, ...]
    spoken_angles: tuple[str, ...]
    refused_distances: tuple[str, ...] = ()
    refused_angles: tuple[str, ...] = ()
    """Spoken amounts beyond the caps (``refused_phrases``)."""

    # --- what people say -------------------------------------------------------------------

    def primitive_phrases(self, code: str) -> list[str]:
        """The phrasings of primitive ``code`` without a magnitude ("go lower", "drop down")."""
        return [plain_phrasing(p) for p in self._spec(code).phrasings]

    def magnitude_phrases(self, magnitude: Magnitude | str) -> list[str]:
        """How ``magnitude`` is said after a command, canonical first; ``[]`` for the default."""
        mag = Magnitude(magnitude)
        if mag is Magnitude.EXPLICIT:
            return list(self.spoken_distances + self.spoken_angles)
        return list(self.magnitudes[mag].suffix)

    def canonical(self, code: str, magnitude: Magnitude | str = Magnitude.DEFAULT) -> str:
        """The assistant's own words for a command, e.g. ``"move down a little"``.

        Raises:
            ValueError: for an unknown code, or the explicit magnitude (it needs an amount; use
                ``describe``).
        """
        mag = Magnitude(magnitude)
        if mag is Magnitude.EXPLICIT:
            raise ValueError("an explicit magnitude needs its amount; use Grammar.describe")
        base = self._spec(code).canonical
        said = self.magnitudes[mag].suffix
        return f"{base} {said[0]}" if said else base

    def describe(self, command: Command) -> str:
        """A command in words, explicit amounts included ("move down 2 cm", "rotate left 45°")."""
        if command.magnitude is not Magnitude.EXPLICIT:
            return self.canonical(command.primitive, command.magnitude)
        base = self._spec(command.primitive).canonical
        if command.distance_m is not None:
            return f"{base} {command.distance_m * 100:g} cm"
        if command.angle_deg is not None:
            return f"{base} {command.angle_deg:g} degrees"
        return base

    def meta_phrases(self, name: str) -> list[str]:
        """The phrasings of meta command ``name``, canonical first."""
        if name not in self.meta:
            raise ValueError(f"expected one of {sorted(self.meta)}, actually: {name!r}")
        return list(self.meta[name])

    def utterances(self, code: str, magnitude: Magnitude | str = Magnitude.DEFAULT) -> list[str]:
        """Every complete utterance in ``phrases()`` that says this command with this magnitude.

        Simulated users draw from these to say a command in varied words.
        """
        mag = Magnitude(magnitude)
        self._spec(code)
        return list(
            dict.fromkeys(t for c, m, t in self._command_phrases() if c == code and m is mag)
        )

    def phrases(self, extra: Iterable[str] = ()) -> list[str]:
        """Every complete utterance the grammar accepts, lower-case spoken words, deduplicated.

        Each primitive phrasing alone and with each magnitude phrasing (after it, and inside it
        where the phrasing allows), spoken explicit amounts after the first phrasings, every meta
        phrasing, then ``extra`` (a user's taught phrases). Finite, no digits: this is the list
        speech recognizers are constrained to.
        """
        out = [t for _, _, t in self._command_phrases()]
        for name in META_NAMES:
            out.extend(self.meta.get(name, ()))
        for phrase in extra:
            said = spoken(phrase)
            if said and PHRASE_RE.match(said):
                out.append(said)
        return list(dict.fromkeys(out))

    def refused_phrases(self) -> list[str]:
        """Phrases the parser refuses with a reason, for speech recognizers to listen for too.

        Amounts beyond the caps ("go forward ten metres") after the same phrasings as the spoken
        amounts of ``phrases``. A recognizer constrained to ``phrases`` alone hears such a
        command as the nearest amount it knows: a real recording of a person saying "go forward
        ten meters" was heard as "go forward ten millimetres" and would have moved the arm.
        Listening for them, it hears what was said, and the parser refuses it
        (``out_of_range``) with a message saying why.
        """
        out = [
            phrase
            for code in PRIMITIVES
            for phrase in self._amount_phrases(code, self.refused_distances, self.refused_angles)
        ]
        return list(dict.fromkeys(out))

    def vocabulary(self, extra: Iterable[str] = ()) -> set[str]:
        """Every word of ``phrases(extra)``."""
        return {w for p in self.phrases(extra) for w in p.split()}

    # --- internals -------------------------------------------------------------------------

    def _spec(self, code: str) -> PrimitiveSpec:
        try:
            return self.primitives[code]
        except KeyError:
            raise ValueError(f"expected one of {PRIMITIVES}, actually: {code!r}") from None

    def _command_phrases(self) -> Iterator[tuple[str, Magnitude, str]]:
        for code in PRIMITIVES:
            spec = self.primitives[code]
            for phrasing in spec.phrasings:
                base = plain_phrasing(phrasing)
                yield code, Magnitude.DEFAULT, base
                for mag in _SAID_MAGNITUDES:
                    mspec = self.magnitudes[mag]
                    for said in mspec.suffix:
                        yield code, mag, f"{base} {said}"
                    if "|" in phrasing:
                        for said in mspec.infix:
                            yield code, mag, plain_phrasing(phrasing.replace("|", f" {said} "))
            for phrase in self._amount_phrases(code, self.spoken_distances, self.spoken_angles):
                yield code, Magnitude.EXPLICIT, phrase

    def _amount_phrases(
        self, code: str, distances: tuple[str, ...], angles: tuple[str, ...]
    ) -> Iterator[str]:
        """Primitive ``code``'s first two phrasings, each followed by every amount of its kind
        (``distances`` for a translation, ``angles`` for a rotation, none for the gripper)."""
        amounts = distances if code in TRANSLATIONS else angles if code in ROTATIONS else ()
        for phrasing in self._spec(code).phrasings[:2]:
            for amount in amounts:
                yield f"{plain_phrasing(phrasing)} {amount}"


def plain_phrasing(phrasing: str) -> str:
    """A phrasing without its magnitude marker: "move | down" → "move down"."""
    return " ".join(phrasing.replace("|", " ").split())


def load_grammar(folder: Path = paths.GRAMMAR_DIR) -> Grammar:
    """Read and check the grammar in ``folder``.

    Raises:
        GrammarError: a file is missing, not TOML, or breaks a rule: a primitive with fewer than
            ``MIN_PHRASINGS`` phrasings, a factor that differs from ``MAGNITUDE_FACTORS``, a
            phrase that is not lower-case words, one phrase with two meanings.
    """
    from assistant.language.loader import load

    return load(Path(folder))
