"""Where the project's data lives: the grammar, the scene, the models and the recordings.

The package is installed editable from the repository (the README's set-up commands), so the data
folders sit beside ``assistant/``. ``GRASP_ASSISTANT_HOME`` is deliberately not read here: callers
pass explicit paths from the command line instead (STYLE.md, convention 21).
"""

from __future__ import annotations

import os
import re
import unicodedata
from collections.abc import Mapping
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
"""The repository root: the folder holding ``assistant/``, ``grammar/``, ``sim/``..."""

GRAMMAR_DIR = REPO_ROOT / "grammar"
SIM_DIR = REPO_ROOT / "sim"
MODELS_DIR = REPO_ROOT / "models"
RECORDINGS_DIR = REPO_ROOT / "recordings"
CORPUS_DIR = RECORDINGS_DIR / "corpus"
FIXTURES_DIR = RECORDINGS_DIR / "fixtures"
USERS_DIR = RECORDINGS_DIR / "users"
"""Where per-user data went before it moved to the user's data folder (still read)."""
APP_NAME = "grasp-assistant"
_NOT_NAME_RE = re.compile(r"[^\w-]+|_+")


def user_slug(user: str) -> str:
    """A user's folder name, the same for their sessions and their phrases: lower-case letters
    (of any script), digits and ``-``, so that ``../x`` or ``a/b`` can name no other folder.

    >>> user_slug("Ana María / 2")
    'ana-maría-2'

    Raises:
        ValueError: for a name with no letters or digits at all.
    """
    text = unicodedata.normalize("NFKC", user).casefold()
    slug = re.sub("-{2,}", "-", _NOT_NAME_RE.sub("-", text)).strip("-")
    if not slug:
        raise ValueError(f"a user name needs letters or digits, actually: {user!r}")
    return slug[:64]


def user_data_dir(environ: Mapping[str, str] | None = None) -> Path:
    """The user's data folder: ``$XDG_DATA_HOME/grasp-assistant``, by default
    ``~/.local/share/grasp-assistant`` (the XDG base directory rule: data a person makes lives in
    their home, not in the source tree).
    """
    env = os.environ if environ is None else environ
    base = env.get("XDG_DATA_HOME") or ""
    root = Path(base) if base and Path(base).is_absolute() else Path.home() / ".local" / "share"
    return root / APP_NAME


def default_users_dir() -> Path:
    """Per-user data that must persist across restarts: taught phrases, learned habits."""
    return user_data_dir() / "users"


def default_sessions_dir() -> Path:
    """Session logs of people's sessions."""
    return user_data_dir() / "sessions"
