"""Audio in: sources (microphone, files, stdin), endpointing, and recognizers behind one protocol."""

from __future__ import annotations
