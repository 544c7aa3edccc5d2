"""The learner: Phase I next-command pattern table, Phase II stage classifier, the intent engine."""

from __future__ import annotations
