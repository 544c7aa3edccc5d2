"""Every doctest in the package runs (STYLE.md, 27: grammar and dialogue functions carry them)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import assistant

MODULES = sorted(
    m.name for m in pkgutil.walk_packages(assistant.__path__, prefix="assistant.") if not m.ispkg
)


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name: str) -> None:
    module = importlib.import_module(name)
    failures, _ = doctest.testmod(
        module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    )
    assert failures == 0
