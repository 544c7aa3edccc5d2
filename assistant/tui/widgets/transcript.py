"""The transcript: what was heard (n-best and confidence for speech), how it was understood,
and what came of it — the result, or the refusal with its reason."""

from __future__ import annotations

from typing import Any

from rich.text import Text
from textual import events
from textual.widgets import RichLog

from assistant.dialogue.prompts import PRIMITIVE_NAMES
from assistant.dialogue.screen_words import render_app
from assistant.language.types import ParseKind
from assistant.tui.status import MESSAGE_STYLES

NBEST_SHOWN = 3
ECHO_CHARS = 200
"""A pasted page is echoed by its start: the transcript is for what was said, and the parser
refuses anything past 500 characters anyway."""
MAGNITUDE_WORDS: dict[str, str] = {"very_small": "a little", "more": "more", "a_lot": "a lot"}
"""How each magnitude is shown (the default says nothing)."""


class Transcript(RichLog):
    DEFAULT_CSS = """
    Transcript { border: round $primary; height: 1fr; scrollbar-size-vertical: 1; }
    """

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id, wrap=True, markup=False, highlight=False, min_width=20)
        self.border_title = "Transcript"
        self.lines_written: list[str] = []
        """Every line, as plain text (what tests and the benchmark read)."""

    def on_resize(self, event: events.Resize) -> None:
        """The lines wrap anew at a new width; the latest stay in sight."""
        self.call_after_refresh(self.scroll_end, animate=False)

    def _add(self, text: Text) -> None:
        self.lines_written.append(text.plain)
        self.write(text)

    def typed(self, line: str) -> None:
        shown = line if len(line) <= ECHO_CHARS else line[:ECHO_CHARS] + "…"
        self._add(Text.assemble(("> ", "bold"), (shown, "bold")))

    def heard(self, heard: Any, *, ignored: bool = False) -> None:
        transcript = heard.transcript
        shown = heard.acted_on
        text = Text.assemble(("heard ", "dim"), (f'"{shown.text or "(nothing)"}"', "bold"))
        text.append(f" {shown.confidence:.2f}", style="dim")
        nbest = getattr(transcript, "nbest", ())
        others = [h for h in nbest if h != shown][: NBEST_SHOWN - 1]
        if others:
            alts = ", ".join(f"{h.text!r} {h.confidence:.2f}" for h in others)
            text.append(f" · or {alts}", style="dim")
        if ignored:
            text.append(" · " + render_app("ignored_own_voice"), style="dim italic")
        self._add(text)

    def understood(self, parse: Any) -> None:
        if parse.kind is ParseKind.COMMAND:
            parts = []
            for command in parse.commands:
                name = PRIMITIVE_NAMES.get(command.primitive, command.primitive)
                how = MAGNITUDE_WORDS.get(command.magnitude.value, "")
                if command.distance_m is not None:
                    how = f"{command.distance_m * 100:.1f} cm"
                elif command.angle_deg is not None:
                    how = f"{command.angle_deg:.0f}°"
                parts.append(f"{name} ({how})" if how else name)
            self._add(Text("  = " + ", then ".join(parts), style="dim"))
        elif parse.kind is ParseKind.META and parse.meta is not None:
            self._add(Text(f"  = {parse.meta.name}", style="dim"))

    def said(self, key: str, text: str) -> None:
        self._add(Text(text, style=MESSAGE_STYLES.get(key, "")))

    def note(self, text: str, style: str = "dim") -> None:
        self._add(Text(text, style=style))
