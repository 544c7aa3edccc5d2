"""Text → commands: the grammar, the fuzzy parser, and phrases users teach."""

from __future__ import annotations

from assistant.language.types import Command, Magnitude, Meta, ParseResult

__all__ = ["Command", "Magnitude", "Meta", "ParseResult"]
