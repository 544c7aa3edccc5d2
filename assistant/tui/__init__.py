"""Front ends that render the dialogue to a person: for now the typed prompt (``run --typed``)."""

from __future__ import annotations
