"""A small study folder (real JSONL logs, a manifest) for the experiments' tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from assistant.learning.synthetic import write_sessions


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Six synthetic users (two per group) x four objects: 24 sessions."""
    return write_sessions(tmp_path_factory.mktemp("study") / "sessions", n_users=6, seed=1)
