"""Choosing between the app and the line mode, and the line mode through a pipe."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

from assistant import cli
from assistant.app import build_assistant
from assistant.config import Config
from assistant.robot.pybullet_arm import PyBulletArm
from assistant.tui import cli as run_cli
from assistant.tui.prompt import typed_prompt
from tests.tui.conftest import SLOW_M_S

SCRIPT = Path(sys.executable).with_name("grasp-assistant")


def test_plain_through_a_pipe_end_to_end(tmp_path):
    out = subprocess.run(
        [str(SCRIPT), "run", "--plain", "--fast", "--learner", "off", "--sessions-dir",
         str(tmp_path), "--users-dir", str(tmp_path / "users")],
        input="tilt down\nmake me a sandwich\nquit\n",
        capture_output=True,
        text=True,
        timeout=120,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr
    assert "Done: tilt down." in out.stdout and "I didn't understand that" in out.stdout
    assert "\x1b[?1049h" not in out.stdout  # no full-screen app: nothing but lines
    (log,) = (tmp_path / "guest").glob("*.jsonl")
    assert json.loads(log.read_text().splitlines()[-1])["type"] == "session_end"


def test_the_line_mode_says_what_to_do_next_as_the_arm_panel_does(tmp_path):
    """A screen reader's user has no Arm panel: each status line is followed by its most
    pressing hint, and saying what it quotes is what moves the gripper on."""
    out = subprocess.run(
        [str(SCRIPT), "run", "--plain", "--fast", "--learner", "off", "--object", "spoon",
         "--no-record", "--users-dir", str(tmp_path)],
        input="tilt down\ntilt down a little\nquit\n",
        capture_output=True,
        text=True,
        timeout=120,
    )  # fmt: skip
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr
    hints = [line for line in out.stdout.splitlines() if line.startswith("next: ")]
    assert (
        hints[0] == "next: Say 'tilt down' (27°): the gripper points 45° down, not straight down."
    )
    assert hints[1].startswith("next: Say 'tilt down a little' (9°)")
    assert hints[2].startswith("next: Say 'rotate left more' (54°)")


def test_no_command_is_run(monkeypatch):
    seen: list[argparse.Namespace] = []
    monkeypatch.setattr(run_cli, "_run", lambda args: seen.append(args) or 0)
    assert cli.main([]) == 0
    assert seen[0].command == "run" and seen[0].object == "spoon" and not seen[0].plain


def test_plain_mode_is_chosen_when_stdin_or_stdout_is_not_a_terminal(monkeypatch):
    args = argparse.Namespace(plain=False)
    monkeypatch.setattr(sys.stdin, "isatty", lambda: True, raising=False)
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True, raising=False)
    assert not run_cli.plain_mode(args)
    assert run_cli.plain_mode(argparse.Namespace(plain=True))
    monkeypatch.setattr(sys.stdout, "isatty", lambda: False, raising=False)
    assert run_cli.plain_mode(args)


def test_a_stop_during_a_move_in_the_line_mode_goes_through_the_dialogue_and_is_logged(tmp_path):
    """Issue 17: the front end used to halt the arm and drop the line, so it was never logged."""
    arm = PyBulletArm(seed=0, realtime=True, linear_speed_m_s=SLOW_M_S)
    assistant = build_assistant(
        Config.of(seed=0, sessions_dir=tmp_path, users_dir=tmp_path, learner="off"), robot=arm
    )
    try:

        def lines():
            yield "move left a lot"
            while not assistant.moving:  # the stop is said while the arm moves
                time.sleep(0.005)
            yield "stop"

        typed_prompt(assistant, lines=lines()).run()
    finally:
        arm.close()
    events = [json.loads(line) for line in assistant.writer.path.read_text().splitlines()]
    kinds = [(e["type"], e.get("text") or e.get("name") or e.get("reason")) for e in events]
    assert ("command", "stopped") in kinds
    assert ("utterance", "stop") in kinds and ("meta", "stop") in kinds
    assert kinds.index(("command", "stopped")) < kinds.index(("meta", "stop"))


def test_a_piped_script_answers_every_line_in_order(tmp_path):
    """Issue 29: the lines queued behind the first move were dropped by the stop that arrived,
    in the pipe, before that move ended. A script is run in order, at the speed of the arm."""
    script = "move down a lot\nmove forward\nmove down\nmake me a sandwich\nstop\nundo\nquit\n"
    out = subprocess.run(
        [str(SCRIPT), "run", "--plain", "--object", "spoon", "--learner", "off",
         "--sessions-dir", str(tmp_path), "--users-dir", str(tmp_path / "users")],
        input=script, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr
    answers = [
        "Done: move down.",
        "Done: move forward.",
        "Done: move down.",
        "I didn't understand that.",
        "Stopped.",
        "Undoing 'move down'.",
        "Goodbye.",
    ]
    lines = out.stdout.splitlines()
    found = [next(i for i, line in enumerate(lines) if line.startswith(a)) for a in answers[:1]]
    for answer in answers[1:]:
        after = found[-1] + 1
        found.append(
            next(i for i, line in enumerate(lines[after:], after) if line.startswith(answer))
        )
    assert found == sorted(found)
    assert "Not done" not in out.stdout
    (log,) = (tmp_path / "guest").glob("*.jsonl")
    commands = [json.loads(line) for line in log.read_text().splitlines()]
    commands = [e for e in commands if e["type"] == "command"]
    assert [c["primitive"] for c in commands] == ["D", "F", "D"] and all(c["ok"] for c in commands)


def test_a_stop_said_live_during_a_move_says_what_it_dropped(tmp_path):
    """Live input keeps its rule, a stop drops what waited for the move, and now says which."""
    from io import StringIO

    from rich.console import Console

    arm = PyBulletArm(seed=0, realtime=True, linear_speed_m_s=SLOW_M_S)
    assistant = build_assistant(
        Config.of(seed=0, sessions_dir=tmp_path, users_dir=tmp_path, learner="off"), robot=arm
    )
    console = Console(file=StringIO(), highlight=False, width=200)
    try:

        def lines():
            yield "move left a lot"
            while not assistant.moving:
                time.sleep(0.005)
            yield "move forward"
            yield "stop"

        typed_prompt(assistant, lines=lines(), console=console).run()
    finally:
        arm.close()
    printed = console.file.getvalue()
    assert "Not done, because of the stop: 'move forward'." in printed
    assert "Done: move forward." not in printed
