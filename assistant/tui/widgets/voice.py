"""The voice panel: listening state, a live level meter, the noise warning, push-to-talk."""

from __future__ import annotations

from rich.text import Text
from textual.reactive import reactive, var
from textual.widget import Widget

METER_CELLS = 10
METER_FLOOR_DB = -60.0
"""The meter's empty end; full scale (0 dBFS) is its full end."""


class VoicePanel(Widget):
    """What the voice feed is doing, and how loud the room is.

    Args:
        enabled: the app listens (else the panel shows ``hint``).
        hint: how to listen, or why the app cannot.
        push_to_talk: Ctrl+T starts and ends an utterance.
    """

    DEFAULT_CSS = """
    VoicePanel {
        border: round $primary; height: 4; padding: 0 1;
        text-wrap: nowrap; text-overflow: ellipsis;
    }
    """

    state: reactive[str] = reactive("off")
    """starting, listening, hearing, deciding or off (``voice_feed.ListeningChanged``)."""
    detail: reactive[str] = reactive("")
    """What the feed last said about its state (such as ``voice_feed.NO_SPEECH``)."""
    enabled: reactive[bool] = reactive(False)
    """The app listens."""
    hint: reactive[str] = reactive("--speech mic")
    """Shown when not listening: how to listen, or why the app cannot."""
    warning: reactive[str] = reactive("")
    """The noise warning, or empty."""
    push_to_talk: reactive[bool] = reactive(False)
    """Ctrl+T starts and ends an utterance (the panel says so)."""
    level_db: var[float] = var(-100.0)
    """The latest level, dBFS: it repaints nothing itself, ``cells`` does when it changes."""
    cells: reactive[int] = reactive(0)
    """How many of the meter's cells the level fills (a quiet room changes none: no repaint)."""

    def __init__(
        self,
        *,
        enabled: bool,
        hint: str = "--speech mic",
        push_to_talk: bool = False,
        id: str | None = None,
    ):
        super().__init__(id=id)
        self.border_title = "Voice"
        self.set_reactive(VoicePanel.state, "starting" if enabled else "off")
        self.set_reactive(VoicePanel.enabled, enabled)
        self.set_reactive(VoicePanel.hint, hint)
        self.set_reactive(VoicePanel.push_to_talk, push_to_talk)

    def watch_level_db(self, db: float) -> None:
        span = (db - METER_FLOOR_DB) / -METER_FLOOR_DB
        self.cells = round(max(0.0, min(1.0, span)) * METER_CELLS)

    def render(self) -> Text:
        text = Text(no_wrap=True, overflow="ellipsis")
        style = {"hearing": "bold green", "deciding": "bold yellow", "listening": "green"}.get(
            self.state, "dim"
        )
        text.append(self.state, style=style)
        if self.state != "off":
            filled = self.cells
            text.append(" ")
            text.append("█" * filled, style="green")
            text.append("░" * (METER_CELLS - filled), style="grey30")
        if self.detail:
            text.append(f" {self.detail}", style="dim")
        if self.push_to_talk:
            text.append(" · Ctrl+T talk", style="dim")
        text.append("\n")
        if self.warning:
            text.append(self.warning, style="yellow")
        elif not self.enabled:
            text.append(self.hint, style="dim")
        return text
