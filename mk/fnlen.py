#!/usr/bin/env python3
"""Longest C function bodies: fails when one is longer than --max lines.

    python3 mk/fnlen.py --max 120 firmware/core/src train/env

A function body is a top-level `{ ... }` whose opening brace follows a `)` (comments, strings
and character literals skipped), so struct definitions and initializers do not count.  The
length is the number of lines from the opening to the closing brace, both included."""
import argparse
import os
import re
import sys

TOKENS = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\])*"|\'(?:\\.|[^\'\\])*\'|[{}()]|\n|[^\s{}()"\'/]+|/', re.S)


def functions(text):
    """(name, first line, length) of every top-level function body in C source text."""
    line, depth, last, name, prev_word, start = 1, 0, "", "?", "?", 0
    for m in TOKENS.finditer(text):
        t = m.group(0)
        line += t.count("\n") if t.startswith(("/*", "\n")) or t.startswith('"') else 0
        if t.startswith(("/*", "//", '"', "'")) or t == "\n":
            continue
        if t == "(" and depth == 0 and last not in ("(", ")"):
            name = prev_word
        if t == "{":
            if depth == 0 and last == ")":
                start = line
            depth += 1
        elif t == "}":
            depth -= 1
            if depth == 0 and start:
                yield name, start, line - start + 1
                start = 0
        if re.match(r"\w+$", t):
            prev_word = t
        last = t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=120, help="longest allowed body [lines]")
    ap.add_argument("dirs", nargs="+")
    a = ap.parse_args()
    found = []
    for d in a.dirs:
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if f.endswith(".c"):
                    p = os.path.join(root, f)
                    with open(p) as fh:
                        found += [(n, p, s, length) for n, s, length in functions(fh.read())]
    if not found:
        print("fnlen: no functions found in", " ".join(a.dirs))
        return 1
    found.sort(key=lambda r: -r[3])
    long = [r for r in found if r[3] > a.max]
    for n, p, s, length in long:
        print(f"fnlen: {p}:{s}: {n}() is {length} lines (> {a.max})")
    n, p, s, length = found[0]
    print(f"fnlen: {len(found)} functions in {' '.join(a.dirs)}; longest {n}() {p}:{s}, {length} lines"
          f" (limit {a.max})")
    return 1 if long else 0


if __name__ == "__main__":
    sys.exit(main())
