"""Shared pytest configuration: every test runs headless and offline, and keeps the user's data
folder untouched."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


def pytest_sessionstart(session: pytest.Session) -> None:
    """Say first which instruction set this machine has and which Whisper runs on (issue 29:
    decisions once depended on it), even in ``-q``."""
    from assistant.speech.cpu import isa_report

    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if reporter is not None:
        reporter.write_line(isa_report())


@pytest.fixture(autouse=True)
def _user_data_in_tmp(tmp_path_factory, monkeypatch):
    """No test writes the real user's data folder (``$XDG_DATA_HOME/grasp-assistant``)."""
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path_factory.mktemp("xdg-data")))
