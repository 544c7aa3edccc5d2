"""Shared speech-test fixtures: the committed fixture WAVs, their manifest, one recognizer."""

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
def replayed(sphinx, parser):
    """Every fixture through the whole path (denoiser, endpointer, PocketSphinx, parser), once."""
    from assistant.speech.evaluate import load_manifest, replay_manifest

    return replay_manifest(sphinx, parser, load_manifest())
