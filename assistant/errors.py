"""The project's exceptions: a broken environment or a bug, never an expected user mistake.

Expected failures (an unknown phrase, an unreachable pose) are values, not exceptions
(STYLE.md, convention 3). These are for what the program cannot carry on from by itself.
"""

from __future__ import annotations

from pathlib import Path


class AssistantError(Exception):
    """Base class of every error this package raises on purpose."""


class AudioUnavailable(AssistantError):
    """No audio library, no input device, or a device that cannot be opened."""


class AudioFormatError(AssistantError):
    """A file or stream that is not readable audio (corrupt, empty, wrong format)."""


class ModelMissing(AssistantError):
    """A speech or learning model that is not installed where it was looked for."""


class GrammarError(AssistantError):
    """A grammar file that cannot be read; carries the file and, when known, the line."""

    def __init__(self, message: str, path: Path | str | None = None, line: int | None = None):
        self.path = None if path is None else Path(path)
        self.line = line
        where = ""
        if self.path is not None:
            where = f"{self.path}" + (f":{line}" if line is not None else "") + ": "
        super().__init__(f"{where}{message}")


class ConfigError(AssistantError):
    """A configuration value that is missing or invalid; carries the key path."""

    def __init__(self, message: str, key: str | None = None):
        self.key = key
        super().__init__(f"{key}: {message}" if key else message)


class SimulationError(AssistantError):
    """The physics simulator failed to start or lost its state."""


class NotFittedError(AssistantError, ValueError, AttributeError):
    """A learner used before ``fit`` (as scikit-learn's, a ValueError and an AttributeError)."""


class SessionFormatError(AssistantError):
    """A session log that is not a session log (not JSONL, or no session start)."""


class NotKept(AssistantError):
    """What a session learned could not be written (its folder is not writable, the disk is
    full); the session goes on."""
