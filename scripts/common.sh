# Sourced by the scripts in this folder: where things are, and a PATH that
# catkin can use.
ORIL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The catkin workspace lives in ws/ (gitignored); override with ORIL_WS.
ORIL_WS="${ORIL_WS:-$ORIL_ROOT/ws}"
ORIL_JOBS="${ORIL_JOBS:-$(nproc)}"
# catkin's CMake runs `python3` and needs catkin_pkg: a pyenv or venv python3
# earlier on PATH lacks it, so the system's comes first (PLATFORM.md item 1).
export PATH="/usr/bin:$PATH"
export PYTHON_EXECUTABLE=/usr/bin/python3

# Our packages: every top-level folder with a package.xml, or the subset
# named in ORIL_PACKAGES (space-separated; for a side workspace that builds
# a few packages only).
oril_packages() {
  if [[ -n "${ORIL_PACKAGES:-}" ]]; then
    echo "$ORIL_PACKAGES" | tr ' ' '\n' | sed '/^$/d'
    return
  fi
  local xml
  for xml in "$ORIL_ROOT"/*/package.xml; do
    basename "$(dirname "$xml")"
  done
}

source_workspace() {
  # setup.bash reads unset variables; relax -u around it.
  set +u
  # shellcheck disable=SC1091
  source "$ORIL_WS/devel/setup.bash"
  set -u
}
