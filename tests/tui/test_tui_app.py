"""The full-screen app driven by Textual's Pilot around a real session (PyBullet, parser)."""

from __future__ import annotations

import asyncio
import json
import time

import pytest
from rich.text import Text
from textual.widgets import Input

from assistant.dialogue.screen_words import render_app
from assistant.tui.widgets import ArmPanel, LearnerPanel, ScenePanel, Transcript


async def type_line(pilot, text: str) -> None:
    pilot.app.query_one("#command", Input).value = text
    await pilot.press("enter")


async def until(pilot, condition, timeout: float = 10.0) -> None:
    """Let the app run until ``condition()`` holds (fails the test after ``timeout`` s)."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        await pilot.pause(0.02)


async def until_now(condition, timeout: float = 30.0, why=lambda: "") -> None:
    """``until``, for a state that lasts only while the arm moves: it polls without waiting for
    the app to be idle (``pilot.pause`` does, and a busy machine redrawing a moving scene may be
    idle only once the move has ended). ``why()`` is said if it times out."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"timed out: {why()}"
        await asyncio.sleep(0.01)


def failures(app) -> list[str]:
    """The transcript's lines that say the handling of an input failed."""
    failed = render_app("failed", error="").rstrip()
    return [line for line in app.query_one(Transcript).lines_written if line.startswith(failed)]


def noting_frames(scene: ScenePanel) -> list[float]:
    """When ``scene`` draws each frame from now on (``time.perf_counter``)."""
    drawn: list[float] = []
    render = scene.render

    def noted() -> Text:
        frame = render()
        drawn.append(time.perf_counter())
        return frame

    scene.render = noted  # type: ignore[method-assign]
    return drawn


def log_events(app) -> list[dict]:
    path = app.assistant.writer.path
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_a_typed_command_moves_the_arm_and_updates_the_panels(app_factory):
    async def run() -> None:
        app = app_factory()
        async with app.run_test(size=(80, 24)) as pilot:
            arm = app.query_one(ArmPanel)
            before = app.assistant.robot.state()
            assert arm.hints[0].key == "tilt_down"
            frames = noting_frames(app.query_one(ScenePanel))
            await type_line(pilot, "tilt down")
            await until(
                pilot, lambda: "Done: tilt down." in app.query_one(Transcript).lines_written
            )
            await pilot.pause()
            after = app.assistant.robot.state()
            assert after.pitch_deg < before.pitch_deg - 20
            lines = app.query_one(Transcript).lines_written
            assert "> tilt down" in lines and "  = tilt down" in lines
            pitch = arm.hints[0].params["pitch_deg"]
            assert pitch == after.pitch_deg  # the panel shows the new pose
            assert frames  # the scene was redrawn
            assert failures(app) == []

    asyncio.run(run())


def test_a_small_window_keeps_the_words_and_says_where_the_scene_went(app_factory):
    """Tried in tmux at 60 x 18: the scene took the whole width and pushed the arm panel and the
    transcript off the screen, so nothing said what happened; then the arm panel cut its last
    hint, the move to say."""

    async def run() -> None:
        app = app_factory()
        async with app.run_test(size=(60, 18)) as pilot:
            await pilot.pause()
            assert not app.query_one(ScenePanel).display
            assert not app.query_one("#status").display
            transcript = app.query_one(Transcript)
            for panel in (app.query_one(ArmPanel), transcript):
                region = panel.region
                assert region.width > 0 and region.right <= 60 and region.bottom <= 18
            assert any("60 columns wide" in line for line in transcript.lines_written)
            arm = app.query_one(ArmPanel)  # every hint shows, the move to say last
            width = arm.content_region.width
            assert arm.content_region.height >= arm.get_content_height(arm.size, app.size, width)
            assert transcript.content_region.height >= 3
            await type_line(pilot, "move left a lot")
            await until(pilot, lambda: "Done: move left." in transcript.lines_written)
            await type_line(pilot, "help")
            await until(pilot, lambda: not app.busy)
            await pilot.resize_terminal(80, 24)
            await pilot.pause()
            assert app.query_one(ScenePanel).display and app.query_one("#status").display
            assert app.query_one(ScenePanel).region.width >= 30
            assert transcript.max_scroll_y > 0  # the lines wrapped anew: the latest in sight
            assert transcript.scroll_y == transcript.max_scroll_y
            assert failures(app) == []

    asyncio.run(run())


