"""Run benchmarks and print their figures: ``python -m benchmarks [AREA ...]``.

Each ``benchmarks/bench_<area>.py`` defines ``run(quick: bool = False) -> dict[str, object]``
returning named figures (medians, ratios, counts; units in the names, e.g. ``parse_median_ms``).
The runner prints them and writes ``benchmarks/results/<area>.json`` (git-ignored), with the
machine's Python, CPU count and the time of the run, so figures quoted in a closing note can be
traced to one run.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _areas() -> list[str]:
    return sorted(p.stem.removeprefix("bench_") for p in HERE.glob("bench_*.py"))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("areas", nargs="*", help=f"which to run (default all): {_areas()}")
    parser.add_argument("--quick", action="store_true", help="fewer repetitions, for a smoke run")
    args = parser.parse_args(argv)
    areas = args.areas or _areas()
    unknown = sorted(set(areas) - set(_areas()))
    if unknown:
        parser.error(f"unknown areas {unknown}; known: {_areas()}")
    results_dir = HERE / "results"
    results_dir.mkdir(exist_ok=True)
    for area in areas:
        module = importlib.import_module(f"benchmarks.bench_{area}")
        started = time.time()
        figures = module.run(quick=args.quick)
        record = {
            "area": area,
            "when": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(started)),
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
            "machine": platform.machine(),
            "quick": args.quick,
            "figures": figures,
        }
        (results_dir / f"{area}.json").write_text(json.dumps(record, indent=2) + "\n")
        print(f"== {area} ==")
        for name, value in figures.items():
            shown = f"{value:.4g}" if isinstance(value, float) else str(value)
            print(f"  {name:<44} {shown}")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
