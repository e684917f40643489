#!/usr/bin/env bash
# The paper's experiments in simulation (oril_study/scripts/run_study): the
# datasets, Table 2, Table 3, Figure 1, the demonstration-count ablation and
# the pixel runs; results into results/study/. Resumable: a rerun skips
# every finished run. Extra arguments go to run_study (`--help`); the work
# folder (bags, checkpoints) is $ORIL_STUDY_DIR or ~/.ros/oril_study.
set -euo pipefail
source "$(dirname "$0")/common.sh"
source_workspace
exec /usr/bin/python3 "$ORIL_ROOT/oril_study/scripts/run_study" "$@"
