#!/usr/bin/env python3
"""Fails when a function in the production code is longer than the limit and the README does not say why.

Usage: check_function_length.py [--root DIR] [--readme FILE] [--limit N] [DIR ...]

Functions are found by Universal Ctags (C, C++, Python; the `end:` field gives each body's last line), in
the DIRs (default: the folders the developers' guide names: include sim src tools firmware bench). A
function is counted from its first to its last line, both included; lambdas count inside the function
that holds them, not on their own.

Exceptions are the README's list between the lines `<!-- long-functions:begin -->` and
`<!-- long-functions:end -->`, one item per function:
    - `path/to/file.cpp` `functionName`: why it is one piece
An exception that no longer applies (the function is gone or now within the limit) is an error too, so
the list cannot outlive its reasons. Exit 0: none too long; 1: too long or stale exceptions (listed);
2: bad input (no ctags, a broken exception list).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

DEFAULT_DIRS = ("include", "sim", "src", "tools", "firmware", "bench")
BEGIN, END = "<!-- long-functions:begin -->", "<!-- long-functions:end -->"
ITEM = re.compile(r"^\s*[-*]\s+`([^`]+)`\s+`([^`]+)`\s*:\s*\S")


class BadInput(Exception):
    pass


def functions(root, dirs):
    """(path, name, first line, length) of every function ctags finds below root/dirs."""
    ctags = shutil.which("ctags-universal") or shutil.which("ctags")
    if not ctags:
        raise BadInput("ctags not found (Debian package universal-ctags; scripts/setup.sh installs it)")
    present = [d for d in dirs if os.path.isdir(os.path.join(root, d))]
    if not present:
        raise BadInput(f"{root}: none of {', '.join(dirs)} exists")
    out = subprocess.run([ctags, "-R", "--languages=C,C++,Python", "--kinds-C=f", "--kinds-C++=f",
                          "--kinds-Python=fm", "--fields=+ne", "--exclude=build", "-o", "-", *present],
                         cwd=root, check=True, capture_output=True, text=True).stdout
    found = []
    for line in out.splitlines():
        cols = line.split("\t")
        fields = dict(c.split(":", 1) for c in cols[3:] if ":" in c)
        if cols[0].startswith("__anon") or "line" not in fields or "end" not in fields:
            continue  # lambdas are measured as part of the function around them
        first, last = int(fields["line"]), int(fields["end"])
        found.append((cols[1], cols[0], first, last - first + 1))
    return found


def exceptions(readme):
    """{(path, name): line number in the README} of the long-function exception list."""
    try:
        with open(readme, encoding="utf-8") as f:
            lines = [line.strip() for line in f.read().splitlines()]
    except OSError as e:
        raise BadInput(f"{readme}: {e.strerror}")
    if lines.count(BEGIN) != 1 or lines.count(END) != 1 or lines.index(BEGIN) > lines.index(END):
        raise BadInput(f"{readme}: needs exactly one {BEGIN} ... {END} section")
    listed = {}
    for n in range(lines.index(BEGIN) + 1, lines.index(END)):
        text = lines[n]
        if not text.strip():
            continue
        m = ITEM.match(text)
        if not m:
            raise BadInput(f"{readme}:{n + 1}: not an exception item (- `file` `function`: why): {text!r}")
        listed[(m.group(1), m.group(2))] = n + 1
    return listed


def check(found, listed, limit):
    """Lines of the report: too-long functions not excepted, and stale exceptions."""
    problems = []
    long_ones = {}
    for path, name, first, length in found:
        if length > limit:
            long_ones[(path, name)] = max(long_ones.get((path, name), 0), length)
            if (path, name) not in listed:
                problems.append(f"{path}:{first}: {name} is {length} lines (limit {limit}); split it or say why in the README")
    for (path, name), n in sorted(listed.items(), key=lambda kv: kv[1]):
        if (path, name) not in long_ones:
            problems.append(f"README:{n}: exception for {path} {name}, which is not longer than {limit} lines (or is gone)")
    return problems, long_ones


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="*", default=list(DEFAULT_DIRS))
    ap.add_argument("--root", default=".")
    ap.add_argument("--readme", default=None, help="default: ROOT/README.md")
    ap.add_argument("--limit", type=int, default=80)
    a = ap.parse_args(argv)
    try:
        found = functions(a.root, a.dirs)
        listed = exceptions(a.readme or os.path.join(a.root, "README.md"))
    except (BadInput, subprocess.CalledProcessError) as e:
        print(f"check_function_length: {e}", file=sys.stderr)
        return 2
    problems, long_ones = check(found, listed, a.limit)
    print(f"check_function_length: {len(found)} functions, {len(long_ones)} over {a.limit} lines "
          f"({len(listed)} excepted in the README)")
    for p in problems:
        print("  " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
