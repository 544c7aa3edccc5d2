"""A user's own phrases ("when I say scoot, I mean move left"), kept per user across restarts.

Each user's phrases live in ``<folder>/<user-slug>/phrases.json`` (by default in the user's data
folder, ``$XDG_DATA_HOME/grasp-assistant/users``) (``{"v": 1, "user": ...,
"phrases": {phrase: meaning}}``), rewritten atomically on every change (a temporary file, then
``os.replace``), so a crash leaves the old book or the new one, never half of either. A taught
phrase is checked against the grammar before it is kept: its meaning must parse to a command or
meta command, it may not already mean something, and it can never shadow "stop".
"""

from __future__ import annotations

import json
import logging
import os
import re
import tempfile
from pathlib import Path
from typing import Any, Protocol

from assistant import paths
from assistant.errors import ConfigError
from assistant.language.normalize import spoken, words
from assistant.language.types import Meta, MetaName, ParseKind, ParseResult
from assistant.paths import user_slug

_LOGGER = logging.getLogger(__name__)

SCHEMA_VERSION = 1
MAX_PHRASE_WORDS = 6
"""A taught phrase is a nickname for a command, not a sentence."""

TEACH_REFUSALS: dict[str, str] = {
    "teach_empty": "the phrase has no words",
    "teach_too_long": f"the phrase has more than {MAX_PHRASE_WORDS} words",
    "teach_not_words": "the phrase holds digits or symbols, which cannot be said",
    "teach_reserved": "the phrase is or contains a stop word; stop always means stop",
    "teach_known": "the phrase already means something in the grammar",
    "teach_builtin": "the phrase holds a word of the built-in grammar, which it would hijack",
    "teach_meaning_unknown": "the meaning is not a command or meta command",
}
"""Reason codes of a refused ``teach``, with a gloss for logs (words live in the dialogue)."""

_WORD_RE = re.compile(r"^[a-z']+$")


class _Parser(Protocol):
    def parse(self, text: str | bytes, *, use_phrasebook: bool = True) -> ParseResult: ...

    def command_words(self, phrase: str) -> list[str]: ...


class PhraseBook:
    """One user's taught phrases; build with ``PhraseBook.load``."""

    def __init__(self, user: str, path: Path, phrases: dict[str, str] | None = None):
        self.user = user
        self.path = path
        self._phrases: dict[str, str] = dict(phrases or {})
        self.version = 0
        """Bumped on every change, so a parser knows to re-read the book."""

    @classmethod
    def load(cls, user: str, folder: Path | None = None) -> PhraseBook:
        """The phrase book of ``user`` under ``folder``; empty if the user has taught nothing.

        ``folder`` None is the user's data folder (``paths.default_users_dir``); a user who has
        no book there yet but one in the old place (``recordings/users``) gets that one's
        phrases, kept from then on in the new place.

        Raises:
            ValueError: for a user name with no letters or digits.
            ConfigError: the file exists but is not a phrase book (it is left untouched).
        """
        root = paths.default_users_dir() if folder is None else Path(folder)
        path = root / user_slug(user) / "phrases.json"
        if path.exists():
            return cls(user, path, cls._read(user, path))
        legacy = paths.USERS_DIR / user_slug(user) / "phrases.json"
        if folder is None and legacy.exists():
            return cls(user, path, cls._read(user, legacy))
        return cls(user, path)

    @staticmethod
    def _read(user: str, path: Path) -> dict[str, str]:
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
            raise ConfigError(
                f"cannot read the phrase book ({e}); fix or delete the file", key=str(path)
            ) from e
        phrases = data.get("phrases") if isinstance(data, dict) else None
        if not isinstance(phrases, dict) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in phrases.items()
        ):
            raise ConfigError(
                'not a phrase book: expected {"phrases": {phrase: meaning}}; fix or delete it',
                key=str(path),
            )
        _LOGGER.info("loaded %d taught phrases for %r from %s", len(phrases), user, path)
        return {spoken(k): v for k, v in phrases.items() if spoken(k)}

    def phrases(self) -> dict[str, str]:
        """Taught phrase → its meaning, both in spoken lower-case words."""
        return dict(self._phrases)

    def teach(self, phrase: str, meaning: str, parser: _Parser) -> ParseResult:
        """Learn that ``phrase`` means ``meaning``, if it may; keep it on disk at once.

        Args:
            phrase: the user's words ("scoot").
            meaning: what they stand for; must parse to a command or meta command.
            parser: the ``CommandParser`` to check both against (its grammar alone is used).

        Returns:
            ``Meta(MetaName.TEACH)`` with the phrase and meaning on success; otherwise a rejection
            whose ``reason`` is one of ``TEACH_REFUSALS``.
        """
        said = words(phrase)
        text = f"when I say {phrase} I mean {meaning}"
        refusal = self._refusal(said, parser)
        if refusal is not None:
            return ParseResult(text=text, kind=ParseKind.REJECTED, reason=refusal)
        meant = parser.parse(meaning, use_phrasebook=False)
        if not meant.accepted or (meant.meta is not None and meant.meta.name is MetaName.TEACH):
            return ParseResult(
                text=text,
                kind=ParseKind.REJECTED,
                reason="teach_meaning_unknown",
                suggestions=meant.suggestions,
            )
        key, value = " ".join(said), spoken(meaning)
        self._phrases[key] = value
        self.version += 1
        self._save()
        _LOGGER.info("%r taught %r = %r", self.user, key, value)
        argument = {"phrase": key, "meaning": value}
        return ParseResult(
            text=text,
            kind=ParseKind.META,
            meta=Meta(MetaName.TEACH, argument=argument),
            confidence=1.0,
        )

    def forget(self, phrase: str) -> bool:
        """Forget a taught phrase; True if it was there."""
        key = spoken(phrase)
        if key not in self._phrases:
            return False
        del self._phrases[key]
        self.version += 1
        self._save()
        return True

    def _refusal(self, said: list[str], parser: _Parser) -> str | None:
        if not said:
            return "teach_empty"
        if len(said) > MAX_PHRASE_WORDS:
            return "teach_too_long"
        if not all(_WORD_RE.match(w) for w in said):
            return "teach_not_words"
        known = parser.parse(" ".join(said), use_phrasebook=False)
        if known.meta is not None and known.meta.name is MetaName.STOP:
            return "teach_reserved"
        if known.accepted:
            return "teach_known"
        if parser.command_words(" ".join(said)):
            return "teach_builtin"
        return None

    def _save(self) -> None:
        """Write the book atomically: a temporary file beside it, then ``os.replace``."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        record: dict[str, Any] = {"v": SCHEMA_VERSION, "user": self.user, "phrases": self._phrases}
        fd, tmp = tempfile.mkstemp(prefix=".phrases-", suffix=".tmp", dir=self.path.parent)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(record, f, indent=2, sort_keys=True, ensure_ascii=False)
                f.write("\n")
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