def test_a_pasted_page_is_echoed_by_its_start_and_refused(app_factory):
    """Tried in tmux: 3,000 characters pasted at the prompt filled the transcript."""

    async def run() -> None:
        app = app_factory()
        async with app.run_test(size=(80, 24)) as pilot:
            await type_line(pilot, "move " * 600)
            lines = app.query_one(Transcript).lines_written
            await until(pilot, lambda: "That is too long to be a command." in lines)
            echo = next(line for line in lines if line.startswith("> move"))
            assert len(echo) == len("> ") + 201 and echo.endswith("…")
            home = pytest.approx((0.30, 0.0, 0.16), abs=1e-4)
            assert app.assistant.robot.state().tool_xyz == home  # nothing moved

    asyncio.run(run())


def test_escape_during_a_move_halts_it_and_the_stop_is_logged(app_factory):
    async def run() -> None:
        app = app_factory(realtime=True)
        async with app.run_test(size=(80, 24)) as pilot:
            start = app.assistant.robot.state().tool_xyz
            # Keys as the terminal delivers them: Pilot.press waits for the CPU to be idle
            # after each key, which with the physics running is when the move has ended.
            app.query_one("#command", Input).value = "move left a lot"  # 15 cm at 5 cm/s
            app.simulate_key("enter")
            await until_now(lambda: app.assistant.moving)
            pressed = time.perf_counter()
            app.simulate_key("escape")
            await until(pilot, lambda: not app.assistant.moving)
            halted_ms = (time.perf_counter() - pressed) * 1000
            await until(pilot, lambda: not app.busy)
            moved = app.assistant.robot.state().tool_xyz[1] - start[1]
            lines = app.query_one(Transcript).lines_written
            assert 0.0 < moved < 0.075, (moved, halted_ms, lines[2:])  # stopped in its first half
            assert halted_ms < 1000  # generous: the benchmark measures it (bench_tui)
            lines = app.query_one(Transcript).lines_written
            stop = lines.index("> stop")  # in the order they happened, each once
            assert lines[stop : stop + 3] == [
                "> stop",
                "  = stop",
                "Stopped. The arm holds where it is.",
            ]
            assert lines.count("  = stop") == 1 and "Stopped." not in lines
            events = log_events(app)
            command = next(e for e in events if e["type"] == "command")
            assert command["reason"] == "stopped"
            assert {"type": "meta", "name": "stop"}.items() <= next(
                e for e in events if e["type"] == "meta"
            ).items()
            assert [e["text"] for e in events if e["type"] == "utterance"] == [
                "move left a lot",
                "stop",
            ]

    asyncio.run(run())


def test_a_stop_says_which_waiting_lines_it_dropped(app_factory):
    """Issue 29: a line typed during a move waits for it; a stop drops it, and says so."""

    async def run() -> None:
        app = app_factory(realtime=True)
        async with app.run_test(size=(80, 24)) as pilot:
            command = app.query_one("#command", Input)
            command.value = "move left a lot"
            app.simulate_key("enter")
            await until_now(lambda: app.assistant.moving)
            command.value = "move forward"
            app.simulate_key("enter")
            lines = app.query_one(Transcript).lines_written
            await until(pilot, lambda: "(after this move)" in lines)
            assert app.assistant.moving
            command.value = "stop"
            app.simulate_key("enter")
            await until(pilot, lambda: not app.busy)
            lines = app.query_one(Transcript).lines_written
            assert "(after this move)" in lines
            assert "Not done, because of the stop: 'move forward'." in lines
            assert "Done: move forward." not in lines
            commands = [e for e in log_events(app) if e["type"] == "command"]
            assert [(c["primitive"], c["reason"]) for c in commands] == [("L", "stopped")]

    asyncio.run(run())


