#!/usr/bin/python3
"""Summarise JUnit XML results: one line per suite, then the final 'N passed, N failed' line.

Usage: summarize.py RESULTS_DIR
Every *.xml under RESULTS_DIR is read (ctest --output-junit, rostest, gtest, and the small
files scripts/test writes for the downstream build and the fuzzers). Exit status 1 when any
test failed or errored, or when a results file is unreadable; 0 otherwise.
"""
import collections
import pathlib
import sys
import xml.etree.ElementTree as ET


def cases(path):
    root = ET.parse(path).getroot()
    for case in root.iter("testcase"):
        failed = case.find("failure") is not None or case.find("error") is not None
        skipped = case.find("skipped") is not None or case.get("status") in ("notrun", "disabled")
        if case.get("status") == "fail":
            failed = True
        yield case.get("classname") or "", case.get("name") or "", failed, skipped


def suite_of(source, classname, name):
    # ctest names gtest cases "test_module:Suite.Case"; rostest gives classname pkg.file.Class.
    if ":" in name and "." in name.split(":", 1)[1]:
        binary, rest = name.split(":", 1)
        return f"{source}/{binary}:{rest.split('.', 1)[0]}"
    stem = pathlib.Path(source).name
    if source.startswith("rostest/"):
        stem = stem.replace("rosunit-", "").replace("rostest-", "")
        return f"rostest/{stem}:{classname.replace('__main__.', '')}"
    if classname and classname != stem:
        return f"{classname}/{stem}"
    return stem


def main():
    results = pathlib.Path(sys.argv[1])
    suites = collections.OrderedDict()
    failures = []
    broken = []
    for path in sorted(results.rglob("*.xml")):
        source = path.relative_to(results).with_suffix("").as_posix()
        # rostest writes a wrapper file (rostest-*.xml) with one case per .test file besides the
        # test node's own results: count the wrapper only when it failed (e.g. a node died).
        wrapper = path.name.startswith("rostest-")
        try:
            for classname, name, failed, skipped in cases(path):
                if wrapper and not failed:
                    continue
                s = suites.setdefault(suite_of(source, classname, name), [0, 0, 0])
                if skipped and not failed:
                    s[2] += 1
                elif failed:
                    s[1] += 1
                    failures.append(f"{source}: {classname} {name}".strip())
                else:
                    s[0] += 1
        except ET.ParseError as e:
            broken.append(f"{path}: {e}")
    width = max((len(k) for k in suites), default=10)
    print()
    print("Test summary by suite:")
    for name, (p, f, s) in suites.items():
        mark = "FAIL" if f else "ok  "
        extra = f", {s} skipped" if s else ""
        print(f"  {mark} {name:<{width}}  {p} passed, {f} failed{extra}")
    for b in broken:
        print(f"  FAIL unreadable results file {b}")
    if failures:
        print("\nFailed:")
        for f in failures:
            print(f"  {f}")
    passed = sum(v[0] for v in suites.values())
    failed = sum(v[1] for v in suites.values()) + len(broken)
    skipped = sum(v[2] for v in suites.values())
    print()
    print(f"{passed} passed, {failed} failed" + (f", {skipped} skipped" if skipped else ""))
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
