"""The benchmark's scoring: what counts as right, a halt, a wrong motion, per noise level."""

from __future__ import annotations

import numpy as np

from assistant.language.parser import CommandParser
from assistant.speech.evaluate import ClipResult, summarize
from assistant.speech.types import Heard, Transcript, Utterance

PARSER = CommandParser()
UTTERANCE = Utterance(np.zeros(1600, np.int16), 0.0, 0.1, "file")


def _clip(said: str, heard: str, snr_db: int | None, *more: str) -> ClipResult:
    parse = PARSER.parse(said)
    command = [{"primitive": c.primitive, "magnitude": c.magnitude.value} for c in parse.commands]
    entry = {"category": "command", "split": "natural", "snr_db": snr_db,
             "segments": [{"kind": "command", "commands": command, "meta": None}]}  # fmt: skip
    return ClipResult(entry, tuple(
        Heard(UTTERANCE, Transcript(text, 1.0, (), "test", 0.0, 0.0), PARSER.parse(text), 0)
        for text in (heard, *more)
    ))  # fmt: skip


def test_wrong_motions_are_counted_per_noise_level_and_a_halt_is_not_one() -> None:
    figures = summarize([
        _clip("move left", "move left", None),
        _clip("move left", "move right", None),
        _clip("move up", "stop", 10),
        _clip("move up", "move up", 10),
        _clip("move up", "move down", 10),
        _clip("move up", "move up", 10),
    ])  # fmt: skip
    assert figures["wrong_motion_rate_clean"] == 0.5
    assert figures["wrong_motion_rate_10db"] == 0.25
    assert figures["halted_instead_rate"] == 1 / 6
    assert figures["accuracy_clean"] == 0.5 and figures["accuracy_10db"] == 0.5


def test_the_command_said_with_a_stray_word_heard_in_the_noise_after_it_is_no_wrong_motion():
    figures = summarize([
        _clip("lift it up", "lift it up", 20, "no"),
        _clip("turn right", "turn right", 20, "stop"),
        _clip("turn the gripper right", "turn the gripper right", 20, "move left a bit"),
        _clip("move left", "stop", 20, "move left"),
    ])  # fmt: skip
    assert figures["wrong_motion_rate_20db"] == 0.25
    assert figures["accuracy_20db"] == 0
