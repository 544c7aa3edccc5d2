"""Speech front end of ``grasp-assistant run --speech``: utterances in, the same dialogue out.

A spoken command goes through exactly what a typed one does once recognised: the recogniser's
n-best is parsed (``assistant.speech.hear``), and the ``Assistant`` acts on the parse. What is not
a command ("I didn't catch that") is never executed. Recognition runs on the conversation's
reader thread, so "stop" is heard and honoured while the arm is moving.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import sys
import threading
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rich.console import Console

from assistant.dialogue.assistant import Assistant
from assistant.tui.prompt import Conversation, heard_is_stop

if TYPE_CHECKING:
    from assistant.speech.types import Draft

_LOGGER = logging.getLogger(__name__)

MIC = "mic"
STDIN = "-"


def open_utterances(
    stack: contextlib.ExitStack,
    source: str,
    *,
    device: str | int | None = None,
    push_to_talk: bool = False,
    denoise: bool = True,
    console: Console | None = None,
    on_draft: Draft | None = None,
) -> Iterable[Any]:
    """Open the audio source now (so a missing device fails before the session starts).

    ``source`` is ``mic`` (the microphone), ``-`` (raw 16 kHz s16le PCM on stdin) or a file
    path, which is played through the microphone path, paced in real time. ``denoise`` runs
    RNNoise on the stream before the endpointer (``EndpointerConfig.denoise``). ``on_draft``
    is told of each utterance before it closes (``EarlyRecognizer.draft``), in continuous mode.

    Raises:
        AudioUnavailable: no PortAudio, no input device, or no such device.
        AudioFormatError: the file is missing, empty, corrupt or not audio.
    """
    from assistant.speech.endpoint import EndpointerConfig
    from assistant.speech.microphone import open_microphone

    config = EndpointerConfig(denoise=denoise)
    if source == STDIN:
        from assistant.speech.sources import stdin_utterances

        return stdin_utterances(config=config, on_draft=on_draft)
    mode = "push" if push_to_talk else "continuous"
    if source == MIC:
        listening = stack.enter_context(
            open_microphone(device, mode=mode, config=config, on_draft=on_draft)
        )
        if push_to_talk:
            _keys_drive(listening, console or Console())
        return listening
    from assistant.speech.filestream import file_stream_factory
    from assistant.speech.sources import read_audio

    read_audio(source)  # a bad file is refused here, with its name, before anything starts
    factory = file_stream_factory(source, realtime=True)
    return stack.enter_context(
        open_microphone(
            str(source),
            mode="continuous",
            config=config,
            stream_factory=factory,
            on_draft=on_draft,
        )
    )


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


def speech_conversation(
    assistant: Assistant,
    utterances: Iterable[Any],
    recognizer: Any,
    *,
    console: Console,
    audio_dir: Path | None = None,
) -> Conversation[Any]:
    """A conversation whose inputs are recognised utterances.

    Args:
        assistant: the session.
        utterances: endpointed ``Utterance``s (from ``open_utterances``).
        recognizer: any ``Recognizer`` (``make_recognizer``).
        console: where to print what was heard.
        audio_dir: when set, each utterance is saved there as a WAV and logged with its path.
    """
    from assistant.dialogue.prompts import noise_hint
    from assistant.speech.hear import hear

    def heard_stream() -> Iterator[Any]:
        for number, utterance in enumerate(utterances):
            heard = hear(utterance, recognizer, assistant.parser)
            if audio_dir is not None:
                heard = dataclasses.replace(heard, audio=str(_save(audio_dir, number, utterance)))
            shown = heard.transcript.text or "(nothing)"
            console.print(
                f'heard: "{shown}" ({heard.transcript.confidence:.2f}, {heard.latency_ms:.0f} ms)',
                style="dim",
            )
            hint = noise_hint(heard.utterance.snr_db) if heard.parse.kind == "rejected" else None
            if hint:
                console.print(hint, style="yellow")
            yield heard

    return Conversation(
        assistant,
        inputs=heard_stream(),
        handle=assistant.handle_heard,
        is_stop=heard_is_stop,
        console=console,
    )


def _save(folder: Path, number: int, utterance: Any) -> Path:
    import soundfile as sf

    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"utt-{number:03d}.wav"
    sf.write(path, utterance.samples, 16_000, subtype="PCM_16")
    return path
