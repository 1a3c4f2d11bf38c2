#!/usr/bin/env python3
"""compile_commands.json from a dry run of the build (make compdb).

Reads the output of `make -Bn TARGETS` on stdin (every recipe line make would run, nothing
run) and writes a JSON compilation database on stdout: one entry per C / C++ source file
named on a compiler command line, with that command's flags (the compiler, -I / -D / -std /
-W / -f / -m ... and their arguments) and `-c FILE`; outputs, libraries and the other
sources of a multi-source compile-and-link line are left out.  A file compiled more than
once (the firmware core: host library, sim robots, timing harness, Cortex-M images) keeps
its first host command (a cross compiler's, e.g. arm-none-eabi-gcc, only when no host
compiler builds the file), so the order of the make targets decides (host build first).
Commands inside shell loops (the generated LCM C code) are skipped.  GCC-only optimiser
flags that clang rejects (-f[no-]ipa-*) are left out: the database is read by clang tools.
For the Cortex-M files (arm-none-eabi-gcc) run clangd with
--query-driver=/usr/bin/arm-none-eabi-gcc so it finds that toolchain's headers.
"""
import json
import os
import re
import shlex
import sys

COMPILER_RE = re.compile(r"(^|[-/])(cc|gcc|c\+\+|g\+\+|clang|clang\+\+)(-[0-9.]+)?$")
SOURCE_RE = re.compile(r"\.(c|cc|cpp|cxx)$")
# Options whose value is the next argument.
TAKES_ARG = {"-o", "-MF", "-MT", "-MQ", "-I", "-D", "-U", "-include", "-imacros", "-isystem",
             "-iquote", "-idirafter", "-x", "-L"}
DROP = {"-o", "-MF", "-MT", "-MQ", "-MMD", "-MD", "-MP", "-M", "-MM", "-c", "-shared", "-L"}
SEPARATORS = {";", "&&", "||", "|", "&", "{", "}", "(", ")"}


def logical_lines(text):
    """Recipe lines with backslash-newline continuations joined."""
    buf = ""
    for line in text.splitlines():
        if line.endswith("\\"):
            buf += line[:-1] + " "
            continue
        yield buf + line
        buf = ""
    if buf:
        yield buf


def commands(line):
    """Simple commands of one shell line (split at ; && || | and braces, quotes kept)."""
    lex = shlex.shlex(line, posix=True, punctuation_chars=";&|(){}")
    lex.whitespace_split = True
    try:
        tokens = list(lex)
    except ValueError:  # unbalanced quotes: not a compiler line we can use
        return
    cmd = []
    for tok in tokens:
        if tok in SEPARATORS:
            if cmd:
                yield cmd
            cmd = []
        else:
            cmd.append(tok)
    if cmd:
        yield cmd


def entries(argv, directory):
    flags, sources, i = [], [], 1
    while i < len(argv):
        a = argv[i]
        if a in TAKES_ARG:
            if a not in DROP:
                flags += [a, argv[i + 1]] if i + 1 < len(argv) else [a]
            i += 2
            continue
        if a in DROP or a.startswith(("-l", "-Wl,", "-L", "-fipa-", "-fno-ipa-")):
            pass
        elif a.startswith("-"):
            flags.append(a)
        elif SOURCE_RE.search(a):
            sources.append(a)
        i += 1
    for src in sources:
        if "$" in src:  # a shell variable (loop body): no real file name
            continue
        path = os.path.normpath(os.path.join(directory, src))
        yield {"directory": directory, "file": path, "arguments": [argv[0]] + flags + ["-c", src]}


def is_cross(compiler):
    """A target-prefixed compiler (arm-none-eabi-gcc): used only where no host one builds."""
    return bool(re.match(r".+-(cc|gcc|g\+\+|clang|clang\+\+)(-[0-9.]+)?$", os.path.basename(compiler)))


def main():
    directory = os.getcwd()
    chosen = {}  # file -> entry; dict order = first appearance
    for line in logical_lines(sys.stdin.read()):
        if line.lstrip().startswith(("for ", "while ")):
            continue
        for argv in commands(line):
            if not COMPILER_RE.search(os.path.basename(argv[0])):
                continue
            for e in entries(argv, directory):
                old = chosen.get(e["file"])
                if old is None or (is_cross(old["arguments"][0]) and not is_cross(argv[0])):
                    chosen[e["file"]] = e
    out = list(chosen.values())
    if not out:
        sys.exit("compdb: no compiler commands in the input")
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")
    print(f"compdb: {len(out)} files", file=sys.stderr)


if __name__ == "__main__":
    main()
