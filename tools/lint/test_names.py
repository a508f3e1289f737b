#!/usr/bin/env python3
"""Checks that no Catch2 test name holds a character CTest's runs cannot pass.

    tools/lint/test_names.py DIR...

catch_discover_tests registers every TEST_CASE with CTest, which runs it
through a Catch2 test spec: there '[' opens a tag, so a name holding one
matches no test and its CTest entry fails ("No test cases matched"), though
the test binary run on its own passes it. Exit status 1 naming each such
test (file and line).
"""
import pathlib
import re
import sys

NAME = re.compile(r'TEST_CASE\(\s*"((?:[^"\\]|\\.)*)"')


def main():
    bad = 0
    for root in sys.argv[1:]:
        for path in sorted(pathlib.Path(root).rglob("*.cpp")):
            text = path.read_text(encoding="utf-8")
            for m in NAME.finditer(text):
                if "[" in m.group(1) or "]" in m.group(1):
                    line = text.count("\n", 0, m.start()) + 1
                    print("%s:%d: test name holds '[' or ']' (a Catch2 tag in CTest's test spec): %s"
                          % (path, line, m.group(1)))
                    bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
