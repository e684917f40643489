#!/usr/bin/env bash
# The main job: the demo pipeline in simulation (oril_bringup/scripts/run_demo):
# generate a mixed-quality dataset with the simulator, scripted agents and the
# recorder; mark demonstrations; train ORIL_P, BC_all and BC_pos from the bags;
# evaluate each in the simulator; print the table. Extra arguments go to
# run_demo (`--help`); the run folder is $ORIL_DEMO_DIR or ~/.ros/oril_demo.
set -euo pipefail
source "$(dirname "$0")/common.sh"
source_workspace
exec /usr/bin/python3 "$ORIL_ROOT/oril_bringup/scripts/run_demo" "$@"
