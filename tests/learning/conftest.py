"""Small session folders written with the real ``SessionWriter``, for the learner's tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from assistant.learning.synthetic import write_sessions


@pytest.fixture
def session_dir(tmp_path: Path) -> Path:
    """Three synthetic users (one per group) x four objects, as JSONL logs + a manifest."""
    return write_sessions(tmp_path / "sessions", n_users=3, seed=0)
