#!/bin/bash
# Reproduce everything: bash run_all.sh [N]   (N: only the first N clips, a smoke test)
set -euo pipefail
cd "$(dirname "$0")"
REPO=$(cd ../.. && pwd)
MAIN=$REPO/.venv/bin/python
export PYTHONPATH=$REPO:. OMP_NUM_THREADS=1
$MAIN prepare.py
nice -n 10 $MAIN whisper_run.py ${1:-}
python3 make_jobs.py
nice -n 10 venv/bin/python moonshine_ort.py jobs_files.json moonshine_files.json
nice -n 10 venv/bin/python moonshine_ort.py jobs_utts.json moonshine_utts.json
$MAIN score.py > results.md
echo done; head -5 results.md
