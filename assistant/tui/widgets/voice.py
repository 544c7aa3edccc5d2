"""The voice panel: listening state, a live level meter, the noise warning, push-to-talk."""

from __future__ import annotations

from rich.text import Text
from textual.widgets import Static

METER_CELLS = 10
METER_FLOOR_DB = -60.0
"""The meter's empty end; full scale (0 dBFS) is its full end."""


class VoicePanel(Static):
    DEFAULT_CSS = """
    VoicePanel {
        border: round $primary; height: 4; padding: 0 1;
        text-wrap: nowrap; text-overflow: ellipsis;
    }
    """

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
        self.state = "starting" if enabled else "off"
        self.detail = ""
        self.enabled = enabled
        self.hint = hint
        """Shown when not listening: how to listen, or why the app cannot."""
        self.level_db = -100.0
        self.loudest_db = -100.0
        """The loudest level shown so far (what the tests read)."""
        self.warning = ""
        self.push_to_talk = push_to_talk
        self.states: list[str] = [self.state]
        """Every state shown, in order (what the tests read)."""
        self._filled = 0
        """Meter cells last painted."""
        self._paint()

    def listening(self, state: str, detail: str = "") -> None:
        if state != self.state:
            self.states.append(state)
        self.state = state
        if detail:
            self.detail = detail
        self._paint()

    def level(self, db: float) -> None:
        self.level_db = db
        self.loudest_db = max(self.loudest_db, db)
        if self._cells() != self._filled:  # a quiet room changes nothing on the screen
            self._paint()

    def _cells(self) -> int:
        """How many of the meter's cells the level fills."""
        span = (self.level_db - METER_FLOOR_DB) / -METER_FLOOR_DB
        return round(max(0.0, min(1.0, span)) * METER_CELLS)

    def warn(self, text: str) -> None:
        self.warning = text
        self._paint()

    def _paint(self) -> None:
        text = Text(no_wrap=True, overflow="ellipsis")
        style = {"hearing": "bold green", "deciding": "bold yellow", "listening": "green"}.get(
            self.state, "dim"
        )
        text.append(self.state, style=style)
        self._filled = filled = self._cells()
        if self.state != "off":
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
        self.update(text)
