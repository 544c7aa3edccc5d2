"""The learner panel: the predicted next command (Tab accepts it), the stage, the autonomy."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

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
AUTONOMY_SAID: dict[str, str] = {
    "announce_autonomous": "moving",
    "offer_autonomous": "offered",
    "declined": "declined",
}
"""What the panel says of the learner's own move (``autonomy``) after each of these messages."""


class LearnerPanel(Widget):
    """The learner's guess of the next command, the grasp stage it judged, and its own moves.

    Args:
        mode: ``off``, ``offline`` or ``online`` (``off``: the panel says how to turn it on).
    """

    DEFAULT_CSS = """
    LearnerPanel {
        border: round $primary; height: 4; padding: 0 1;
        text-wrap: nowrap; text-overflow: ellipsis;
    }
    """

    mode: reactive[str] = reactive("off")
    """``off``, ``offline`` or ``online``."""
    prediction: reactive[str | None] = reactive(None)
    """The predicted next primitive, while it stands (Tab says it)."""
    probability: reactive[float] = reactive(0.0)
    """The prediction's probability, 0 to 1."""
    stage: reactive[str | None] = reactive(None)
    """The grasp stage last judged (``STAGE_NAMES``'s keys): it stands until the next one."""
    stage_probability: reactive[float] = reactive(0.0)
    """The stage's probability, 0 to 1."""
    autonomy: reactive[str] = reactive("idle")
    """idle, announced, offered, moving, stopped, declined, done or refused."""
    no_stage: reactive[str] = reactive("stage not known yet")
    """What the stage line says before a stage is judged (``explain``)."""

    def __init__(self, mode: str, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.border_title = "Learner"
        self.set_reactive(LearnerPanel.mode, mode)

    def explain(self, engine: IntentEngine) -> None:
        """Say what the stage waits for, from the engine's settings."""
        if not engine.filtered:
            self.no_stage = f"stage after {engine.test_window} commands"
        elif engine.filter_on == "right":
            self.no_stage = "stage: needs right guess"
        else:
            self.no_stage = "stage: needs sure guess"

    def render(self) -> Text:
        text = Text(no_wrap=True, overflow="ellipsis")
        if self.mode == "off":
            text.append("off (--learner offline)", style="dim")
            return text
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
        return text
