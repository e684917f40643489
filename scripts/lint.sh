#!/usr/bin/env bash
# Static checks: catkin_lint on every package, clang-format on our C++.
#   lint.sh              check, print findings, exit non-zero on any
#   lint.sh --fix        reformat C++ sources in place
#   lint.sh --junit DIR  also write one JUnit case per check into DIR
set -uo pipefail
source "$(dirname "$0")/common.sh"

mode=check
junit_dir=""
case "${1:-}" in
  --fix) mode=fix ;;
  --junit) junit_dir="${2:?--junit needs a directory}" ;;
esac

cd "$ORIL_ROOT"
mapfile -t sources < <(git ls-files --cached --others --exclude-standard \
  -- '*.cpp' '*.cc' '*.h' '*.hpp' 2>/dev/null)

if [[ $mode == fix ]]; then
  [[ ${#sources[@]} -gt 0 ]] && clang-format -i "${sources[@]}"
  exit 0
fi

xml_escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g'; }

write_case() {  # name status output
  [[ -z $junit_dir ]] && return 0
  mkdir -p "$junit_dir"
  local file="$junit_dir/$1.xml" failures=0 body=""
  if [[ $2 -ne 0 ]]; then
    failures=1
    body="<failure message=\"$1 reported problems\">$(printf '%s' "$3" | xml_escape)</failure>"
  fi
  printf '<testsuite name="lint" tests="1" failures="%d" errors="0">\n<testcase classname="lint" name="%s">%s</testcase>\n</testsuite>\n' \
    "$failures" "$1" "$body" >"$file"
}

status=0

# catkin_lint: errors fail; warnings are printed.
lint_out=$(catkin_lint --quiet "$ORIL_ROOT" 2>&1)
lint_status=$?
if [[ $lint_status -ne 0 ]] || grep -q 'error:' <<<"$lint_out"; then lint_status=1; fi
[[ -n $lint_out ]] && echo "$lint_out"
write_case catkin_lint "$lint_status" "$lint_out"
[[ $lint_status -ne 0 ]] && status=1

# clang-format: every C++ file must already be formatted.
format_out=""
for f in "${sources[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || format_out+="$f"$'\n'
done
format_status=0
if [[ -n $format_out ]]; then
  format_status=1
  echo "clang-format: not formatted (run 'make format'):"
  echo -n "$format_out"
fi
write_case clang_format "$format_status" "$format_out"
[[ $format_status -ne 0 ]] && status=1

# A check whose findings are lines of text (none = clean): printed under
# `title`, one JUnit case `name`, and the overall status. A check that
# itself failed (a non-zero exit: a traceback, a missing module) fails too,
# whatever it printed.
report_findings() {  # name title findings exit_status
  local findings_status=0 findings=$3
  if [[ ${4:-0} -ne 0 ]]; then
    findings+="${findings:+$'\n'}$1: the check itself exited with status $4"
  fi
  if [[ -n $findings ]]; then
    findings_status=1
    echo "$2:"
    echo "$findings"
  fi
  write_case "$1" "$findings_status" "$findings"
  [[ $findings_status -ne 0 ]] && status=1
  return 0
}

# Launch files: every argument a user can set carries doc= (what
# `roslaunch --ros-args` shows), and every file parses.
mapfile -t launches < <(git ls-files --cached --others --exclude-standard -- '*.launch')
docs_out=$("$PYTHON_EXECUTABLE" - "${launches[@]}" 2>&1 <<'PY'
import sys
import xml.etree.ElementTree as ET
for path in sys.argv[1:]:
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        print("%s: %s" % (path, error))
        continue
    for arg in root.iter("arg"):
        if "value" not in arg.attrib and not arg.get("doc", "").strip():
            print("%s: argument '%s' has no doc=" % (path, arg.get("name")))
PY
)
docs_status=$?
report_findings launch_docs "launch files" "$docs_out" "$docs_status"

# rosdep: every dependency key of every package.xml is one of ours, a key
# rosdistro resolves for Noetic (rosdep/rosdistro_keys.txt), or one that
# rosdep/oril.yaml defines, for both platforms: Debian bookworm (where it is
# built and tested) and Ubuntu focal (Noetic's, a lab's robot computer).
mapfile -t manifests < <(git ls-files --cached --others --exclude-standard -- '*/package.xml')
keys_out=$("$PYTHON_EXECUTABLE" - "$ORIL_ROOT/rosdep" "${manifests[@]}" 2>&1 <<'PY'
import os
import sys
import xml.etree.ElementTree as ET
import yaml
rosdep_dir, manifests = sys.argv[1], sys.argv[2:]
with open(os.path.join(rosdep_dir, "rosdistro_keys.txt")) as f:
    known = {l.strip() for l in f if l.strip() and not l.startswith("#")}
with open(os.path.join(rosdep_dir, "oril.yaml")) as f:
    rules = yaml.safe_load(f) or {}
ours = set(rules)
for key, rule in sorted(rules.items()):
    for os_name, version in (("debian", "bookworm"), ("ubuntu", "focal")):
        if version not in ((rule or {}).get(os_name) or {}):
            print("rosdep/oril.yaml: '%s' has no %s %s rule" %
                  (key, os_name, version))
packages = {ET.parse(m).getroot().findtext("name") for m in manifests}
for key in sorted(ours & known):
    print("rosdep/oril.yaml: '%s' shadows a rosdistro key" % key)
for manifest in manifests:
    for element in ET.parse(manifest).getroot():
        if element.tag.endswith("depend"):
            key = (element.text or "").strip()
            if key not in known | ours | packages:
                print("%s: <%s>%s</%s> is no rosdep key (not in "
                      "rosdep/rosdistro_keys.txt or rosdep/oril.yaml)"
                      % (manifest, element.tag, key, element.tag))
PY
)
keys_status=$?
report_findings rosdep_keys "rosdep keys" "$keys_out" "$keys_status"

[[ $status -eq 0 ]] && echo "lint: catkin_lint, clang-format, launch docs and rosdep keys clean"
exit $status
