"""The paper's experiments as commands: Phase I scenarios and Phase II stage accuracy."""

from __future__ import annotations

__all__ = ["cli", "phase1", "phase2", "report", "study", "summary"]
