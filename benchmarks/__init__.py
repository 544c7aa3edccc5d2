"""Benchmarks: commands that print measured figures. Never part of the test suite."""
