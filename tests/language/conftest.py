"""Fixtures for the language tests: one grammar and parser per session (loading is cheap, but
the fuzzy-correction caches are worth keeping across tests)."""

from __future__ import annotations

import pytest

from assistant.language.grammar import Grammar, load_grammar
from assistant.language.parser import CommandParser


@pytest.fixture(scope="session")
def grammar() -> Grammar:
    return load_grammar()


@pytest.fixture(scope="session")
def parser(grammar: Grammar) -> CommandParser:
    return CommandParser(grammar)
