#!/bin/bash
# Copies each flywheel run's table (flywheel.md, flywheel.csv, flywheel.png,
# flywheel_settings.yaml) into runs/<run>/ and writes the across-seed reports
# (oril_study's flywheel_report). Usage, from a sourced workspace:
#   results/flywheel/collect.sh <folder holding lift_s0.. lift_add_s0..>
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=${1:?folder of the flywheel runs}
report="/usr/bin/python3 $(rospack find oril_study)/scripts/flywheel_report"
for run in "$work"/lift_s[0-9] "$work"/lift_add_s[0-9]; do
  [ -f "$run/flywheel.csv" ] || continue
  name=$(basename "$run")
  mkdir -p "$here/runs/$name"
  for f in flywheel.md flywheel.csv flywheel.png flywheel_settings.yaml; do
    [ -f "$run/$f" ] && cp "$run/$f" "$here/runs/$name/"
  done
done
runs() { ls -d "$work"/$1 2>/dev/null | while read -r r; do [ -f "$r/flywheel.csv" ] && echo "$r"; done; }
$report $(runs 'lift_s[0-9]') --title "Lift (state), ORIL_P deployed, rollouts unlabeled only" \
  --out "$here/lift.md"
if [ -n "$(runs 'lift_add_s[0-9]')" ]; then
  $report $(runs 'lift_add_s[0-9]') \
    --title "Lift (state), ORIL_P deployed, the rollouts' successes join D_E (add_successes)" \
    --out "$here/lift_add_successes.md"
fi
