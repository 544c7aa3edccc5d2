#!/bin/bash
# The "padded" variant: Moonshine inputs padded with trailing silence to 1.5 s; reuses whisper.json.
set -euo pipefail
cd "$(dirname "$0")"
REPO=$(cd ../.. && pwd)
export MOONSHINE_PAD_TO_S=1.5 MOONSHINE_SUFFIX=_padded OMP_NUM_THREADS=1
nice -n 10 venv/bin/python moonshine_ort.py jobs_files.json moonshine_files_padded.json
nice -n 10 venv/bin/python moonshine_ort.py jobs_utts.json moonshine_utts_padded.json
PYTHONPATH=$REPO:. $REPO/.venv/bin/python score.py > results_padded.md
