"""The scene panel: the table from above and from behind, redrawn from the latest snapshot."""

from __future__ import annotations

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from assistant.robot.views import GripperView, ObjectView
from assistant.tui.picture import top_and_front


class ScenePanel(Widget):
    """Draws the gripper and the objects at whatever size the panel has (it resizes live)."""

    DEFAULT_CSS = """
    ScenePanel { border: round $primary; border-title-color: $text; }
    """

    gripper: reactive[GripperView | None] = reactive(None)
    """The hand from the arm's latest snapshot (None: nothing is drawn yet)."""
    target: reactive[ObjectView | None] = reactive(None)
    """The object to grasp, where it is now."""
    others: reactive[tuple[ObjectView, ...]] = reactive(())
    """The other objects on the table."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.border_title = "Scene"

    def render(self) -> Text:
        if self.gripper is None or self.target is None:
            return Text("")
        width, height = self.content_size
        top, front = top_and_front(self.gripper, self.target, width, height, self.others)
        return Text("\n").join([top, front])
