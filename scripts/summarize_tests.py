#!/usr/bin/env python3
"""Summarises the JUnit XML that catkin run_tests, rostest and lint.sh write.

Prints each failing test case with its message, then, as the very last line,
`N passed, N failed[, N skipped]`. Exits non-zero when anything failed or
errored, when a result file cannot be read, when a test reported no result
(catkin writes MISSING-*.xml for those), or when no test ran at all.
"""
import argparse
import pathlib
import sys
import xml.etree.ElementTree as ET


def cases_of(path):
    """Yields (name, status, message) for every test case in one file."""
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.iter("testsuite")
    found = False
    for suite in suites:
        for case in suite.iter("testcase"):
            found = True
            name = f"{case.get('classname', suite.get('name', '?'))}.{case.get('name', '?')}"
            status, message = "passed", ""
            for tag in ("failure", "error"):
                node = case.find(tag)
                if node is not None:
                    status = "failed"
                    message = (node.get("message") or node.text or tag).strip()
            if case.find("skipped") is not None and status == "passed":
                status = "skipped"
            yield name, status, message
        # A suite that counts failures/errors but lists no cases (some
        # runners do this when the test binary crashed) still failed.
        if not found and int(suite.get("failures", 0)) + int(suite.get("errors", 0)) > 0:
            found = True
            yield suite.get("name", path.stem), "failed", "suite reported failures without test cases"
    if not found:
        yield path.stem, "failed", "result file holds no test case (test did not run?)"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results", type=pathlib.Path)
    parser.add_argument("--runner-status", type=int, default=0,
                        help="exit status of the test runner itself")
    args = parser.parse_args()

    counts = {"passed": 0, "failed": 0, "skipped": 0}
    files = sorted(args.results.rglob("*.xml"))
    for path in files:
        rel = path.relative_to(args.results)
        try:
            cases = list(cases_of(path))
        except ET.ParseError as error:
            cases = [(str(rel), "failed", f"unreadable result file: {error}")]
        if path.name.startswith("MISSING-"):
            cases = [(str(rel), "failed", "the test produced no result file")]
        for name, status, message in cases:
            counts[status] += 1
            if status == "failed":
                first_line = message.splitlines()[0] if message else ""
                print(f"FAILED {rel}: {name}: {first_line}")

    if args.runner_status != 0:
        print(f"FAILED test runner exited with status {args.runner_status}")
        counts["failed"] += 1
    if not files:
        print(f"FAILED no result files under {args.results}")
        counts["failed"] += 1

    print(f"{len(files)} result files under {args.results}")
    line = f"{counts['passed']} passed, {counts['failed']} failed"
    if counts["skipped"]:
        line += f", {counts['skipped']} skipped"
    print(line)
    return 1 if counts["failed"] or counts["passed"] == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
