"""Speech front end of ``grasp-assistant run --speech``: audio in, the same dialogue out.

The audio source (microphone, a file played in real time, raw PCM on stdin) feeds the one
``SpeechPipeline``; what it hears goes through exactly what a typed line does once decided, and
what is not a command ("I didn't catch that") is never executed. The pipeline runs on the
conversation's reader thread, so speech is heard while the arm is moving, and the moment
someone starts speaking during a move the arm halts (``SpeechStarted``): any utterance may be a
stop, and a halt is always safe. What the utterance was is then decided as usual. Speech that
began before the move did is not a reaction to it, and halts nothing.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import sys
import threading
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from rich.console import Console

from assistant.dialogue.assistant import Assistant, Reply
from assistant.dialogue.driver import speech_halts
from assistant.speech.endpoint import SpeechStarted
from assistant.speech.pipeline import SpeechPipeline
from assistant.speech.types import Heard
from assistant.tui.prompt import Conversation

_LOGGER = logging.getLogger(__name__)

MIC = "mic"
STDIN = "-"


def open_audio(
    stack: contextlib.ExitStack,
    source: str,
    *,
    device: str | int | None = None,
    push_to_talk: bool = False,
    console: Console | None = None,
) -> tuple[Iterable[Any], str]:
    """Open the audio source now (so a missing device fails before the session starts).

    ``source`` is ``mic`` (the microphone), ``-`` (raw 16 kHz s16le PCM on stdin) or a file
    path, which is played through the microphone path, paced in real time.

    Returns:
        The stream of blocks (and push-to-talk markers), and the ``Utterance.source`` name.

    Raises:
        AudioUnavailable: no PortAudio, no input device, or no such device.
        AudioFormatError: the file is missing, empty, corrupt or not audio.
    """
    from assistant.speech.microphone import open_microphone

    if source == STDIN:
        from assistant.speech.sources import pcm_blocks

        return pcm_blocks(sys.stdin.buffer), "stdin"
    if source == MIC:
        listening = stack.enter_context(open_microphone(device))
        if push_to_talk:
            _keys_drive(listening, console or Console())
        return listening, "microphone"
    from assistant.speech.filestream import file_stream_factory
    from assistant.speech.sources import read_audio

    read_audio(source)  # a bad file is refused here, with its name, before anything starts
    factory = file_stream_factory(source, realtime=True)
    return stack.enter_context(open_microphone(str(source), stream_factory=factory)), "microphone"


def _keys_drive(listening: Any, console: Console) -> None:
    """Push-to-talk in a terminal: Enter starts an utterance, Enter again ends it."""

    def loop() -> None:
        talking = False
        for _ in sys.stdin:
            if talking:
                listening.release()
            else:
                listening.press()
                console.print("Listening... (Enter to finish)", style="bold")
            talking = not talking
        listening.stop()

    threading.Thread(target=loop, name="push-to-talk", daemon=True).start()


def halts(item: Any, moving_since: float | None) -> bool:
    """Whether a speech event halts the arm moving since ``moving_since``: a stop heard, or
    speech that started after the motion did (speech begun before it is the next command, said
    while the last was being recognized, not a reaction to the motion)."""
    if isinstance(item, SpeechStarted):
        return speech_halts(item.at, moving_since)
    return isinstance(item, Heard) and item.parse.is_stop


def speech_conversation(
    assistant: Assistant,
    stream: Iterable[Any],
    pipeline: SpeechPipeline,
    *,
    source: str,
    console: Console,
    audio_dir: Path | None = None,
) -> Conversation[Any]:
    """A conversation whose inputs are the pipeline's events.

    Args:
        assistant: the session.
        stream: audio blocks from ``open_audio``.
        pipeline: the speech pipeline (``app.build_speech_pipeline``).
        source: the utterances' source name (``open_audio``).
        console: where to print what was heard.
        audio_dir: when set, each utterance is saved there as a WAV and logged with its path.
    """
    from assistant.dialogue.prompts import noise_hint
    from assistant.dialogue.screen_words import render_app

    def events() -> Iterator[Any]:
        number = 0
        for event in pipeline.events(stream, source=source):  # type: ignore[arg-type]
            if isinstance(event, SpeechStarted):
                yield event
                continue
            heard = event
            if audio_dir is not None:
                heard = dataclasses.replace(heard, audio=str(_save(audio_dir, number, heard)))
            number += 1
            shown = heard.acted_on
            console.print(
                f'heard: "{shown.text or "(nothing)"}" ({shown.confidence:.2f}, '
                f"{heard.latency_ms:.0f} ms)",
                style="dim",
            )
            hint = noise_hint(heard.utterance.snr_db) if not heard.parse.accepted else None
            if hint:
                console.print(hint, style="yellow")
            yield heard
        if number == 0:
            console.print(render_app("nothing_heard"), style="yellow")

    def handle(item: Any) -> Reply:
        if isinstance(item, SpeechStarted):
            return Reply(parse=None, results=(), messages=(), grasped=assistant.grasped,
                         done=assistant.done)  # fmt: skip
        return assistant.handle_heard(item)

    return Conversation(
        assistant,
        inputs=events(),
        handle=handle,
        is_stop=lambda item: halts(item, assistant.moving_since),
        console=console,
        describe=lambda item: item.acted_on.text or None if isinstance(item, Heard) else None,
    )


def _save(folder: Path, number: int, heard: Heard) -> Path:
    from assistant.speech.sources import save_utterance

    return save_utterance(heard.utterance, folder, f"utt-{number:03d}")
