"""The usability study (issue 18): all conditions, all default seeds, on the real path.

Target: the full study (15 users x objects 2..5 x 3 conditions x 3 seeds, the comb practice
before each user's objects) in at most 5 minutes on the project machine. The sessions go to a
temporary folder. ``--quick`` runs one seed. The figures are the study's own (``--json`` keys of
``experiment study``) and its wall time.
"""

from __future__ import annotations

import time

from assistant.study.experiments import usability, usability_stats


def run(quick: bool = False) -> dict[str, object]:
    seeds = usability.DEFAULT_SEEDS[:1] if quick else usability.DEFAULT_SEEDS
    started = time.perf_counter()
    result = usability.run_study(seeds)
    wall = time.perf_counter() - started
    head = usability_stats.json_figures(result)
    figures: dict[str, object] = {
        "seeds": len(seeds),
        "runs": len(result.runs),
        "study_wall_s": round(wall, 1),
        "target_wall_s": None if quick else 300.0,
    }
    for condition, values in head["conditions"].items():
        for key in ("grasped", "mean_commands", "mean_time_s", "first_trigger_median"):
            figures[f"{condition}_{key}"] = values[key]
    for key in (*usability_stats.REDUCTIONS, "p_time", "p_commands"):
        figures[key] = head[key]
    for condition, ceiling in usability_stats.figures(result)["command_reduction_ceiling"].items():
        figures[f"command_reduction_ceiling_{condition}"] = ceiling
    spread = usability_stats.per_seed(result.runs)["spread"]
    for key in usability_stats.REDUCTIONS:
        figures[f"{key}_seed_sd"] = spread[key]["sd"]
    return figures
