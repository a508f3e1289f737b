#!/usr/bin/env python3
"""Lists the functions of C++ sources that are longer than a limit.

    tools/lint/function_lengths.py [--limit N] DIR_OR_FILE...

A function is a brace block whose opening line looks like a definition
(a parameter list before the brace, not a control statement, class or
namespace); its length counts from its first line to its closing brace.
Lambdas and local classes count towards the function that holds them.
Comments, string and character literals are blanked before braces are
counted. Exit status 1 when some function is over the limit (the project
keeps every function in src/ within 120 lines: docs/ARCHITECTURE.md).
"""
import argparse
import pathlib
import re
import sys

CONTROL = re.compile(r"^\s*(\}?\s*else\b|if\b|for\b|while\b|switch\b|do\b|try\b|catch\b|return\b)")
NOT_FUNCTION = re.compile(r"^\s*(class|struct|union|enum|namespace|extern)\b|=\s*$|=\s*\{?$")


def blank_literals(text):
    """Replaces comments and literals by spaces, keeping line breaks."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """Yields (name line, first line number, length) of each function."""
    lines = blank_literals(path.read_text()).split("\n")
    stack = []  # (is_function, start line, header)
    inside = 0  # enclosing functions open
    for number, line in enumerate(lines, 1):
        for pos, ch in enumerate(line):
            if ch == "{":
                # The header: this line up to the brace, and the lines before
                # it back to the previous statement end.
                head = line[:pos]
                k = number - 2
                while k >= 0 and not re.search(r"[;{}]\s*$", lines[k]) and k > number - 8:
                    head = lines[k] + " " + head
                    k -= 1
                is_fn = (
                    inside == 0
                    and "(" in head
                    and re.search(r"\)\s*(const|override|final|noexcept|->[^{]*|:[^{]*)*\s*$", head)
                    and not CONTROL.search(head.split(";")[-1])
                    and not NOT_FUNCTION.search(head.split(";")[-1])
                )
                stack.append((bool(is_fn), number, head.strip()))
                inside += bool(is_fn)
            elif ch == "}" and stack:
                is_fn, start, head = stack.pop()
                if is_fn:
                    inside -= 1
                    yield head, start, number - start + 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limit", type=int, default=120)
    parser.add_argument("paths", nargs="+")
    args = parser.parse_args()
    files = []
    for p in map(pathlib.Path, args.paths):
        files += sorted(p.rglob("*.cpp")) + sorted(p.rglob("*.h")) if p.is_dir() else [p]
    long = []
    for f in files:
        for head, start, length in functions(f):
            if length > args.limit:
                long.append((length, f"{f}:{start}: {length} lines: {head[:90]}"))
    for _, text in sorted(long, reverse=True):
        print(text)
    print(f"{len(long)} functions over {args.limit} lines in {len(files)} files")
    return 1 if long else 0


if __name__ == "__main__":
    sys.exit(main())
