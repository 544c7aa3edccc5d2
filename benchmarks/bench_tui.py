"""The full-screen app's responsiveness (issue 17's targets), measured on the real parts.

- typed command → motion starts (median ≤ 50 ms): from the Enter key reaching the app (Pilot)
  to the arm's ``execute`` being called on the worker thread;
- stop key → arm halted (≤ 50 ms): from the Esc key to ``execute`` returning the stopped move;
- frame interval while the arm moves (≤ 100 ms): between the scene panel's redraws;
- spoken stop → arm halted (≤ 150 ms after the end of speech): a person saying "stay still"
  (a committed recording) played in real time through the microphone path while the arm moves;
  the arm halts when speech starts (anything said during a move may be a stop), so both the
  time from the speech's onset and from its end (``end_of_speech_at``, negative: before it) to
  ``execute`` returning the stopped move are given;
- launch → first frame (≤ 2 s): the console script in a fresh process on a pseudo-terminal,
  from the spawn to the scene panel's title on the screen;
- CPU of the idle app (≤ 5 % of a core): that process's CPU time over a few idle seconds,
  typed only, and listening to a quiet room (a recording of silence played in real time
  through the microphone path, as the app listens to a microphone by default).

The in-process figures run the app headless (``run_test``) around a real-time PyBullet arm, so
the worker thread competes with the UI as it does for a person.
"""

from __future__ import annotations

import asyncio
import fcntl
import itertools
import os
import pty
import select
import statistics
import struct
import subprocess
import sys
import tempfile
import termios
import time
from functools import partial
from pathlib import Path

import numpy as np
import soundfile as sf
from textual.widgets import Input

from assistant import paths
from assistant.app import build_assistant, session_pipeline
from assistant.config import Config, SpeechConfig
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.robot.scene import load_scene
from assistant.tui.app import GraspApp
from assistant.tui.voice_feed import SpeechBegan, VoiceFeed
from assistant.tui.widgets import ScenePanel

IDLE_S = 5.0
"""How long the idle app's CPU is measured."""


class _TimedArm(PyBulletArm):
    """The real arm, noting when each ``execute`` starts and returns."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.starts: list[float] = []
        self.returned_at: list[float] = []
        """``time.monotonic()`` when each ``execute`` returned (the speech clock)."""
        self.calls: list[tuple[float, float, str | None]] = []
        """(started, returned, reason) of each finished ``execute``."""

    def execute(self, action):
        started = time.perf_counter()
        self.starts.append(started)
        result = super().execute(action)
        self.calls.append((started, time.perf_counter(), result.reason))
        self.returned_at.append(time.monotonic())
        return result


def _noting_frames(scene: ScenePanel) -> list[float]:
    """When ``scene`` draws each frame from now on (``time.perf_counter``, as each is drawn)."""
    drawn: list[float] = []
    render = scene.render

    def noted():
        frame = render()
        drawn.append(time.perf_counter())
        return frame

    scene.render = noted  # type: ignore[method-assign]
    return drawn


async def _until(pilot, condition, timeout: float = 20.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            lines = pilot.app.query_one("#transcript").lines_written[-6:]
            raise TimeoutError(f"the app did not get there: {lines}")
        await pilot.pause(0.005)


async def _in_app(repeats: int) -> dict[str, list[float]]:
    arm = _TimedArm(seed=0, realtime=True)
    assistant = build_assistant(Config.of(seed=0, record=False, learner="off"), robot=arm)
    app = GraspApp(
        assistant,
        object_name="spoon",
        object_urdf=load_scene().object("spoon").urdf,
    )
    start_ms: list[float] = []
    stop_ms: list[float] = []
    frame_ms: list[float] = []
    try:
        async with app.run_test(size=(80, 24)) as pilot:
            command = app.query_one("#command", Input)
            frames = _noting_frames(app.query_one(ScenePanel))
            for i in range(repeats):
                # 15 cm at 0.15 m/s: long enough to draw frames and to stop midway
                line = (
                    "move left fifteen centimetres"
                    if i % 2 == 0
                    else "move right fifteen centimetres"
                )
                command.value = line
                n = len(arm.calls)
                pressed = time.perf_counter()
                # A key as the terminal delivers it: Pilot.press waits for the CPU to be idle
                # after each key, which with the physics running is when the move has ended.
                app.simulate_key("enter")
                await _until(pilot, lambda n=n: assistant.moving or len(arm.calls) > n)
                started = time.perf_counter()
                await pilot.pause(0.3)  # let it draw frames while moving
                drawn = [t for t in frames if t >= started]
                frame_ms += [(b - a) * 1000 for a, b in itertools.pairwise(drawn)]
                stop_pressed = time.perf_counter()
                still_moving = assistant.moving
                if still_moving:
                    app.simulate_key("escape")
                await _until(pilot, lambda: not app.busy)
                call_start, call_end = arm.starts[n], arm.calls[n][1]
                start_ms.append((call_start - pressed) * 1000)
                if still_moving and arm.calls[n][2] == "stopped":
                    stop_ms.append((call_end - stop_pressed) * 1000)
    finally:
        assistant.finish("quit")
        arm.close()
    return {"start": start_ms, "stop": stop_ms, "frame": frame_ms}


STOP_CLIP = paths.FIXTURES_DIR / "cmd-052-tune-clean.flac"
""""stay still" (a stop), 0.6 s after the start of the file (recordings/fixtures/manifest.json)."""


_POCKETSPHINX = SpeechConfig(engine="pocketsphinx")
"""The spoken stop's recognizer."""


