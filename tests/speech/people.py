"""Where the tests find recordings of real people (``recordings/fixtures/real/``)."""

from __future__ import annotations

from pathlib import Path

from assistant import paths

PEOPLE = paths.FIXTURES_DIR / "real" / "speech-commands"
"""Real people saying command words (Speech Commands v0.01, CC BY 4.0; ATTRIBUTION.md there)."""


def person(word: str, n: int = 0) -> Path:
    """The ``n``-th recording of a real person saying ``word``."""
    return sorted((PEOPLE / word).glob("*.wav"))[n]
