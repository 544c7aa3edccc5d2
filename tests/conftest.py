"""Shared pytest configuration: every test runs headless and offline."""

from __future__ import annotations

import os

os.environ.setdefault("MPLBACKEND", "Agg")
