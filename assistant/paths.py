"""Where the project's data lives: the grammar, the scene, the models and the recordings.

The package is installed editable from the repository (the README's set-up commands), so the data
folders sit beside ``assistant/``. ``GRASP_ASSISTANT_HOME`` is deliberately not read here: callers
pass explicit paths from the command line instead (STYLE.md, convention 21).
"""

from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
"""The repository root: the folder holding ``assistant/``, ``grammar/``, ``sim/``..."""

GRAMMAR_DIR = REPO_ROOT / "grammar"
SIM_DIR = REPO_ROOT / "sim"
MODELS_DIR = REPO_ROOT / "models"
RECORDINGS_DIR = REPO_ROOT / "recordings"
CORPUS_DIR = RECORDINGS_DIR / "corpus"
FIXTURES_DIR = RECORDINGS_DIR / "fixtures"
SESSIONS_DIR = RECORDINGS_DIR / "sessions"
USERS_DIR = RECORDINGS_DIR / "users"
"""Per-user data that must persist across restarts (taught phrases)."""
