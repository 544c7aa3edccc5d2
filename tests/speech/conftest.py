"""Shared speech-test fixtures: the committed recordings, their manifest, the recognizers."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from assistant import paths

FIXTURES = paths.FIXTURES_DIR


@pytest.fixture(scope="session")
def manifest() -> dict:
    return json.loads((FIXTURES / "manifest.json").read_text())


@pytest.fixture(scope="session")
def entries(manifest: dict) -> dict[str, dict]:
    """Manifest entries by file stem."""
    return {Path(e["file"]).stem: e for e in manifest["files"]}


@pytest.fixture(scope="session")
def phrases() -> list[str]:
    from assistant.speech.phrases import grammar_phrases

    return grammar_phrases()


@pytest.fixture(scope="session")
def parser():
    from assistant.language.parser import CommandParser

    return CommandParser()


@pytest.fixture(scope="session")
def sphinx(phrases):
    from assistant.speech.pocketsphinx import PocketSphinxRecognizer

    return PocketSphinxRecognizer(phrases)


@pytest.fixture(scope="session")
def whisper(phrases):
    from assistant.speech.phrases import stop_phrases
    from assistant.speech.whisper import WhisperRecognizer

    return WhisperRecognizer(phrases, stop_phrases=stop_phrases())


@pytest.fixture(scope="session")
def pipeline(whisper, parser):
    """The default speech pipeline (Whisper), shared by the tests that only listen through it."""
    from assistant.speech.pipeline import SpeechPipeline

    with SpeechPipeline(whisper, parser) as p:
        yield p
