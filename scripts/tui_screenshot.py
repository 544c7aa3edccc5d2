"""Regenerate the README's screenshot of the app: ``docs/tui.svg`` (80 × 24, mid-approach).

Drives the real app headless (Textual's ``run_test``) through the README's first lines for the
spoon, stopping with the fingers above the handle, and saves Textual's SVG of the screen.
"""

from __future__ import annotations

import asyncio
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from textual.widgets import Input  # noqa: E402

from assistant.app import build_assistant  # noqa: E402
from assistant.config import Config  # noqa: E402
from assistant.robot.scene import load_scene  # noqa: E402
from assistant.tui.app import GraspApp  # noqa: E402

LINES = (
    "tilt down", "tilt down a little", "tilt down a little", "rotate left more",
    "move left seventeen centimetres", "move forward five centimetres",
    "move down ten centimetres",
)  # fmt: skip


async def main(out: Path) -> None:
    assistant = build_assistant(Config.of(object_name="spoon", seed=0, record=False, learner="off"))
    app = GraspApp(assistant, object_name="spoon", object_urdf=load_scene().object("spoon").urdf)
    try:
        async with app.run_test(size=(80, 24)) as pilot:
            command = app.query_one("#command", Input)
            command.cursor_blink = False
            for line in LINES:
                command.value = line
                await pilot.press("enter")
                deadline = time.monotonic() + 20
                while app.busy and time.monotonic() < deadline:
                    await pilot.pause(0.05)
            await pilot.pause(0.2)
            app.save_screenshot(filename=out.name, path=str(out.parent))
    finally:
        assistant.finish("quit")
        assistant.robot.close()


if __name__ == "__main__":
    asyncio.run(main(ROOT / "docs" / "tui.svg"))
