"""The scene panel: the table from above and from behind, redrawn from the latest snapshot."""

from __future__ import annotations

import time
from collections import deque

from rich.text import Text
from textual.widget import Widget

from assistant.tui.geometry import GripperView, ObjectView
from assistant.tui.picture import top_and_front


class ScenePanel(Widget):
    """Draws ``show``'s gripper and objects at whatever size the panel has (it resizes live)."""

    DEFAULT_CSS = """
    ScenePanel { border: round $primary; border-title-color: $text; }
    """

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.border_title = "Scene"
        self._gripper: GripperView | None = None
        self._object: ObjectView | None = None
        self._others: tuple[ObjectView, ...] = ()
        self.frame_times: deque[float] = deque(maxlen=512)
        """When each frame was drawn (``time.perf_counter``), for the benchmark."""

    def show(
        self, gripper: GripperView, obj: ObjectView, others: tuple[ObjectView, ...] = ()
    ) -> None:
        self._gripper = gripper
        self._object = obj
        self._others = others
        self.refresh()

    def render(self) -> Text:
        if self._gripper is None or self._object is None:
            return Text("")
        width, height = self.content_size
        top, front = top_and_front(self._gripper, self._object, width, height, self._others)
        self.frame_times.append(time.perf_counter())
        return Text("\n").join([top, front])
