"""Entry point for ``python -m assistant``; the same as the ``grasp-assistant`` console script."""

from __future__ import annotations

import sys

from assistant.cli import main

if __name__ == "__main__":
    sys.exit(main())
