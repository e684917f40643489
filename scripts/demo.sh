#!/usr/bin/env bash
# The main job: record -> train -> deploy -> evaluate in simulation.
# Runs every stage that exists and says plainly which stages do not yet.
set -euo pipefail
source "$(dirname "$0")/common.sh"
source_workspace

echo "== ORIL-ROS demo =="
echo "-- messages (oril_msgs) --"
for type in EpisodeEvent ActionCommand TaskStatus; do
  echo "oril_msgs/$type:"
  rosmsg show -r "oril_msgs/$type" | sed 's/^/  /'
done
echo "oril_msgs/ResetEpisode:"
rossrv show -r oril_msgs/ResetEpisode | sed 's/^/  /'

echo "-- live check: every message type between two nodes --"
rostest oril_bringup message_roundtrip.test 2>&1 | grep -E "RESULT|TESTS|FAILURES|ERRORS"

cat <<'MSG'
-- pipeline stages --
  simulate (oril_sim_bridge, sim.launch) ........ not built yet (issue 3)
  record   (oril_recorder, record.launch) ....... not built yet (issue 4)
  train    (oril_learning, train.launch) ........ not built yet (issues 5, 6)
  deploy + evaluate (deploy/evaluate.launch) .... not built yet (issue 7)
The demo pipeline itself does not exist yet; this run shows the foundation
(messages, build, test harness) only.
MSG
