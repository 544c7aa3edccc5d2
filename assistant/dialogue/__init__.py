"""The dialogue manager: a pure state machine from parsed utterances to robot actions and events."""

from __future__ import annotations
