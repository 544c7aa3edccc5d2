"""Open a PyBullet client of our own: headless or windowed, quietly, with clear failures.

PyBullet prints a banner on import and on connect straight to the C-level stdout/stderr, which
would corrupt the TUI and ``--json`` outputs; a GUI connection without a display can abort the
process. Both are handled here, before any simulator exists.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from collections.abc import Iterator
from typing import Any

from assistant.errors import SimulationError

_LOGGER = logging.getLogger(__name__)


@contextlib.contextmanager
def _quiet_stdio() -> Iterator[None]:
    """Silence PyBullet's C-level banner ("pybullet build time", "argv[0]=") on fds 1 and 2.

    The TUI and ``--json`` outputs own the terminal; the banner would corrupt them.
    """
    try:
        sys.stdout.flush()
        sys.stderr.flush()
        saved = (os.dup(1), os.dup(2))
    except (OSError, ValueError):
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
            yield
    finally:
        _flush_c_stdio()
        for fd, copy in zip((1, 2), saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)


def _flush_c_stdio() -> None:
    """Flush C's stdout buffer so the banner lands in /dev/null, not later on the terminal."""
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


def connect(gui: bool) -> Any:
    """A new ``BulletClient``: DIRECT (headless) or GUI, quietly, or a ``SimulationError``."""
    with _quiet_stdio():
        import pybullet
        from pybullet_utils import bullet_client

        return _open_client(pybullet, bullet_client, gui)


def _open_client(pybullet: Any, bullet_client: Any, gui: bool) -> Any:
    # Without a display PyBullet's X11 window aborts the whole process: check first.
    if gui:
        if sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
        ):
            raise SimulationError(
                "--gui needs a display (DISPLAY is not set); run without --gui for headless mode"
            )
        mode = pybullet.GUI
    else:
        mode = pybullet.DIRECT
    try:
        client = bullet_client.BulletClient(connection_mode=mode)
    except pybullet.error as e:
        raise SimulationError(f"PyBullet could not start ({e}); try without --gui") from e
    if client._client < 0:
        raise SimulationError("PyBullet could not start a simulation; try without --gui")
    return client
