"""Audio in: sources, the Silero endpointer, recognizers behind one protocol, the pipeline.

API overview (names are imported lazily, so ``import assistant.speech`` stays cheap):

- types: ``AudioBlock``, ``Utterance``, ``Hypothesis``, ``Transcript``, ``Heard``, ``Recognizer``
- sources: ``open_microphone``, ``list_input_devices``, ``file_blocks``, ``pcm_blocks``,
  ``file_utterances``
- endpointing: ``Endpointer``, ``EndpointerConfig`` and its events ``SpeechStarted``,
  ``Drafted``, ``Closed``
- recognizers: ``make_recognizer`` (``auto`` | ``whisper`` | ``pocketsphinx`` | ``vosk``)
- deciding: ``decide`` (the stop rule, then execute, ask or refuse)
- the whole path: ``SpeechPipeline`` (``events``, ``heard``, ``hear_file``, ``hear``)
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "AudioBlock": "types",
    "Utterance": "types",
    "Hypothesis": "types",
    "Transcript": "types",
    "Heard": "types",
    "Recognizer": "types",
    "SAMPLE_RATE_HZ": "types",
    "open_microphone": "microphone",
    "list_input_devices": "microphone",
    "file_blocks": "sources",
    "pcm_blocks": "sources",
    "file_utterances": "sources",
    "Endpointer": "endpoint",
    "EndpointerConfig": "endpoint",
    "SpeechStarted": "endpoint",
    "Drafted": "endpoint",
    "Closed": "endpoint",
    "make_recognizer": "engines",
    "decide": "hear",
    "SpeechPipeline": "pipeline",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"assistant.speech.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'assistant.speech' has no attribute {name!r}")