def test_tab_accepts_the_learners_prediction(app_factory):
    async def run() -> None:
        app = app_factory(learner="offline")
        async with app.run_test(size=(80, 24)) as pilot:
            learner = app.query_one(LearnerPanel)
            shown = str(learner.render())
            # The paper's settings: the stage is judged after a guess came true.
            assert "no guess yet" in shown and "needs right guess" in shown, shown
            # After these four the seed corpus's table predicts "tilt down" (a simulated user's
            # opening, recordings/corpus).
            opening = ("move down", "move left more", "move left", "tilt down a little more")
            for line in opening:
                await type_line(pilot, line)
                await until(pilot, lambda: not app.busy)
            await until(pilot, lambda: learner.prediction is not None)
            assert learner.prediction == "TD"
            assert str(learner.render()).startswith("tilt down "), str(learner.render())
            await pilot.press("tab")
            await until(pilot, lambda: app.assistant.state.commands_executed == 5)
            await until(pilot, lambda: not app.busy)
            assert "> tilt down" in app.query_one(Transcript).lines_written
            commands = [e for e in log_events(app) if e["type"] == "command"]
            assert [c["primitive"] for c in commands] == ["D", "L", "L", "TD", "TD"]
            assert commands[-1]["prediction"]["command"] == "TD"

    asyncio.run(run())


def test_the_layout_follows_a_resize_from_120x40_to_80x24(app_factory):
    async def run() -> None:
        app = app_factory()
        async with app.run_test(size=(120, 40)) as pilot:
            scene = app.query_one(ScenePanel)
            big = scene.content_size
            await pilot.resize_terminal(80, 24)
            await pilot.pause(0.1)
            small = scene.content_size
            assert small.width < big.width and small.height < big.height
            assert small.width >= 28 and small.height >= 16
            for widget in (ArmPanel, LearnerPanel, Transcript):
                region = app.query_one(widget).region
                assert region.width > 0 and region.right <= 80 and region.bottom <= 24
            rendered = scene.render()
            assert all(len(line) <= small.width for line in rendered.plain.split("\n"))

    asyncio.run(run())


KEYS = (
    "escape", "space", "tab", "enter", "y", "n", "u", "question_mark", "m", "ctrl+t", "a",
    "up", "backspace", "escape", "f1", "shift+tab",)  # fmt: skip
"""Every key the app binds, and others a person may hit (the palette, ctrl+p, has its own
screen and is opened and closed once on its own)."""


def test_no_key_in_any_state_raises(app_factory):
    """Every key while idle at the command line, idle in key mode, during a move, and after
    the session is over: the app survives and nothing fails."""

    async def press_all(pilot) -> None:
        for key in KEYS:
            await pilot.press(key)
            assert pilot.app.is_running, key
        await pilot.press("ctrl+p")
        await pilot.pause()
        for _ in range(3):
            if pilot.app.screen is pilot.app.screen_stack[0]:
                break
            await pilot.press("escape")
            await pilot.pause()
        assert pilot.app.screen is pilot.app.screen_stack[0]

    async def run() -> None:
        app = app_factory(realtime=True)
        async with app.run_test(size=(80, 24)) as pilot:
            await press_all(pilot)  # idle, typing
            app.action_keys()
            await press_all(pilot)  # idle, single keys
            await until(pilot, lambda: not app.busy)
            app.action_type()
            await type_line(pilot, "move left a lot")
            await until_now(lambda: app.assistant.moving)
            await press_all(pilot)  # moving (the first Esc stops it)
            await until(pilot, lambda: not app.busy)
            app.action_type()
            await type_line(pilot, "make me a sandwich")  # not a command: rejected
            await until(pilot, lambda: not app.busy)
            assert failures(app) == []
            assert app.is_running

    asyncio.run(run())


def test_q_in_key_mode_and_quit_typed_leave_the_app(app_factory):
    async def run() -> None:
        app = app_factory()
        async with app.run_test(size=(80, 24)) as pilot:
            await pilot.press("escape")  # leave the command line
            await pilot.press("q")
            await pilot.pause()
            assert not app.is_running
        other = app_factory()
        async with other.run_test(size=(80, 24)) as pilot:
            await type_line(pilot, "quit")
            await until(pilot, lambda: not other.is_running)
        assert other.assistant.done

    asyncio.run(run())


