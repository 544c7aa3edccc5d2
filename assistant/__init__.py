"""Grasp Assistant: speak to a simulated CRS A255 until it grasps, and let it learn your habits.

The package follows the data flow of DESIGN.md: ``speech`` → ``language`` → ``dialogue`` →
``robot``, with ``sessions`` recording everything, ``learning`` predicting the next command and
the grasping stage, and ``study`` holding simulated users and the paper's experiments.
"""

from __future__ import annotations

__version__ = "0.1.0"
__all__ = ["__version__"]
