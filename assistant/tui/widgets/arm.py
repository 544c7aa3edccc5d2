"""The arm panel: pose, opening, what it holds, where the object is, and the grasp guidance."""

from __future__ import annotations

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from assistant.dialogue.hints import render_guidance
from assistant.robot.guidance import Hint
from assistant.robot.types import RobotState
from assistant.robot.views import ObjectView


class ArmPanel(Widget):
    """Numbers on the user's axes first, then what to do about them, most pressing first."""

    DEFAULT_CSS = """
    ArmPanel { border: round $primary; height: auto; padding: 0 0 0 1; }
    """

    state: reactive[RobotState | None] = reactive(None, layout=True)
    """The arm's latest snapshot (None: nothing is shown yet)."""
    target: reactive[ObjectView | None] = reactive(None, layout=True)
    """The object to grasp, where it is now."""
    hints: reactive[tuple[Hint, ...]] = reactive((), layout=True)
    """The grasp guidance, most pressing first (one line each: the panel's height follows)."""

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.border_title = "Arm"

    def render(self) -> Text:
        state, obj = self.state, self.target
        if state is None or obj is None:
            return Text("")
        x, y, z = (v * 100 for v in state.tool_xyz)
        text = Text(no_wrap=False)
        text.append(f"x {x:.1f} y {y:.1f} z {z:.1f} cm pitch {state.pitch_deg:.0f}° ")
        text.append(f"roll {state.roll_deg:.0f}°\n")
        held = state.holding or "nothing"
        text.append(f"open {state.opening_m * 100:.1f} cm · holding {held}\n")
        offsets = []
        for pos, neg, delta in (
            ("ahead", "behind", obj.xyz[0] - state.tool_xyz[0]),
            ("left", "right", obj.xyz[1] - state.tool_xyz[1]),
            ("above", "below", obj.xyz[2] - state.tool_xyz[2]),
        ):
            if abs(delta) >= 0.005:
                offsets.append(f"{abs(delta) * 100:.1f} cm {pos if delta > 0 else neg}")
        text.append(f"{obj.name}: ", style="bold yellow")
        text.append(", ".join(offsets) if offsets else "right here")
        for hint in self.hints:
            style = "bold green" if hint.key in ("holding", "around", "roll_ok") else "bold"
            if hint.key in ("missed", "pad_on"):
                style = "bold red"
            text.append("\n▸ ", style=style)
            text.append(render_guidance(hint.key, hint.params), style=style)
        return text
