#!/usr/bin/env python3
"""Summarises the JUnit XML that catkin's tests, rostest and lint.sh write.

Prints each failing test case with its message, then, as the very last line,
`N passed, N failed`. Exits non-zero when anything failed or errored, when a
result file cannot be read, when a test reported no result (catkin writes
MISSING-*.xml for those), or when no test ran at all.

A run cannot pass with tests that did not run:
- a skipped case fails unless the expectations file lists it under
  `allowed_skips` with the reason (gtest reports every case of a suite whose
  SetUpTestSuite failed as skipped, with no failure in the XML);
- every result file must hold the number of cases the expectations file
  gives it, and every file it lists must be there, so that a vanished test,
  suite or executable fails the run. `--update-expected` rewrites the counts
  from this run, for a change that adds or removes tests on purpose.
"""
import argparse
import pathlib
import sys
import xml.etree.ElementTree as ET

import yaml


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


def read_expected(path):
    """(cases per result file, allowed skips) from the expectations file."""
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    unknown = set(data) - {"result_files", "allowed_skips"}
    if unknown:
        raise SystemExit("%s: unknown key(s) %s" % (path, sorted(unknown)))
    return data.get("result_files") or {}, data.get("allowed_skips") or {}


def write_expected(path, counts, allowed_skips):
    """Rewrites the expectations file, keeping its comment lines on top."""
    header = []
    if path.exists():
        with open(path) as f:
            header = [line for line in f if line.startswith("#")]
    with open(path, "w") as out:
        out.writelines(header)
        yaml.safe_dump({"result_files": dict(sorted(counts.items())),
                        "allowed_skips": allowed_skips}, out,
                       default_flow_style=False, sort_keys=False)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results", type=pathlib.Path)
    parser.add_argument("--runner-status", type=int, default=0,
                        help="exit status of the test runner itself")
    parser.add_argument("--expected", type=pathlib.Path,
                        help="expectations file: cases per result file, "
                             "allowed skips")
    parser.add_argument("--update-expected", action="store_true",
                        help="write this run's counts into --expected")
    args = parser.parse_args()

    expected, allowed_skips = ({}, {})
    if args.expected and args.expected.exists():
        expected, allowed_skips = read_expected(args.expected)
    counts = {"passed": 0, "failed": 0}
    found = {}
    failures = []
    files = sorted(args.results.rglob("*.xml"))
    for path in files:
        rel = str(path.relative_to(args.results))
        try:
            cases = list(cases_of(path))
        except ET.ParseError as error:
            cases = [(rel, "failed", f"unreadable result file: {error}")]
        if path.name.startswith("MISSING-"):
            cases = [(rel, "failed", "the test produced no result file")]
        found[rel] = len(cases)
        for name, status, message in cases:
            if status == "skipped":
                if name in allowed_skips:
                    counts["passed"] += 1
                    continue
                status, message = "failed", (
                    "skipped (a failed SetUpTestSuite, or GTEST_SKIP): a "
                    "case that did not run fails unless allowed_skips in "
                    "%s lists it" % (args.expected or "the expectations"))
            counts[status] += 1
            if status == "failed":
                first_line = message.splitlines()[0] if message else ""
                failures.append(f"FAILED {rel}: {name}: {first_line}")

    if args.expected and args.update_expected:
        write_expected(args.expected, {k: v for k, v in found.items()
                                       if not k.split("/")[-1].startswith(
                                           "MISSING-")}, allowed_skips)
        print(f"expected counts written to {args.expected}")
    elif args.expected:
        for rel, count in sorted(expected.items()):
            if rel not in found:
                failures.append(f"FAILED {rel}: expected {count} test cases, "
                                "the file is missing (test removed or not "
                                "run?)")
                counts["failed"] += 1
            elif found[rel] != count:
                failures.append(
                    f"FAILED {rel}: {found[rel]} test cases, {args.expected} "
                    f"expects {count} (tests added or removed: rerun with "
                    "--update-expected in the same change)")
                counts["failed"] += 1
        for rel in sorted(set(found) - set(expected)):
            if not rel.split("/")[-1].startswith("MISSING-"):
                failures.append(f"FAILED {rel}: not in {args.expected} "
                                "(a new test: rerun with --update-expected)")
                counts["failed"] += 1
    for line in failures:
        print(line)
    if args.runner_status != 0:
        print(f"FAILED test runner exited with status {args.runner_status}")
        counts["failed"] += 1
    if not files:
        print(f"FAILED no result files under {args.results}")
        counts["failed"] += 1

    print(f"{len(files)} result files under {args.results}")
    print(f"{counts['passed']} passed, {counts['failed']} failed")
    return 1 if counts["failed"] or counts["passed"] == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
