"""Reading and writing the learner's models as JSON files (never pickle), with one error style."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from assistant.errors import ModelMissing


def write_model(path: Path | str, data: dict[str, Any], *, compact: bool = False) -> Path:
    """Write ``data`` as one JSON document (``compact`` drops the spaces); returns the path.

    Atomic: a temporary file beside it, flushed to disk, then ``os.replace``, so a crash (the
    learner saves after every command) leaves the old file or the new one, never half of one.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(data, separators=(",", ":")) if compact else json.dumps(data)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}-", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text + "\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def read_model(path: Path | str, what: str) -> dict[str, Any]:
    """Read a JSON model; ``what`` names it in errors ("pattern table").

    Raises:
        ModelMissing: the file does not exist or is not JSON (say how to build it).
    """
    path = Path(path)
    try:
        return json.loads(path.read_text("utf-8"))
    except FileNotFoundError as e:
        raise ModelMissing(
            f"no {what} at {str(path)!r}; build one with 'grasp-assistant learn fit'"
        ) from e
    except ValueError as e:
        raise ModelMissing(f"{str(path)!r} is not a readable {what}: {e}") from e


def model_error(path: Path | str, what: str, error: Exception) -> ModelMissing:
    """The error for a JSON file that parsed but is not the model it should be."""
    return ModelMissing(f"{str(Path(path))!r} is not a readable {what}: {error}")
