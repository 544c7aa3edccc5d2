"""Simulated users, the seed corpus, and the paper's experiments, on the public API only."""

from __future__ import annotations
