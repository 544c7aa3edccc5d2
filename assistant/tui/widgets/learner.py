"""The learner panel: the predicted next command (Tab accepts it), the stage, the autonomy."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.text import Text
from textual.widgets import Static

from assistant.dialogue.prompts import PRIMITIVE_NAMES

if TYPE_CHECKING:
    from assistant.learning.intent import IntentEngine

STAGE_NAMES: dict[str, str] = {
    "R": "orient",
    "T": "approach",
    "G": "grasp",
    "M": "mixed",
}
"""The paper's grasp stages (III-B) in words."""


class LearnerPanel(Static):
    DEFAULT_CSS = """
    LearnerPanel {
        border: round $primary; height: 4; padding: 0 1;
        text-wrap: nowrap; text-overflow: ellipsis;
    }
    """

    def __init__(self, mode: str, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.border_title = "Learner"
        self.mode = mode
        self.prediction: str | None = None
        """The predicted next primitive, while it stands (Tab says it)."""
        self.probability = 0.0
        self.stage: str | None = None
        self.stage_probability = 0.0
        self.autonomy = "idle"
        """idle, announced, offered, moving, stopped, declined, done or refused."""
        self.no_stage = "stage not known yet"
        self._paint()

    def explain(self, engine: IntentEngine) -> None:
        """Say what the stage waits for, from the engine's settings."""
        if not engine.filtered:
            self.no_stage = f"stage after {engine.test_window} commands"
        elif engine.filter_on == "right":
            self.no_stage = "stage: needs right guess"
        else:
            self.no_stage = "stage: needs sure guess"
        self._paint()

    def predicted(self, command: str | None, probability: float | None) -> None:
        self.prediction = command
        self.probability = probability or 0.0
        self._paint()

    def staged(self, stage: str | None, probability: float | None) -> None:
        if stage is not None:
            self.stage, self.stage_probability = stage, probability or 0.0
            self._paint()

    def autonomy_is(self, state: str) -> None:
        self.autonomy = state
        self._paint()

    def _paint(self) -> None:
        text = Text(no_wrap=True, overflow="ellipsis")
        if self.mode == "off":
            text.append("off (--learner offline)", style="dim")
            self.update(text)
            return
        if self.prediction is not None:
            name = PRIMITIVE_NAMES.get(self.prediction, self.prediction)
            text.append(f"{name} {self.probability * 100:.0f}%", style="bold cyan")
            text.append(" Tab", style="dim")
        else:
            text.append("no guess yet", style="dim")
        text.append("\n")
        if self.stage is not None:
            name = STAGE_NAMES.get(self.stage, self.stage)
            text.append(f"{name} {self.stage_probability * 100:.0f}%")
        else:
            text.append(self.no_stage, style="dim")
        if self.autonomy != "idle":
            style = "bold magenta" if self.autonomy in ("offered", "moving") else "dim"
            text.append(f" · auto {self.autonomy}", style=style)
        self.update(text)