class _NotedFeed(VoiceFeed):
    """The real voice feed, noting when speech began (the pipeline's ``SpeechStarted``)."""

    began: list[float]

    def run(self, emit) -> None:
        self.began = []

        def noting(event) -> None:
            if isinstance(event, SpeechBegan):
                self.began.append(event.at)
            emit(event)

        super().run(noting)


async def _spoken_stop() -> tuple[float, float] | None:
    """(ms from the start of a spoken stop to the arm halted, ms from its end), or None if
    the arm was not stopped by it."""
    arm = _TimedArm(seed=0, realtime=True, linear_speed_m_s=0.05)  # a 3 s move
    assistant = build_assistant(Config.of(seed=0, record=False, learner="off"), robot=arm)
    app = GraspApp(
        assistant,
        object_name="spoon",
        object_urdf=load_scene().object("spoon").urdf,
        voice=lambda a: _NotedFeed(str(STOP_CLIP), partial(session_pipeline, a, _POCKETSPHINX)),
    )
    heard: list = []
    submit = app.submit

    def noting(item) -> None:
        if hasattr(item, "utterance"):
            heard.append(item)
        submit(item)

    app.submit = noting  # type: ignore[method-assign]
    try:
        async with app.run_test(size=(80, 24)) as pilot:
            app.query_one("#command", Input).value = "move left a lot"
            await pilot.press("enter")
            await _until(pilot, lambda: bool(heard) and not app.busy, timeout=30)
    finally:
        assistant.finish("quit")
        arm.close()
    voice = app.voice
    if not arm.calls or arm.calls[0][2] != "stopped" or not heard or not voice.began:
        return None
    halted = arm.returned_at[0]
    return (halted - voice.began[0]) * 1000, (halted - heard[0].utterance.end_of_speech_at) * 1000


def _cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _launch(home: Path, *listen: str) -> tuple[float, float]:
    """(seconds from spawn to the first frame, idle CPU share of one core), typed only or
    with ``run``'s options ``listen`` (``--speech FILE``: listening to a quiet room)."""
    script = Path(sys.executable).with_name("grasp-assistant")
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    os.set_blocking(master, False)
    started = time.perf_counter()
    args = ["run", "--object", "spoon", "--no-record", "--no-voice-out", "--user", "b"]
    proc = subprocess.Popen(
        [str(script), *args, *(listen or ["--typed"])],
        stdin=slave,
        stdout=slave,
        stderr=slave,  # Textual draws on stderr
        cwd=home,
        env={**os.environ, "TERM": "xterm-256color", "COLUMNS": "80", "LINES": "24"},
    )
    os.close(slave)
    seen = b""
    first = float("nan")
    deadline = time.monotonic() + 30
    try:
        while time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 0.05)
            if ready:
                try:
                    seen += os.read(master, 65536)
                except OSError:
                    break
            if b"Scene" in seen and first != first:
                first = time.perf_counter() - started
            if b"Grasp the spoon" in seen:  # the session is built: from here on it idles
                break
        time.sleep(2.0)
        _drain(master)
        cpu0, t0 = _cpu_s(proc.pid), time.perf_counter()
        end = t0 + IDLE_S
        while time.perf_counter() < end:
            _drain(master)
            time.sleep(0.1)
        idle = (_cpu_s(proc.pid) - cpu0) / (time.perf_counter() - t0)
        os.write(master, b"\x03")  # Ctrl-C: quits the idle app
        proc.wait(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        os.close(master)
    return first, idle


def _drain(fd: int) -> None:
    while True:
        try:
            if not os.read(fd, 65536):
                return
        except (BlockingIOError, OSError):
            return


def run(quick: bool = False) -> dict[str, object]:
    repeats = 4 if quick else 12
    figures = asyncio.run(_in_app(repeats))
    spoken = [asyncio.run(_spoken_stop()) for _ in range(2 if quick else 5)]
    onset_ms = [x[0] for x in spoken if x is not None]
    end_ms = [x[1] for x in spoken if x is not None]
    launches, listening = [], []
    with tempfile.TemporaryDirectory() as home:
        for _ in range(2 if quick else 4):
            launches.append(_launch(Path(home)))
        room = Path(home) / "quiet-room.wav"
        sf.write(room, np.zeros(16_000 * (3 * int(IDLE_S) + 30), np.int16), 16_000)
        for _ in range(1 if quick else 2):
            listening.append(_launch(Path(home), "--speech", str(room))[1])
    frames = figures["frame"]
    return {
        "typed_to_motion_median_ms": statistics.median(figures["start"]),
        "typed_to_motion_max_ms": max(figures["start"]),
        "stop_key_to_halted_median_ms": statistics.median(figures["stop"]),
        "stop_key_to_halted_max_ms": max(figures["stop"]),
        "stops_measured": len(figures["stop"]),
        "speech_onset_to_halted_median_ms": statistics.median(onset_ms) if onset_ms else None,
        "speech_onset_to_halted_max_ms": max(onset_ms) if onset_ms else None,
        "spoken_stop_end_to_halted_median_ms": statistics.median(end_ms) if end_ms else None,
        "spoken_stops_missed": len(spoken) - len(onset_ms),
        "frame_interval_moving_median_ms": statistics.median(frames),
        "frame_interval_moving_p95_ms": statistics.quantiles(frames, n=20)[-1],
        "frames_measured": len(frames),
        "launch_to_first_frame_median_s": statistics.median(x for x, _ in launches),
        "launch_to_first_frame_max_s": max(x for x, _ in launches),
        "idle_cpu_percent_of_a_core": 100 * statistics.median(y for _, y in launches),
        "idle_listening_cpu_percent_of_a_core": 100 * statistics.median(listening),
    }
