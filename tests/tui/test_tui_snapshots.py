"""Snapshots of the main screen (pytest-textual-snapshot).

After a deliberate change of the layout run ``pytest --snapshot-update``, then look at the SVGs
under ``__snapshots__/`` before committing them."""

from __future__ import annotations

import pytest
from textual.widgets import Input

from tests.tui.conftest import make_app


@pytest.fixture
def unlogged_app():
    app = make_app(None)  # no log: its path (with the time) would change every run
    yield app
    app.assistant.finish("quit")
    app.assistant.robot.close()


async def _steady(pilot) -> None:
    pilot.app.query_one("#command", Input).cursor_blink = False
    await pilot.pause()


@pytest.mark.parametrize("size", [(80, 24), (120, 40)], ids=["80x24", "120x40"])
def test_the_main_screen(snap_compare, unlogged_app, size):
    assert snap_compare(unlogged_app, terminal_size=size, run_before=_steady)
