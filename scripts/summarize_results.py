#!/usr/bin/python3
"""Counts the test cases of JUnit/gtest XML result files and extra named checks, lists every
failure, and prints the closing line 'N passed, N failed'. Exit status 1 on any failure or when
nothing ran.

usage: summarize_results.py [--check NAME=pass|fail ...] XML_OR_DIR ...
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def cases(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        yield f"{path.name}: unreadable result file ({e})", False
        return
    for case in root.iter("testcase"):
        name = f"{case.get('classname', '')}.{case.get('name', '')}".strip(".")
        status = case.get("status", "run")
        skipped = case.find("skipped") is not None or status == "notrun"
        if skipped:
            continue
        problem = case.find("failure")
        if problem is None:
            problem = case.find("error")
        if problem is None:
            yield name, True
        else:
            detail = (problem.get("message") or problem.text or "").strip().replace("\n", " | ")
            yield f"{name} ({path.name}): {detail[:400]}", False


def main(argv):
    checks, inputs = [], []
    it = iter(argv)
    for a in it:
        if a == "--check":
            name, _, result = next(it).partition("=")
            checks.append((name, result == "pass"))
        else:
            inputs.append(pathlib.Path(a))
    results = list(checks)
    for p in inputs:
        files = sorted(p.rglob("*.xml")) if p.is_dir() else [p] if p.exists() else []
        for f in files:
            results.extend(cases(f))
    passed = sum(1 for _, ok in results if ok)
    failed = [n for n, ok in results if not ok]
    for n in failed:
        print(f"FAILED: {n}")
    print(f"{passed} passed, {len(failed)} failed")
    return 0 if results and not failed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
