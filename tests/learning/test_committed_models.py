"""The committed models/ are exactly what ``learn fit`` makes of the committed seed corpus.

A regenerated corpus without a refit would leave the assistant predicting from stale tables;
this catches it (fix: ``grasp-assistant learn fit`` and commit models/).
"""

from __future__ import annotations

from assistant.cli import main
from assistant.paths import MODELS_DIR


def test_models_match_a_fresh_fit_of_the_seed_corpus(tmp_path, capsys):
    assert main(["learn", "fit", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    for name in ("patterns.json", "stages.json", "pose_stages.json"):
        assert (tmp_path / name).read_bytes() == (MODELS_DIR / name).read_bytes(), name
