#!/usr/bin/env python3
"""Every test that docs/validation.md names must exist (issue 19).

Usage: check_validation_names.py DOC TEST_BINARY...

Reads the names in DOC written as Suite.Name, Suite.* (any test of the suite), Suite.Prefix...
or Suite.Prefix\u2026 (a test whose name starts so), and ", .Name" after one of them (the same
suite), and checks them against `--gtest_list_tests` of the given test executables. Exits 1,
listing each missing name with its line, when one is not there."""
import re
import subprocess
import sys

NAME = re.compile(r"(?<![A-Za-z0-9_./])([A-Z][A-Za-z0-9_]*)\.(\*|[A-Z][A-Za-z0-9_]*)(\u2026|\.\.\.)?")
CONTINUATION = re.compile(r",\s*\.([A-Z][A-Za-z0-9_]*)(\u2026|\.\.\.)?")


def listed_tests(binaries):
    tests = set()
    for b in binaries:
        out = subprocess.run([b, "--gtest_list_tests"], capture_output=True, text=True, check=True).stdout
        suite = None
        for line in out.splitlines():
            if not line.strip():
                continue
            if not line.startswith(" "):
                suite = line.split("#")[0].strip().rstrip(".")
                suite = suite.split("/")[-2] if suite.count("/") >= 2 else suite.split("/")[-1]  # Prefix/Suite/0
                continue
            name = line.split("#")[0].strip().split("/")[0]  # Name/0 of a parameterised test
            tests.add((suite, name))
    return tests


def doc_names(path):
    names = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            for cell in line.split("|"):
                last_suite = None
                pos = 0
                while True:
                    m = NAME.search(cell, pos)
                    c = CONTINUATION.match(cell, pos) if last_suite else None
                    if c and (not m or c.start() <= m.start()):
                        names.append((number, last_suite, c.group(1), bool(c.group(2))))
                        pos = c.end()
                        continue
                    if not m:
                        break
                    last_suite = m.group(1)
                    names.append((number, m.group(1), m.group(2), bool(m.group(3))))
                    pos = m.end()
    return names


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    tests = listed_tests(sys.argv[2:])
    suites = {s for s, _ in tests}
    missing = []
    names = doc_names(sys.argv[1])
    for line, suite, name, prefix in names:
        if name == "*":
            ok = suite in suites
        elif prefix:
            ok = any(s == suite and n.startswith(name) for s, n in tests)
        else:
            ok = (suite, name) in tests
        if not ok:
            missing.append(f"{sys.argv[1]}:{line}: names test {suite}.{name}{'...' if prefix else ''}, which no test executable has")
    for m in missing:
        print(m)
    print(f"{len(names)} test names in {sys.argv[1]}, {len(missing)} missing, {len(tests)} tests listed")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