README_GRASP = (
    "tilt down", "tilt down a little", "tilt down a little", "rotate left more", "move left a lot",
    "move forward", "move right a little", "move forward a little", "move right a little",
    "move down a lot", "move down a lot", "move down", "close the gripper", "move up",
)  # fmt: skip
"""The README's lines that grasp the spoon from the start pose with the learner off."""


def test_grasping_the_spoon_through_the_app_and_every_key_after_it(app_factory):
    async def run() -> None:
        app = app_factory()
        async with app.run_test(size=(80, 24)) as pilot:
            arm = app.query_one(ArmPanel)
            seen = []
            for line in README_GRASP:
                await type_line(pilot, line)
                await until(pilot, lambda: not app.busy)
                seen.append(arm.hints[0].key if len(arm.hints) == 1 else arm.hints[-1].key)
            assert "around" in seen  # before the close: the fingers straddle the handle
            assert seen[-2] == "gripping" and seen[-1] == "holding"
            assert app.assistant.grasped
            lines = app.query_one(Transcript).lines_written
            assert "Grasped the spoon! Well done." in lines
            for key in KEYS:  # the session is over: keys still do no harm
                await pilot.press(key)
            assert failures(app) == [] and app.is_running
            app.action_type()
            await type_line(pilot, "quit")  # what the last line says to do
            await until(pilot, lambda: not app.is_running)

    asyncio.run(run())


@pytest.mark.parametrize(
    ("settings", "stage"),
    [
        ("paper", "stage: needs right guess"),
        ("confident", "stage: needs sure guess"),
        ("unfiltered", "stage after 3 commands"),
    ],
)
def test_the_learner_panel_says_what_the_stage_waits_for(app_factory, settings, stage):
    async def run() -> None:
        app = app_factory(learner="offline", learner_settings=settings)
        async with app.run_test(size=(80, 24)):
            shown = str(app.query_one(LearnerPanel).render())
            assert shown.splitlines() == ["no guess yet", stage]

    asyncio.run(run())


@pytest.mark.parametrize("halt", ["escape", "speech"])
def test_the_learners_own_move_is_announced_and_halted_by_esc_or_by_speech(app_factory, halt):
    """The safety of autonomy in the app: the move is announced before the arm moves, and a
    key or the start of speech (anything said during a move may be a stop) halts it."""
    from assistant.tui.messages import VoiceChanged
    from assistant.tui.voice_feed import SpeechBegan

    async def run() -> None:
        # After these three the seed corpus's table, unfiltered, finds the approach stage.
        # A slow arm (2 cm/s, joints at 5 % of the A255's speeds): the learner's move lasts
        # seconds, longer than the app lags behind the arm on a busy machine.
        app = app_factory(learner="offline", learner_settings="unfiltered", realtime=True,
                          speed_m_s=0.02, joint_speed_scale=0.05)  # fmt: skip
        async with app.run_test(size=(100, 32)) as pilot:
            learner = app.query_one(LearnerPanel)
            command = app.query_one("#command", Input)
            for line in ("move down a little", "move left a little", "move left a little"):
                await until(pilot, lambda: not app.busy, 30)
                command.value = line
                app.simulate_key("enter")  # not Pilot.press: it would wait out the moves
                await until(pilot, lambda: command.value == "", 30)  # taken

            def announced() -> bool:
                lines = app.query_one(Transcript).lines_written
                return any(line.startswith("Heads up: I'm moving on my own") for line in lines)

            await until_now(announced)  # said before the arm moves on its own
            # (unhalted, this move lasts about 18 s: the poll cannot miss it)
            await until_now(lambda: app.assistant.moving,
                            why=lambda: app.query_one(Transcript).lines_written[-6:])  # fmt: skip
            if halt == "escape":
                app.simulate_key("escape")
            else:
                app.post_message(VoiceChanged(SpeechBegan(time.monotonic())))
            await until(pilot, lambda: not app.busy, 30)
            assert learner.autonomy == "stopped", app.query_one(Transcript).lines_written[-6:]
            moves = [e for e in log_events(app) if e["type"] == "autonomous_move"]
            assert moves and moves[-1]["announced"] and moves[-1]["stopped"], moves

    asyncio.run(run())
